#!/usr/bin/env bash
# Card batches, each part one call of under 600 s, each step under its own timeout so a
# short lease still brings back the first ones; run from the repo root; each packs what it
# writes in $OUT/batch.tgz (under 16 MiB: a step's large outputs go to /tmp, not $OUT).
# Waiting for a card: part 47 (~490 s at most, carry .whl and .next: CUDA against the CPU
# twin on sod-seed with the flattened launches, the 3D step at 1e5 of both trees, the capped
# 3D step at 1e7), then part 48 (~250 s, carry .whl: the mesh study at the card's sizes, for
# its fitted Sedov fronts); with a short lease part 49 (~300 s: part 47's twin alone); .next made with
#   rm -rf .next && mkdir .next && git archive HEAD sph studies reference probes | tar -x -C .next
#   git apply --directory=.next reports/perf/patches/flat_launch.patch
# ). Part 46 (the same carry) ran on 2026-12-25 on an H200 whose host took ~0.5 ms a
# record launch: its twin and 3D steps ran past their limits (part 47 retries them).
# Parts 42-44 (H100) and 45 (H200, carry .whl and .base = a5a8613
# with probes/, made with
#   rm -rf .base && mkdir .base && git archive a5a8613 sph studies reference probes | tar -x -C .base
# ) ran on 2026-12-25: the register caps (landed since: the copies' caps replace them), the
# capped passes' ncu, the 1D sort in place. Parts 40 (carry .whl and .base =
# 52213b4 with probes/) and 41 ran on 2026-12-25 on an H200.
# Parts 38 (H100: its cold card's compiles took most of it), 37 (H100) and 39 (H200, with
# .base = 4e0af87 with probes/ and .next, made with
#   rm -rf .next && mkdir .next && git archive fdf09b0 sph studies reference probes | tar -x -C .next
#   git show fdf09b0:reports/perf/patches/list_then_sum.patch | git apply --directory=.next
# ) ran on 2026-12-25: the pair loops' reads of particle i once a particle kept, the density
# pass's list-then-sum dropped (docs/performance.md).
# Parts 36 (~500 s, carry .whl and .base = 0c9ecd7 with probes/: the forces pass's one
# reciprocal a pair against .base, the 3D and 2D step, the twin on sedov-3d) and 37 (~150 s:
# ncu of the 3D pair passes at 1e6, the twin on sedov-2d) ran on 2026-12-25 on an H100.
# Part 35 (~560 s at most, carry .whl and .base = 1604efb with probes/: the
# periodic image by a compare and 1 / h_i for equal h, against .base: the 3D and 2D step,
# the twin on sedov-3d and sedov-2d) ran on 2026-12-25 on an H200; its 2D step at HEAD ran past
# its 65 s (the first compile took 42 s). Part 34 (~380 s, carry .whl and .base = 1604efb with probes/: the
# float32 screen of the pair loops' candidates against .base, the 3D and 2D step, the twin
# on sedov-3d) ran on 2026-12-25 on an H100, and parts 31-33 (part 32's trimmed rows were
# reverted after it). Part 30 ran on
# 2026-12-24 on an H200 (the quadratic fit and hydrostatic-3d; its 110 s a 3D scene was short).
# Part 28's n = 48 stopped at its limit (its run goes on from the study's .keep only in
# the same machine's /tmp). Part 28 (plate-2d-tl: the twin
# and 24 to 64 across, ~430 s to the limit) ran on 2026-12-24 on an H200. Parts 26 (~490 s, carry .whl and .prev: the
# permutation's straight-line stages against .prev, the grid loop and the batch; CUDA
# against the CPU twin on the plate, whose 38,930 steps took the step's 150 s) and 27
# (~80 s: the twin on sedov-2d) ran on 2026-12-24 on an H200. .prev is 073f111 with probes/:
# rm -rf .prev && mkdir .prev && git archive 073f111 sph studies reference probes | tar -x -C .prev
# Parts 23, 24, 21 and 25 ran on 2026-12-24 on an H200 (docs/performance.md).
# Part 22 with LIMIT22=540 (SPHERIC test 2 at 1.1 million particles, issue 36, n = 145
# alone) ran on 2026-12-24 as three calls to a warm H200 (540, 540 and 405 s: each call's
# time limit writes the run's checkpoint, and the same call again goes on from
# /tmp/st2/runs/spheric-test2-n145-continuity.keep), ~1,500 s of a session's 1,800.
# Part 20 (the Taylor bar with johnson-cook, ~200 s)
# and parts 18 and 19 (the pair list against .base = 74bfa73) ran on 2026-12-22; part 17
# (sod-seed's host share, the 2D batch sweep) ran on 2026-12-22; part 16 (the Taylor bar) ran on 2026-12-22; parts 13-15 (the 2D/3D step, sod-seed's host share, Noh 3D at 160^3) ran on 2026-12-22;
# part 12 (Sedov 3D's error against cost, SPH and the mesh on one card) ran on 2026-12-22; parts 10 and 11 (the 2D/3D mesh) and 8
# (the liquids) ran on 2026-12-22, and part 10 took part 7's last step too; earlier:
# part 7's last step alone (its ratio to .base = main before levels, 5e32043, with
# probes/ copied in: carry .base, which the 64 MiB limit on a call's tree only just
# allows; parts 7 and 9 otherwise ran on 2026-12-22, docs/performance.md); part 9 (the
# solids: CUDA against the CPU twin, the plate at 16 to 32 across); for the 2D/3D work: part 6 (the current
# search against .base and CUDA against its CPU twin on 2D/3D scenes, ~200 s), then 3
# (Sedov 3D and Noh 2D/3D at the issue's sizes, ~350 s), 5 (the Sedov 3D study, ~270 s),
# 4 (the radial problems with adaptive h); for the liquids: part 8 (CUDA against the CPU
# twin, the finest dam breaks and the 3D tank, ~560 s); for the solids: part 9 (CUDA
# against the CPU twin, the plate at 16 to 32 across, ~560 s). The 1D performance parts: 0 (the most wanted of
# 1 and 2 in ~350 s), 1 (CUDA against the CPU twin, the step split; SPLIT_N=1e7 shortens
# it), 2 (the grid loop and its candidates, ncu, classic Sod).
# Copies that go along, made beforehand and named in the run's carry with ".whl" (the
# h5netcdf wheel: pip download --no-deps -d .whl h5netcdf; parts 3-5 need only .whl):
#   .base  the tree to compare with (part 6: the tree of the parts 3-5 runs, 03914d0, with
#          probes/ copied in; part 0/1: main before the one-record step plan, 8c46b5b):
#          rm -rf .base && mkdir .base && git archive REV sph studies reference | tar -x -C .base
#   .next  the candidate: parts 38 and 39's, fdf09b0 with its list_then_sum.patch (above); part 2's, branch warp-sync, never landed (a
#          fresh clone lacks it, and part 2's two .next steps fail without it)
#   .prev  main before the fewer-reciprocals change (66d7ec1), the same way
# The 256-thread grid loop is made here, from this tree.
case "${1:-}" in
  [0-9]|[12][0-9]|3[0-9]|4[0-9]) ;;
  *) echo "card_batch.sh: part must be 0 to 49, not '${1:-}'" >&2; exit 2 ;;
esac
[ -n "${OUT:-}" ] || { echo "card_batch.sh: OUT must name the folder that comes back (the device sets it)" >&2; exit 2; }
python3 -m pip install -q --no-index --no-deps --no-compile --target /tmp/site .whl/*.whl
export PYTHONPATH=/tmp/site:.
# at most 8 files come back from $OUT: the steps write to a work folder, and after each
# step `snap` packs all of it into $OUT/batch.tgz, so a batch cut short still brings back
# what it finished
OUT_BACK=$OUT
OUT=/tmp/card_batch && rm -rf $OUT && mkdir -p $OUT
snap() { tar -czf $OUT_BACK/batch.tgz.part -C $OUT . && mv $OUT_BACK/batch.tgz.part $OUT_BACK/batch.tgz; }
# the step table's float64 bench of 5 repeats of 10 steps in tree TREE (. for this one):
# bench_in TREE LIMIT DIM SPLIT_N NAME
bench_in() { (cd $1 && PYTHONPATH=/tmp/site:. timeout $2 python3 -m studies.cli bench --backend cuda --repeats 5 --steps 10 --dim $3 --split-n $4 --precision float64 --out $OUT/$5.nc) > $OUT/$5.log 2>&1; snap; }
# one row of the step table in tree $1 (limit $2 s) at $3 particles in $4 D, as JSON in $OUT/$5.json,
# without the seed table that bench runs first (a cold card's first compile of it took 43-75 s);
# $6 the storage precision (float64 unless given)
split_in() { (cd $1 && PYTHONPATH=/tmp/site:. timeout $2 python3 -c "import json, sys; from studies.bench.step import step_split; json.dump(step_split(int(float(sys.argv[1])), steps=10, repeats=5, warmup=1, dim=int(sys.argv[2]), precision=sys.argv[3]), sys.stdout)" $3 $4 ${6:-float64}) > $OUT/$5.json 2> $OUT/$5.log; snap; }
# a fresh copy of this tree's sources at $1, without its compiled caches
copy_tree() { rm -rf $1 && mkdir $1 && cp -r sph studies reference $1 && rm -rf $1/*/__pycache__; }
# a copy of this tree at /tmp/regs$1$2 whose kernel k_$1 (forces or density) is compiled
# to at most $2 registers a thread
regs_copy() {
  copy_tree /tmp/regs$1$2
  perl -0pi -e "s/\@cuda\.jit(\(\*\*\w+\))?\n(    def k_$1\(s\))/\@cuda.jit(max_registers=$2)\n\$2/" /tmp/regs$1$2/sph/cuda_loops.py
  grep -c "max_registers=$2" /tmp/regs$1$2/sph/cuda_loops.py > $OUT/regs$1$2_patched.txt
}
# a copy of this tree at $1 whose pair kernels are capped: caps_copy DIR "forces 80" "density 56"
caps_copy() {
  local dir=$1; shift; copy_tree $dir
  for v in "$@"; do set -- $v
    perl -0pi -e "s/\@cuda\.jit(\(\*\*\w+\))?\n(    def k_$1\(s\))/\@cuda.jit(max_registers=$2)\n\$2/" $dir/sph/cuda_loops.py
  done
  grep -c "max_registers=" $dir/sph/cuda_loops.py > $OUT/$(basename $dir)_patched.txt
}
# a copy of this tree at $1 with the pair kernels' register caps taken off
nocaps_copy() {
  copy_tree $1
  sed -i -E 's/@cuda\.jit\(\*\*(FORCES|DENSITY)_JIT\)/@cuda.jit/' $1/sph/cuda_loops.py
  grep -cE '[*][*](FORCES|DENSITY)_JIT[)]' $1/sph/cuda_loops.py > $OUT/$(basename $1)_patched.txt
}
# a named scene's step by phase in tree $1 (probes/scene_split): scene_in TREE LIMIT SCENE N NAME
scene_in() { (cd $1 && PYTHONPATH=/tmp/site:. timeout $2 python3 -m probes.scene_split $3 $4) > $OUT/$5.json 2> $OUT/$5.log; snap; }
# a copy of this tree with REACH cells to a kernel support (sph/engine.py), at /tmp/reach$1
reach_copy() {
  copy_tree /tmp/reach$1
  sed -i -E "s/^REACH = [0-9]+$/REACH = $1/" /tmp/reach$1/sph/engine.py
  grep -c "^REACH = $1$" /tmp/reach$1/sph/engine.py > $OUT/reach$1_patched.txt
}
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv > $OUT/smi.txt
# the sources that ran, by their hash (the device copy carries the files, not the git history)
PYTHONPATH=. python3 -c "from studies.io.describe import code_version; print(code_version())" > $OUT/code_version.txt 2>&1; snap
case "$1" in
0)
# a short lease (~560 s at most, each step under its own timeout; a call cut short still
# brings back the steps done, most wanted first): seed agreement, the 1e7 split, the grid
# loop's phases, the 1e7 split's same-run baselines, the mesh solver's loops
# first, always: the device-compiled physics against the CPU twin, both densities, every scene, every loop
(time timeout 260 python3 -m probes.gpu_check $OUT/full --seed-only --scenes) > $OUT/full.log 2>&1; snap
timeout 90 python3 -m studies.cli bench --backend cuda --repeats 3 --split-n 1e7 --precision float64 float32 --out $OUT/split_main.nc > $OUT/split_main.log 2>&1; snap
# the grid loop's phases (clock marks) on sod-seed and at 10000 particles
timeout 60 python3 -m probes.bench_grid --n 10000 --out $OUT/grid.nc > $OUT/grid.log 2>&1; snap
# one cell to a kernel support (HEAD has four): the 1e7 split in the same call
reach_copy 1
(cd /tmp/reach1 && PYTHONPATH=/tmp/site:. timeout 60 python3 -m studies.cli bench --backend cuda --repeats 3 --split-n 1e7 --out $OUT/split_reach1.nc) > $OUT/split_reach1.log 2>&1; snap
(cd .base && PYTHONPATH=/tmp/site:. timeout 60 python3 -m studies.cli bench --backend cuda --repeats 3 --split-n 1e7 --out $OUT/split_base.nc) > $OUT/split_base.log 2>&1; snap
timeout 80 python3 -m studies.cli bench-mesh sod --cells 400 800 3200 --run cpu cuda-block cuda-phases --out $OUT/mesh.nc > $OUT/mesh.log 2>&1; snap
;;
1)
# CUDA against the CPU twin, seed and every scene
(time timeout 260 python3 -m probes.gpu_check $OUT/full --seed-only --scenes) > $OUT/full.log 2>&1; snap
# the step split at 1e6 and 1e7: HEAD (with the pair-loop cuts), .base (before
# them and the unsigned index), then the mesh solver's loops, then .prev (unsigned
# neighbour indices only): the same-run ratios first, as the card may be an H200
timeout 100 python3 -m studies.cli bench --backend cuda --repeats 3 --split-n ${SPLIT_N:-1e6 1e7} --out $OUT/split_main.nc > $OUT/split_main.log 2>&1; snap
bench_at() {
  (cd .$1 && PYTHONPATH=/tmp/site:. timeout 100 python3 -m studies.cli bench --backend cuda --repeats 3 --split-n ${SPLIT_N:-1e6 1e7} --out $OUT/split_$1.nc) > $OUT/split_$1.log 2>&1; snap
}
bench_at base
# MUSCL / Godunov: the CPU against the GPU's one-block time loop and its launch per phase
timeout 100 python3 -m studies.cli bench-mesh sod --cells 400 800 3200 6400 --run cpu cuda-block cuda-phases --out $OUT/mesh.nc > $OUT/mesh.log 2>&1; snap
bench_at prev
;;
2)
# the grid loop's step split at HEAD
(time timeout 80 python3 -m probes.bench_grid --n 4000 10000 16000 --out $OUT/grid.nc) > $OUT/grid.log 2>&1; snap
# the grid loop with the candidate's warp barriers in the team sums
(cd .next && time PYTHONPATH=/tmp/site:. timeout 60 python3 -m probes.bench_grid --n --out $OUT/grid_next.nc) > $OUT/grid_next.log 2>&1; snap
# a 256-thread grid loop (static: 255 registers and no spills, against 64 and 452 B of spill stores)
rm -rf /tmp/next2 && mkdir /tmp/next2 && cp -r sph studies reference /tmp/next2
sed -i 's/^SCAN_THREADS = 64 if config.ENABLE_CUDASIM else 1024 /SCAN_THREADS = 64 if config.ENABLE_CUDASIM else 256 /' /tmp/next2/sph/cuda_sort.py
grep -c "else 256 " /tmp/next2/sph/cuda_sort.py > $OUT/next2_patched.txt
(cd /tmp/next2 && PYTHONPATH=/tmp/site:. timeout 60 python3 -m probes.bench_grid --n --out $OUT/grid_next2.nc) > $OUT/grid_next2.log 2>&1; snap
# the candidate must give main's grid-loop results bit for bit
timeout 60 python3 -m studies.cli run sod-seed --backend cuda --out $OUT/seed_main.nc > $OUT/seed_main.log 2>&1; snap
(cd .next && PYTHONPATH=/tmp/site:. timeout 60 python3 -m studies.cli run sod-seed --backend cuda --out $OUT/seed_next.nc) > $OUT/seed_next.log 2>&1; snap
python3 -c "import sys, xarray as xr; a, b = (xr.open_dataset(f, engine='h5netcdf') for f in sys.argv[1:]); print('seed main vs candidate, max |diff|:', {k: float(abs(a[k] - b[k]).max()) for k in ('rho', 'v', 'e', 'h')}, 'steps', a.attrs['steps'], b.attrs['steps'], 'loop', a.attrs['loop'], b.attrs['loop'])" $OUT/seed_main.nc $OUT/seed_next.nc > $OUT/seed_ab.txt 2>&1; snap
# where the grid loop's warps stall: one launch of 50 steps on sod-seed
timeout 90 ncu --clock-control none --kernel-name regex:grid_loop --launch-skip 1 --launch-count 1 \
  --section SpeedOfLight --section WarpStateStats --section SchedulerStats --section InstructionStats \
  --section LaunchStats --metrics 'regex:smsp__average_warps_issue_stalled_.*_per_issue_active\.ratio' \
  python3 -m probes.bench_grid --n --steps 50 > $OUT/ncu_grid.txt 2>&1; snap
# what holds k_density and k_forces at 1e6 particles (launched per phase): pipes, stalls, cache
timeout 90 ncu --clock-control none --kernel-name regex:'k_forces|k_density' --launch-skip 20 --launch-count 2 \
  --section SpeedOfLight --section ComputeWorkloadAnalysis --section MemoryWorkloadAnalysis \
  --section WarpStateStats --section InstructionStats --section Occupancy --section LaunchStats \
  --metrics 'regex:smsp__average_warps_issue_stalled_.*_per_issue_active\.ratio,regex:sm__inst_executed_pipe_.*_per_cycle_active\.ratio' \
  python3 -m studies.cli bench --backend cuda --repeats 1 --split-n 1e6 > $OUT/ncu_pairs.txt 2>&1; snap
# classic Sod at 6400 and 12800 particles, now in the grid loop (L1 9.049e-4, 7.651e-4)
for n in 6400 12800; do timeout 45 python3 -m studies.cli run sod --n $n --backend cuda > $OUT/run_$n.log 2>&1; done; snap
;;
3)
# the radial problems at the issue's resolutions (each size written as it finishes):
# Sedov 3D's front within 1% and its order over >= 3 sizes, Noh 3D within 10% of 64,
# Noh 2D within 5% of 16
(time timeout 240 python3 -m probes.radial_runs $OUT/radial --keep 12000 sedov-3d:48 sedov-3d:64 sedov-3d:96 sedov-3d:128) > $OUT/sedov3d.log 2>&1; snap
(time timeout 150 python3 -m probes.radial_runs $OUT/radial --keep 12000 noh-3d:64 noh-3d:100 noh-3d:128) > $OUT/noh3d.log 2>&1; snap
(time timeout 120 python3 -m probes.radial_runs $OUT/radial --keep 12000 noh-2d:400 noh-2d:800) > $OUT/noh2d.log 2>&1; snap
;;
4)
# adaptive h (eta 1.2) with the switch and conductivity on the radial problems: the 3D
# implosion's 64x compression shrinks h 4x behind the shock, where fixed h smooths the
# plateau across it
ADAPT="--set terms=summation-density,momentum,energy,monaghan-viscosity,viscosity-switch,artificial-conductivity,adaptive-h --set eta=1.2 --tag adaptive"
(time timeout 200 python3 -m probes.radial_runs $OUT/radial --keep 12000 $ADAPT noh-3d:40 noh-3d:64 noh-3d:100) > $OUT/noh3d_adaptive.log 2>&1; snap
(time timeout 150 python3 -m probes.radial_runs $OUT/radial --keep 12000 $ADAPT sedov-3d:48 sedov-3d:64 sedov-3d:96) > $OUT/sedov3d_adaptive.log 2>&1; snap
(time timeout 100 python3 -m probes.radial_runs $OUT/radial --keep 12000 $ADAPT noh-2d:200 noh-2d:400) > $OUT/noh2d_adaptive.log 2>&1; snap
;;
5)
# the Sedov 3D study (48^3 to 128^3, both densities): its cases (the whole particle sets)
# stay on the card's machine; the dataset and figures come back
(time timeout 450 python3 -m studies.cli study studies/sedov_3d.toml --backend cuda --out /tmp/sedov_3d) > $OUT/sedov_3d_study.log 2>&1
mkdir -p $OUT/sedov_3d && cp /tmp/sedov_3d/*.nc /tmp/sedov_3d/*.png $OUT/sedov_3d/; snap
;;
6)
# the search by rows of cells with two cells to a support in 2D/3D, against .base (the
# tree of parts 3-5: one cell to a support, a lookup a cell; with probes/ copied in), in
# one call: sedov-3d at 64^3 each, then the new search's CUDA against its CPU twin
(cd .base && PYTHONPATH=/tmp/site:. timeout 60 python3 -m probes.radial_runs $OUT/base --keep 1000 sedov-3d:64 noh-3d:64) > $OUT/base.log 2>&1; snap
timeout 60 python3 -m probes.radial_runs $OUT/rows --keep 1000 sedov-3d:64 noh-3d:64 > $OUT/rows.log 2>&1; snap
(time timeout 150 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=sedov-3d --scene=noh-2d) > $OUT/check.log 2>&1; snap
;;
7)
# the levelled search (adaptive h): CUDA against its CPU twin on a 3D and a 1D adaptive
# scene, Noh 3D with adaptive h at the issue's sizes (plateau within 10% of 64), then the
# one-level search of .base (main before levels) on the same run for the ratio
(time timeout 170 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=noh-3d-adaptive --scene=sod-adaptive-switch) > $OUT/check.log 2>&1; snap
ADAPT="--set terms=summation-density,momentum,energy,monaghan-viscosity,viscosity-switch,artificial-conductivity,adaptive-h --set eta=1.2 --tag adaptive"
(time timeout 300 python3 -m probes.radial_runs $OUT/levels --keep 12000 $ADAPT noh-3d:40 noh-3d:64 noh-3d:100 noh-3d:128) > $OUT/noh3d_levels.log 2>&1; snap
(cd .base && PYTHONPATH=/tmp/site:. timeout 90 python3 -m probes.radial_runs $OUT/base --keep 1000 $ADAPT noh-3d:40) > $OUT/base.log 2>&1; snap
;;
9)
# solids: CUDA against its CPU twin on the piston (1D, 2D), the plate and the rings, then
# the plate's period at the resolutions the CPU cannot reach (n = 16, 24, 32 across its
# thickness, 2,560 to 10,240 particles, some 100,000 to 200,000 steps), each run's
# Solution with its tip series
(time timeout 240 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=piston-1d --scene=piston-2d --scene=plate-2d --scene=rings-2d) > $OUT/check.log 2>&1; snap
for run in plate-2d:16:100 plate-2d:24:100 plate-2d:32:120; do
  IFS=: read -r scene n limit <<< "$run"
  timeout $limit python3 -m studies.cli run $scene --n $n --backend cuda --out $OUT/$scene-n$n.nc > $OUT/$scene-n$n.log 2>&1; snap
done
;;
8)
# liquids: CUDA against its CPU twin on the tank and dam-break scenes (2D and 3D), then
# the dam breaks at the finest spacings (H/160, H/320 for Koshizuka & Oka's front, H/80,
# H/160 for Buchner's P1) and the 3D tank, each run's Solution with its probe series
(time timeout 220 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=hydrostatic-2d --scene=dam-break-2d --scene=dam-break-2d-buchner --scene=hydrostatic-3d) > $OUT/check.log 2>&1; snap
# scene:n:seconds, most wanted first (the 3D tank at n = 40: 64,000 particles, some 27,000 steps)
for run in dam-break-2d:160:90 dam-break-2d-buchner:320:120 hydrostatic-3d:20:90 dam-break-2d:320:120 hydrostatic-3d:40:200; do
  IFS=: read -r scene n limit <<< "$run"
  timeout $limit python3 -m studies.cli run $scene --n $n --backend cuda --out $OUT/$scene-n$n.nc > $OUT/$scene-n$n.log 2>&1; snap
done
;;
10)
# the 2D/3D split mesh: CUDA against the CPU (bench-mesh's diff column), the 3D rate at
# 256^3 (the issue's 1e9 cell-updates/s) and 2D at 4096^2 against the copy bandwidth,
# Sedov 3D's front at 128^3 and 256^3 to t_end, then part 7's last step (.base from
# .base.tgz: main before levels)
(time timeout 150 python3 -m studies.cli bench-mesh sedov-3d --cells 64 128 --steps 20 --repeats 3 --run cpu cuda --out $OUT/mesh3d_check.nc) > $OUT/mesh3d_check.log 2>&1; snap
(time timeout 90 python3 -m studies.cli bench-mesh sedov-3d --cells 256 --steps 30 --repeats 5 --run cuda --out $OUT/mesh3d_256.nc) > $OUT/mesh3d_256.log 2>&1; snap
(time timeout 90 python3 -m studies.cli bench-mesh isentropic-vortex --cells 1024 4096 --steps 30 --repeats 5 --run cuda --out $OUT/mesh2d.nc) > $OUT/mesh2d.log 2>&1; snap
(time timeout 60 python3 -m studies.cli reference sedov-3d --cells 128 --backend cuda --out $OUT/sedov3d_128.nc) > $OUT/sedov3d_128.log 2>&1; snap
(time timeout 90 python3 -m studies.cli reference sedov-3d --cells 256 --backend cuda) > $OUT/sedov3d_256.log 2>&1; snap
rm -rf .base && tar -xzf .base.tgz
ADAPT="--set terms=summation-density,momentum,energy,monaghan-viscosity,viscosity-switch,artificial-conductivity,adaptive-h --set eta=1.2 --tag adaptive"
(time timeout 90 python3 -m probes.radial_runs $OUT/levels --keep 1000 $ADAPT noh-3d:40) > $OUT/levels40.log 2>&1; snap
(cd .base && time PYTHONPATH=/tmp/site:. timeout 90 python3 -m probes.radial_runs $OUT/base --keep 1000 $ADAPT noh-3d:40) > $OUT/base.log 2>&1; snap
;;
11)
# the mesh study at the issue's sizes on the card (vortex to 512^2, Sedov 2D to 1024^2 and
# 3D to 256^3, the 2D Riemann problems at 1024^2, Kelvin-Helmholtz 256^2 to 2048^2): its
# records, summary and figures come back
(time timeout 500 python3 -m studies.cli meshes --out $OUT/meshes --plan card --backend cuda) > $OUT/meshes.log 2>&1; snap
;;
12)
# Sedov 3D's error against cost, SPH and the mesh on the same card (issue 38, item 4): the
# SPH study at 48^3-96^3 with continuity density, then the mesh study's Sedov 3D beside it
sed -e 's/^resolution = .*/resolution = [48, 64, 96]/' -e 's/^density = .*/density = ["continuity"]/' studies/sedov_3d.toml > /tmp/sedov_3d_card.toml
(time timeout 170 python3 -m studies.cli study /tmp/sedov_3d_card.toml --backend cuda --no-plots --out $OUT/sph) > $OUT/sph.log 2>&1; snap
(time timeout 100 python3 -m studies.cli meshes --out $OUT/meshes --only sedov-3d --plan card --backend cuda --sph $OUT/sph/sedov_3d_card.nc) > $OUT/meshes.log 2>&1; snap
;;
13)
# the 3D full step against N (issue 38, item 1), float64 and float32 storage: the Sedov
# box from 1e4 to 1e7; the 2D batch sweep (item 3); then 3e7 alone (fewer steps)
b() { timeout $1 python3 -m studies.cli bench --backend cuda --repeats ${4:-5} --steps ${5:-10} --dim $2 --split-n $3 --precision float64 float32 --out $OUT/$6.nc > $OUT/$6.log 2>&1; snap; }
b 240 3 "1e4 1e5 1e6 1e7" 5 10 step3d
timeout 100 python3 -m studies.cli bench-batch --dim 2 --cases 32 --out $OUT/batch2d.nc > $OUT/batch2d.log 2>&1; snap
b 150 3 "3e7" 3 4 step3d_3e7
;;
14)
# the 2D full step against N
b() { timeout $1 python3 -m studies.cli bench --backend cuda --repeats ${4:-5} --steps ${5:-10} --dim $2 --split-n $3 --precision float64 float32 --out $OUT/$6.nc > $OUT/$6.log 2>&1; snap; }
b 200 2 "1e4 1e5 1e6 1e7" 5 10 step2d
# sod-seed's time loop: engine.run against the grid loop's own time, and the host's profile
timeout 90 python3 -m probes.seed_host_profile $OUT > $OUT/seed_host.log 2>&1; snap
;;
15)
# Noh 3D with adaptive h one size up from part 7's 128^3 (plateau 56.7 against the 57.6
# that is within 10% of 64): 160^3, 4.1e6 particles, ~300 s predicted from part 7's rate
ADAPT="--set terms=summation-density,momentum,energy,monaghan-viscosity,viscosity-switch,artificial-conductivity,adaptive-h --set eta=1.2 --tag adaptive"
(time timeout 520 python3 -m probes.radial_runs $OUT/levels --keep 12000 $ADAPT noh-3d:160) > $OUT/noh3d_160.log 2>&1; snap
;;
16)
# the Taylor bar (issue 37) on the card: CUDA against its CPU twin, then 24 and 32 across
# (36,000 and 86,000 particles) at Johnson & Cook's 146 m/s and Wilkins & Guinan's 210
(time timeout 200 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=taylor-bar-3d) > $OUT/check.log 2>&1; snap
for run in 24: 32: 24:210; do
  IFS=: read -r n v <<< "$run"
  (time timeout 150 python3 -m studies.cli run taylor-bar-3d --n $n ${v:+--set v=$v} --backend cuda --out $OUT/taylor_${n}_${v:-146}.nc) > $OUT/taylor_${n}_${v:-146}.log 2>&1; snap
done
;;
17)
# sod-seed's host share with the checks' buffers kept and only the output saved (HEAD)
# against main before that (.base: carry it, made from 2173954 with probes/ copied in),
# same card; then the 2D batch sweep alone, which part 13's 100 s did not finish
timeout 90 python3 -m probes.seed_host_profile $OUT/head > $OUT/seed_host.log 2>&1; snap
(cd .base && PYTHONPATH=/tmp/site:. timeout 90 python3 -m probes.seed_host_profile $OUT/base) > $OUT/seed_host_base.log 2>&1; snap
timeout 300 python3 -m studies.cli bench-batch --dim 2 --cases 32 --out $OUT/batch2d.nc > $OUT/batch2d.log 2>&1; snap
;;
18)
# the pair list (issue 38): the 3D step at 1e6 and 1e7 at HEAD and at .base (main before
# it, 74bfa73, with probes/ copied in: carry .base) on one card; CUDA against the CPU twin
# on the scenes that now list pairs (3D and 2D, walls and none, gas, liquid, solid)
b() { timeout $1 python3 -m studies.cli bench --backend cuda --repeats 5 --steps 10 --dim $2 --split-n $3 --precision $4 --out $OUT/$5.nc > $OUT/$5.log 2>&1; snap; }
b 150 3 "1e6 1e7" "float64 float32" step3d_list
(cd .base && PYTHONPATH=/tmp/site:. timeout 120 python3 -m studies.cli bench --backend cuda --repeats 5 --steps 10 --dim 3 --split-n 1e6 1e7 --precision float64 --out $OUT/step3d_base.nc) > $OUT/step3d_base.log 2>&1; snap
(time timeout 240 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=sedov-3d --scene=hydrostatic-3d --scene=taylor-bar-3d --scene=sedov-2d --scene=dam-break-2d) > $OUT/check.log 2>&1; snap
;;
19)
# the pair list in 2D (HEAD against .base, as part 18), the 3D step at 3e7, and CUDA
# against the CPU twin on the two 3D scenes part 18's 240 s did not reach
b() { timeout $1 python3 -m studies.cli bench --backend cuda --repeats 5 --steps 10 --dim $2 --split-n $3 --precision $4 --out $OUT/$5.nc > $OUT/$5.log 2>&1; snap; }
b 120 2 "1e6 1e7" float64 step2d_list
(cd .base && PYTHONPATH=/tmp/site:. timeout 120 python3 -m studies.cli bench --backend cuda --repeats 5 --steps 10 --dim 2 --split-n 1e6 1e7 --precision float64 --out $OUT/step2d_base.nc) > $OUT/step2d_base.log 2>&1; snap
timeout 200 python3 -m studies.cli bench --backend cuda --repeats 3 --steps 4 --dim 3 --split-n 3e7 --precision float64 --out $OUT/step3d_3e7_list.nc > $OUT/step3d_3e7_list.log 2>&1; snap
(time timeout 200 python3 -m probes.gpu_check $OUT/check --scenes-only --scene=sedov-3d --scene=taylor-bar-3d) > $OUT/check.log 2>&1; snap
;;
20)
# the Taylor bar with Johnson & Cook's strain-rate and thermal factors (term johnson-cook,
# issue 37): 24 across at 146 m/s and Wilkins & Guinan's six speeds, then 32, 12 and 16
# across at 146 m/s for the length's convergence
JC="--set terms=continuity-density,momentum,stiff-eos,elastic,von-mises,kernel-correction,monaghan-viscosity,johnson-cook"
for run in 24:146 24:210 24:153 24:183 24:89 24:123 24:204 32:146 12:146 16:146; do
  IFS=: read -r n v <<< "$run"
  (time timeout 120 python3 -m studies.cli run taylor-bar-3d --n $n --set v=$v $JC --backend cuda --out /tmp/taylor_jc_${n}_${v}.nc) > $OUT/taylor_jc_${n}_${v}.log 2>&1; snap
done
;;
21)
# the batch with a group of blocks a case (issue 38's 10x), most wanted first: the 2D sweep
# of 32 cases of 64^2 at HEAD and at .base (50f41ca, one block a case, with probes/ copied
# in: carry .base), same card; then 32 cases of 128^2 (16,384 particles a case, batched
# only from this change), 64 cases (2 blocks a case), 16 (the same 4 a case: the
# particles cap it) and the 1D sweep (one a case: 600-1000 particles fill one block)
bb() { timeout $1 python3 -m studies.cli bench-batch --dim $2 --cases $3 ${5:+--n $5} --out $OUT/$4.nc > $OUT/$4.log 2>&1; snap; }
# (the first try, 2026-12-23, gave each step 60-120 s: none finished, .base's neither)
bb 240 2 32 batch2d_32
(cd .base && PYTHONPATH=/tmp/site:. timeout 200 python3 -m studies.cli bench-batch --dim 2 --cases 32 --out $OUT/batch2d_32_base.nc) > $OUT/batch2d_32_base.log 2>&1; snap
bb 200 2 32 batch2d_32_128 128
bb 120 2 64 batch2d_64
bb 120 2 16 batch2d_16
bb 120 1 32 batch1d_32
;;
22)
# SPHERIC test 2 (issue 36): MARIN's 3D dam break on a box at n = 58, 116 and 145 (70,000,
# 570,000 and 1.1 million particles, the issue's >= 1e6), continuity density; the runs'
# Solutions stay in /tmp (the finest is ~100 MB), the table and figure come back
# each call resumes the coarser runs from /tmp/st2/runs, so the table holds every n done
# the issue's >= 1e6 first (n = 145 alone), then 116 and 58
# (2026-12-24: none of the three finished in 330, 150 and 90 s on an H200, and none said how
# far it got: the study now prints a pace line every 30 s, unbuffered, and n = 145 takes
# the call's ${LIMIT22:-330} s alone where LIMIT22 is set, stopping with its checkpoint
# written, and a call after it on the warm machine goes on from there)
export PYTHONUNBUFFERED=1
ns=""
runs="145:330 116:150 58:90"
[ -n "${LIMIT22:-}" ] && runs="145:$LIMIT22"
for run in $runs; do
  IFS=: read -r n limit <<< "$run"; ns="$ns $n"
  (time timeout $limit python3 -m studies.cli liquids --out /tmp/st2 --scenes spheric-test2 --n $ns --density continuity --backend cuda) > $OUT/spheric_$n.log 2>&1
  ls -la --time-style=full-iso /tmp/st2/runs > $OUT/spheric_runs_$n.txt 2>&1
  python3 -c "import sys, xarray as xr; ds = xr.open_dataset(sys.argv[1], engine='h5netcdf'); ds[[v for v in ds.data_vars if 'time' in ds[v].dims]].to_netcdf(sys.argv[2], engine='h5netcdf')" /tmp/st2/runs/spheric-test2-n$n-continuity.nc $OUT/spheric_probes_$n.nc 2>> $OUT/spheric_$n.log
  cp /tmp/st2/summary.md $OUT/spheric_summary.md; cp /tmp/st2/liquids.nc $OUT/spheric_liquids.nc; cp /tmp/st2/spheric-test2.png $OUT/; snap
done
;;
23)
# the grid loop's sort (issue 33), block 0 counting and every block permuting: first
# against the CPU twin on three 2D scenes small enough for the grid loop, then against
# .prev (073f111, where block 0 sorted alone; carry .prev) on 2D scenes whose particles
# change cells; each tree's compiles take most of a step, so two scenes, a row as each ends
(time timeout 150 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=dam-break-2d --scene=sedov-2d --scene=plate-2d) > $OUT/twin.log 2>&1; snap
# .prev's bench_grid predates --scene: give it the option, the way this tree reads it
grep -q -- '"--scene"' .prev/probes/bench_grid.py || python3 - <<'PY'
from pathlib import Path
p = Path(".prev/probes/bench_grid.py")
s = p.read_text()
s = s.replace('    args = parser.parse_args(argv)\n',
              '    parser.add_argument("--scene", nargs="*", default=[])\n    args = parser.parse_args(argv)\n', 1)
s = s.replace('[("sod", {"n": n}) for n in args.n]',
              '[("sod", {"n": n}) for n in args.n] + [(a.split(":")[0], {"n": int(a.split(":")[1])}) for a in args.scene]', 1)
p.write_text(s)
PY
for tree in head:. prev:.prev; do
  (cd ${tree#*:} && PYTHONPATH=/tmp/site:. timeout 190 python3 -m probes.bench_grid --n --scene sedov-2d:64 dam-break-2d:40 --steps 200 --out $OUT/grid_sort_${tree%%:*}.nc) > $OUT/grid_sort_${tree%%:*}.log 2>&1; snap
done
;;
24)
# the Taylor bar with johnson-cook at 48 across (~290,000 particles) at 210 m/s, the one speed
# 32 across left 3.4% long (issue 37's 3%; 24 to 32 across took 0.007 off), then 204 m/s
for v in 210 204; do
  (time timeout 280 python3 -m studies.cli run taylor-bar-3d-jc --n 48 --set v=$v --backend cuda --out /tmp/taylor_jc_48_$v.nc) > $OUT/taylor_jc_48_$v.log 2>&1; snap
done
;;
25)
# the rest of the six speeds and Johnson & Cook's 146 m/s at 48 across, five runs at once on
# the one card (each run's time loop shares the card, so its wall time is not the card's for
# one run: part 24 timed 210 and 204 m/s alone)
for v in 89 123 153 183 146; do
  (time timeout 330 python3 -m studies.cli run taylor-bar-3d-jc --n 48 --set v=$v --backend cuda --out /tmp/taylor_jc_48_$v.nc) > $OUT/taylor_jc_48_$v.log 2>&1 &
done
for v in 89 123 153 183 146; do wait -n; snap; done
;;
26)
# the permutation's stages as four straight-line functions (ptxas: the loops' stack frames
# back to .prev's, 200/288/1728 bytes for the block, grid and batch loops on sedov-2d,
# where one function branching on the stage took 728/880/2392), against .prev (073f111,
# carry .prev): the grid loop's split, then the batch sweep alone and batched, then CUDA
# against the CPU twin on the two 2D scenes part 23 left unchecked
for tree in head:. prev:.prev; do
  (cd ${tree#*:} && PYTHONPATH=/tmp/site:. timeout 150 python3 -m probes.bench_grid --n --scene sedov-2d:64 dam-break-2d:40 --steps 200 --out $OUT/grid_sort_${tree%%:*}.nc) > $OUT/grid_sort_${tree%%:*}.log 2>&1; snap
done
for tree in head:. prev:.prev; do
  (cd ${tree#*:} && PYTHONPATH=/tmp/site:. timeout 100 python3 probes/batch_speed.py 32) > $OUT/batch_speed_${tree%%:*}.log 2>&1; snap
done
(time timeout 150 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=sedov-2d --scene=plate-2d) > $OUT/twin.log 2>&1; snap
;;
27)
# CUDA against the CPU twin on sedov-2d alone (part 26's 150 s did the plate, not this)
(time timeout 500 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=sedov-2d) > $OUT/twin.log 2>&1; snap
;;
28)
# total-Lagrangian SPH (plate-2d-tl): CUDA against the CPU twin at n = 6, then the plate's
# period at 24 to 64 across on the card (the solid study's runner, resumable; its runs
# and figure under $OUT/plate-tl)
(time timeout 200 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=plate-2d-tl) > $OUT/twin.log 2>&1; snap
(time timeout 360 python3 -c "
from studies.run import solid_study
solid_study.run('$OUT/plate-tl', {'plate-2d-tl': (24, 32, 48, 64)}, 'cuda', stream=lambda l: print(l, flush=True))
") > $OUT/plate-tl.log 2>&1; snap
;;
29)
# the quadratic fit (plate-2d-tl-quadratic): CUDA against the CPU twin at n = 6 (~60 s)
(time timeout 200 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=plate-2d-tl-quadratic) > $OUT/twin.log 2>&1; snap
;;
30)
# part 29's step, then CUDA against the CPU twin on the 3D scenes (none checked since the
# grid loop's sort changed), one call each under its own limit so a slow one costs only itself
(time timeout 200 python3 -m probes.gpu_check $OUT/twin --seed-only --scenes-only --scene=plate-2d-tl-quadratic) > $OUT/twin.log 2>&1; snap
for sc in sedov-3d noh-3d hydrostatic-3d noh-3d-adaptive sod-3d; do
  (time timeout 110 python3 -m probes.gpu_check $OUT/twin_$sc --seed-only --scenes-only --scene=$sc) > $OUT/twin_$sc.log 2>&1; snap
done
;;
31)
# CUDA against the CPU twin on the 3D scenes part 30's 110 s a scene did not finish
for sc in sedov-3d noh-3d noh-3d-adaptive sod-3d; do
  (time timeout 140 python3 -m probes.gpu_check $OUT/twin_$sc --seed-only --scenes-only --scene=$sc) > $OUT/twin_$sc.log 2>&1; snap
done
;;
32)
# the search's rows trimmed to the reach's ball (issue 38): the 3D step at 1e6 and 1e7 and
# the 2D step at 1e7 at HEAD and at .base (1604efb, the whole cube of cells, with probes/:
# carry .base) on one card, then CUDA against the CPU twin on sedov-3d (the change was
# reverted: git apply reports/perf/h100_2026-12-25_trim/rows_trimmed_to_the_ball.patch first)
bench_in . 130 3 "1e6 1e7" step3d_trim
bench_in .base 110 3 "1e6 1e7" step3d_base
bench_in . 75 2 1e7 step2d_trim
bench_in .base 75 2 1e7 step2d_base
(time timeout 150 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
;;
33)
# CUDA against the CPU twin on the scenes part 31's 140 s did not finish and on sedov-2d,
# with the trimmed rows
(time timeout 280 python3 -m probes.gpu_check $OUT/twin_noh-3d-adaptive --seed-only --scenes-only --scene=noh-3d-adaptive) > $OUT/twin_noh-3d-adaptive.log 2>&1; snap
(time timeout 120 python3 -m probes.gpu_check $OUT/twin_sedov-2d --seed-only --scenes-only --scene=sedov-2d) > $OUT/twin_sedov-2d.log 2>&1; snap
;;
34)
# the pair loops' float32 screen of their candidates (issue 38): the 3D step at 1e6 and 1e7
# at HEAD and at .base (1604efb, no screen, with probes/: carry .base) on one card, CUDA
# against the CPU twin on sedov-3d, then the 2D step at 1e7 at both (the change was
# reverted: git apply reports/perf/h100_2026-12-25_screen/float32_screen.patch first)
bench_in . 130 3 "1e6 1e7" step3d_screen
bench_in .base 110 3 "1e6 1e7" step3d_base
(time timeout 140 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
bench_in . 70 2 1e7 step2d_screen
bench_in .base 70 2 1e7 step2d_base
;;
35)
# the periodic minimum image by a compare, not a float64 division a candidate, and the
# density pass's 1 / h_i for a pair of equal h (issue 38):
# the 3D step at 1e6 and 1e7 and the 2D step at 1e7 at HEAD and at .base (1604efb, with
# probes/: carry .base) on one card, then CUDA against the CPU twin on sedov-3d and sedov-2d
bench_in . 120 3 "1e6 1e7" step3d_compare
bench_in .base 110 3 "1e6 1e7" step3d_base
bench_in . 110 2 1e7 step2d_compare
bench_in .base 65 2 1e7 step2d_base
(time timeout 130 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
(time timeout 90 python3 -m probes.gpu_check $OUT/twin_sedov-2d --seed-only --scenes-only --scene=sedov-2d) > $OUT/twin_sedov-2d.log 2>&1; snap
;;
36)
# the forces pass's one reciprocal a pair for 1 / r, 1 / h, 1 / rho_j, the viscosity's 1 / d
# and 1 / rho_ij (was two or three divisions more a pair with viscosity and conductivity;
# issue 38): the 3D step at 1e6 and 1e7 and the 2D step at 1e7 against .base (0c9ecd7, with
# probes/: carry .base) on one card, then CUDA against the CPU twin on sedov-3d
bench_in . 130 3 "1e6 1e7" step3d_new
bench_in .base 110 3 "1e6 1e7" step3d_base
bench_in . 110 2 1e7 step2d_new
bench_in .base 90 2 1e7 step2d_base
(time timeout 120 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
;;
37)
# what holds the 3D pair passes at 1e6 particles (launched per phase, without the bench's
# sod-seed row, whose launches would be the ones profiled): pipes, stalls, cache; then CUDA against the CPU twin on sedov-2d
timeout 170 ncu --clock-control none --kernel-name regex:'k_forces|k_density' --launch-skip 2 --launch-count 2 \
  --section SpeedOfLight --section ComputeWorkloadAnalysis --section MemoryWorkloadAnalysis \
  --section WarpStateStats --section InstructionStats --section Occupancy --section LaunchStats \
  --section SchedulerStats \
  python3 -c "from studies.bench.step import step_split; print(step_split(1000000, steps=2, repeats=1, warmup=1, dim=3))" \
  > $OUT/ncu_pairs_3d.txt 2>&1; snap
(time timeout 100 python3 -m probes.gpu_check $OUT/twin_sedov-2d --seed-only --scenes-only --scene=sedov-2d) > $OUT/twin_sedov-2d.log 2>&1; snap
;;
48)
# the mesh study at the issue's sizes (issue 34; ~250 s at most, carry .whl), so that its
# records carry the fitted Sedov fronts: its records come back in meshes/runs, from which
# `sph-verify meshes --out reports/meshes --plan card --sph reports/sedov_3d/sedov_3d.nc`
# redraws the report here without running a case again
(time PYTHONPATH=/tmp/site:. timeout 280 python3 -m studies.cli meshes --out $OUT/meshes --plan card --backend cuda) > $OUT/meshes.log 2>&1; snap
;;
49)
# part 47's first step alone, for a lease too short for the rest (~300 s): CUDA against
# the CPU twin on sod-seed with .next (carry it: the flattened launches)
(cd .next && time PYTHONPATH=/tmp/site:. timeout 240 python3 -m probes.gpu_check $OUT/twin_seed_next --seed-only) > $OUT/twin_seed_next.log 2>&1; snap
;;
47)
# part 46's steps that ran past their limits on an H200 whose host took 1 ms a launch (the
# first compiles with it): CUDA against the CPU twin on sod-seed with .next (carry it: the
# flattened launches), the 3D step at 1e5 of .next and HEAD, the landed caps' 3D step at 1e7
(cd .next && time PYTHONPATH=/tmp/site:. timeout 300 python3 -m probes.gpu_check $OUT/twin_seed_next --seed-only) > $OUT/twin_seed_next.log 2>&1; snap
split_in .next 90 1e5 3 step3d_1e5_next
split_in . 90 1e5 3 step3d_1e5_head
split_in . 100 1e7 3 step3d_head
;;
46)
# first what the landed caps do to a scene with adaptive h, whose kernels hold the most
# registers (ptxas: noh-3d-adaptive's density 108 and 428 bytes of spill at 56, its forces
# 144 and 256 at 80): noh-3d-adaptive at n = 100 (1e6) capped (HEAD) and not; then
# the host's cost of a launch on the state records (issue 38; part 44: ~0.12 ms each at 1e6
# in 1D, which bounds the per-phase step below ~5e6): probes/launch_cost at HEAD, then the
# candidate .next (carry it: HEAD with reports/perf/patches/flat_launch.patch, each launch's
# parameters flattened once) against the CPU twin on sod-seed (its per-phase path: 570 ms
# at HEAD on an H100, part 44), the 1D step at 1e6 and the 3D step at 1e5 of both, CUDA
# against the twin on sedov-2d with .next (the gather's swap); then the landed caps' 3D
# step at 1e7 in float64 and float32 storage (the issue's 4e8 and 7e8)
nocaps_copy /tmp/nocaps
cp -r probes /tmp/nocaps/
scene_in . 100 noh-3d-adaptive 100 noh3d_caps
scene_in /tmp/nocaps 100 noh-3d-adaptive 100 noh3d_nocaps
timeout 120 python3 -m probes.launch_cost 1e5 > $OUT/launch_cost.json 2> $OUT/launch_cost.log; snap
(cd .next && time PYTHONPATH=/tmp/site:. timeout 120 python3 -m probes.gpu_check $OUT/twin_seed_next --seed-only) > $OUT/twin_seed_next.log 2>&1; snap
split_in .next 60 1e6 1 step1d_1e6_next
split_in . 60 1e6 1 step1d_1e6_head
split_in .next 60 1e5 3 step3d_1e5_next
split_in . 60 1e5 3 step3d_1e5_head
(cd .next && time PYTHONPATH=/tmp/site:. timeout 100 python3 -m probes.gpu_check $OUT/twin_sedov-2d_next --seed-only --scenes-only --scene=sedov-2d) > $OUT/twin_sedov-2d_next.log 2>&1; snap
split_in . 100 1e7 3 step3d_head
split_in . 100 1e7 3 step3d_f32 float32
;;
45)
# what part 42's caps do to the rest before they land, and where the 1D sort in place pays
# (part 44: 1.17x at 1e7, 0.82x at 1e6, where the step is the host's launches): CUDA
# against the CPU twin on sedov-3d and hydrostatic-3d with both caps; the 1D step at 1e7
# capped; the 1D step at 2e6, 3e6 and 5e6 of HEAD and .base (a5a8613 with probes/: carry .base)
caps_copy /tmp/caps "forces 80" "density 56"
cp -r probes /tmp/caps/
(cd /tmp/caps && time PYTHONPATH=/tmp/site:. timeout 120 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
(cd /tmp/caps && time PYTHONPATH=/tmp/site:. timeout 120 python3 -m probes.gpu_check $OUT/twin_hydro-3d --seed-only --scenes-only --scene=hydrostatic-3d) > $OUT/twin_hydro-3d.log 2>&1; snap
split_in /tmp/caps 90 1e7 1 step1d_caps
for n in 2e6 3e6 5e6; do split_in . 60 $n 1 step1d_${n}_head; split_in .base 60 $n 1 step1d_${n}_base; done
;;
44)
# the 1D sort in place, skipped where the keys come out in order (issue 38): first CUDA
# against the CPU twin on sod-seed (the change is landed and has not run on a card), then
# the 1D step at 1e7 and 1e6 of HEAD against .base (a5a8613 with probes/: carry .base),
# then the 3D step at 1e6 of both (unchanged but for one value read a sort kernel)
(time timeout 100 python3 -m probes.gpu_check $OUT/twin_seed --seed-only) > $OUT/twin_seed.log 2>&1; snap
split_in . 100 1e7 1 step1d_head
split_in .base 90 1e7 1 step1d_base
split_in . 60 1e6 1 step1d_1e6_head
split_in .base 60 1e6 1 step1d_1e6_base
split_in . 90 1e6 3 step3d_1e6_head
split_in .base 90 1e6 3 step3d_1e6_base
;;
43)
# the divergence of the capped pair passes at 1e6 in 3D (issue 38): the threads a warp
# instruction runs on average (of 32), the branches' uniformity, the instruction mix, in a
# copy of HEAD with part 42's caps
caps_copy /tmp/caps "forces 80" "density 56"
(cd /tmp/caps && PYTHONPATH=/tmp/site:. timeout 240 ncu --clock-control none --kernel-name regex:'k_forces|k_density' \
  --launch-skip 2 --launch-count 2 --section InstructionStats --section SourceCounters --section WarpStateStats \
  --section LaunchStats --section Occupancy \
  --metrics smsp__thread_inst_executed_per_inst_executed.ratio,smsp__sass_average_branch_targets_threads_uniform.pct,smsp__inst_executed.sum,smsp__thread_inst_executed.sum \
  python3 -c "from studies.bench.step import step_split; print(step_split(1000000, steps=2, repeats=1, warmup=1, dim=3))") \
  > $OUT/ncu_simt_3d.txt 2>&1; snap
;;
42)
# issue 38: both pair kernels capped (forces at 80 registers, density at 56: part 40's best
# of each alone) in one copy of HEAD: the 3D step at 1e7, and HEAD's on the same card; then whether the caps serve the
# scenes whose kernels hold more (ptxas: a liquid's forces 132 registers and 208 bytes of
# spill at 80, a solid's 164 and 360): hydrostatic-3d at n = 100 and taylor-bar-3d at n = 70
# (about 1e6 particles each) capped and not; the 2D step at 1e7 capped and not
caps_copy /tmp/caps "forces 80" "density 56"
cp -r probes /tmp/caps/
split_in /tmp/caps 110 1e7 3 step3d_caps
split_in . 100 1e7 3 step3d_head
scene_in . 90 hydrostatic-3d 100 hydro3d_head
scene_in /tmp/caps 90 hydrostatic-3d 100 hydro3d_caps
split_in /tmp/caps 80 1e7 2 step2d_caps
split_in . 80 1e7 2 step2d_head
scene_in . 80 taylor-bar-3d 70 taylor3d_head
scene_in /tmp/caps 80 taylor-bar-3d 70 taylor3d_caps
split_in . 100 1e5 3 step3d_1e5
;;
41)
# issue 38's targets not measured since the pair passes changed, at HEAD: the 3D step at 1e7
# in float32 storage (target 7e8 particle-steps/s), the 1D step at 1e7 (3e9) in float64 and
# float32, the 2D step at 1e7 in float32, and the 3D cost exponent's rows at 1e5 and 3e7
split_in . 120 1e7 3 step3d_f32 float32
split_in . 90 1e7 1 step1d_f64
split_in . 80 1e7 1 step1d_f32 float32
split_in . 90 1e7 2 step2d_f32 float32
split_in . 60 1e5 3 step3d_1e5
split_in . 150 3e7 3 step3d_3e7
;;
40)
# issue 38, against .base (52213b4 with probes/: carry .base) on one card: HEAD, whose search
# finds a row's wrapped-round pieces empty before it finds the row, wraps a periodic axis
# by a compare (no 64-bit remainder) and finds the particle's cell once a level; then the pair passes' registers (ncu, part 37:
# forces 123 a thread, 23% occupancy, latency bound; density 62, 41%, issue bound): copies
# of HEAD with k_forces capped at 96, 80 and 64 registers and k_density at 56 and 48; the 2D step
# of HEAD and .base; CUDA against the CPU twin on sedov-3d
split_in . 120 1e7 3 step3d_head
split_in .base 100 1e7 3 step3d_base
for v in "forces 96" "forces 80" "forces 64" "density 56" "density 48"; do
  set -- $v; regs_copy $1 $2; split_in /tmp/regs$1$2 100 1e7 3 step3d_$1$2
done
split_in . 90 1e7 2 step2d_head
split_in .base 80 1e7 2 step2d_base
(time timeout 150 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
;;
39)
# part 38 again, trimmed to what its 600 s did not reach (the cold card's compiles took it):
# the 3D step at 1e7 of the candidate .next and of HEAD (part 38 timed .base: 48.04 ms), then
# CUDA against the CPU twin on sedov-3d with the candidate
split_in .next 240 1e7 3 step3d_two
split_in . 170 1e7 3 step3d_head
(cd .next && time PYTHONPATH=/tmp/site:. timeout 150 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
;;
38)
# issue 38, against .base (4e0af87, with probes/: carry .base) on one card: HEAD, whose pair
# loops read particle i and the box once a particle, not once a candidate, and the
# candidate .next (carry it), fdf09b0 with its reports/perf/patches/list_then_sum.patch applied
# (the density pass lists a particle's neighbours, then sums over the list; kept out of
# main for the compile time it adds until a card shows what it gains): the 3D step at 1e6
# and 1e7 of all three, the 2D step at 1e7 of the candidate and .base, CUDA against the
# CPU twin on sedov-3d with the candidate
bench_in .next 130 3 "1e6 1e7" step3d_two
bench_in . 110 3 "1e6 1e7" step3d_head
bench_in .base 110 3 "1e6 1e7" step3d_base
bench_in .next 90 2 1e7 step2d_two
bench_in .base 80 2 1e7 step2d_base
(cd .next && time PYTHONPATH=/tmp/site:. timeout 110 python3 -m probes.gpu_check $OUT/twin_sedov-3d --seed-only --scenes-only --scene=sedov-3d) > $OUT/twin_sedov-3d.log 2>&1; snap
;;
esac
