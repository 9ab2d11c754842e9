"""Run on the GPU machine: CUDA against the CPU twin on sod-seed, both density methods,
and the time loop's speed on each. Prints a table, writes JSON to the folder given
(default: .). Per-kernel speed is `sph-verify bench --backend cuda`.

    PYTHONPATH=. python3 -m probes.gpu_check OUTDIR [--seed-only] [--scenes | --scenes-only]

--scenes adds every scene under studies/scenes (each one's own terms: adaptive h, the
switch, conductivity, pressure-energy) and sod-2d, sod-3d and gresho, CUDA against the
CPU, 2D and 3D first; --scenes-only runs those without the seed; --scene=NAME (repeated)
runs only the scenes named.
Without --seed-only the batched sweep and speed against error follow, so one call runs
the whole check.
"""
import json
import platform
import statistics
import sys
from pathlib import Path

import numpy as np

from sph import engine
from studies.io import norms
from studies.run import particles
from studies import scenes
from studies.io.atomic import write_text


def _runs(scene, backend, loop, repeats=7):
    """One run and the time loops of `repeats` more, with small scenes' loop forced to
    `loop` ("grid", "block", or "phases": launch per phase)."""
    from sph import cuda
    keep, cuda.SMALL_SCENE_LOOP = cuda.SMALL_SCENE_LOOP, loop
    try:
        first = engine.run(scene, backend=backend)
        return first, [engine.run(scene, backend=backend)["wall_s"] for _ in range(repeats)]
    finally:
        cuda.SMALL_SCENE_LOOP = keep


def _field_diffs(a, b):
    """max |b - a| / max |a| per field (max |b - a| where a is all zero): v is ~1e-12 in
    still gas, where an element-wise relative difference says nothing."""
    fields = [k for k in ("pos", "vel", "rho", "e", "S", "eps_p") if a[k].size]  # a solid's stress too
    return {k: float(np.max(np.abs(a[k] - b[k])) / (np.max(np.abs(a[k])) or 1.0)) for k in fields}


# the 2D and 3D scenes and problems at sizes whose CPU run takes seconds (sod-3d at 80
# along x: 10^4 particles, some 900 neighbours each on its dense side)
SMALLER = {"sod-2d": {"n": 200}, "sod-3d": {"n": 80}, "sedov-2d": {"n": 32}, "sedov-3d": {"n": 16},
           "noh-2d": {"n": 50}, "noh-3d": {"n": 20}, "noh-3d-adaptive": {"n": 20}, "square-pe": {"n": 16}, "gresho": {"n": 32},
           "hydrostatic-2d": {"n": 20}, "hydrostatic-3d": {"n": 10}, "dam-break-2d": {"n": 20}, "dam-break-2d-buchner": {"n": 40},
           "rings-2d": {"n": 5}, "rings-2d-plain": {"n": 5}, "plate-2d-tl": {"n": 6},
           "plate-2d-tl-quadratic": {"n": 6}}
# catalog problems run with their default method beside the scenes: the planar 2D and 3D
# tubes and the vortex
PROBLEMS = ("sod-2d", "sod-3d", "gresho")


def compare_scenes(save):
    """Every shipped scene and PROBLEMS on the CPU and on CUDA (the path the engine picks
    for each), 2D and 3D first; `save(rows)` after each, so a run cut short keeps them."""
    rows = {}
    names = scenes.names() + [p for p in PROBLEMS if p not in scenes.names()]
    chosen = [a.split("=", 1)[1] for a in sys.argv if a.startswith("--scene=")]
    names = [name for name in names if name in chosen] if chosen else names
    names.sort(key=lambda name: scenes.method_for(name, SMALLER.get(name, {}))[0].dim == 1)
    for name, over in ((name, SMALLER.get(name, {})) for name in names):
        problem, method = scenes.method_for(name, over)
        scene = scenes.build(problem, method, name)
        cpu, gpu = engine.run(scene, backend="cpu"), engine.run(scene, backend="cuda")
        rows[name] = {"steps": {"cpu": cpu["steps"], "cuda": gpu["steps"]},
                      "max_diff_over_field_max": _field_diffs(cpu["state"], gpu["state"]),
                      "device": gpu["device"]}
        save(rows)
        print(f"{name}: steps {rows[name]['steps']}, max |cuda - cpu| / max |cpu|:",
              json.dumps(rows[name]["max_diff_over_field_max"]), flush=True)
    return rows


def compare_seed():
    """CPU, the CUDA cooperative-grid and one-block loops and CUDA launch per phase on
    sod-seed, both densities."""
    problem, method = scenes.method_for("sod-seed")
    rows = {}
    for density in ("summation", "continuity"):
        m = scenes.with_density(method, density)
        scene = scenes.build(problem, m)
        paths = {"cpu": ("cpu", "grid"), "cuda-grid": ("cuda", "grid"), "cuda-block": ("cuda", "block"),
                 "cuda-phases": ("cuda", "phases")}
        runs, walls = {}, {}
        for path, (backend, loop) in paths.items():
            runs[path], walls[path] = _runs(scene, backend, loop)
        diff, scaled = {}, {}
        for path in ("cuda-grid", "cuda-block", "cuda-phases"):
            a, b = runs["cpu"]["state"], runs[path]["state"]
            diff[path] = {k: float(np.max(np.abs(a[k] - b[k]) / np.maximum(np.abs(a[k]), 1e-300)))
                          for k in ("pos", "vel", "rho", "e")}
            scaled[path] = _field_diffs(a, b)
        sol, _ = particles.run_sph(problem, m, backend="cuda")
        rows[density] = {
            "max_rel_diff": diff, "max_diff_over_field_max": scaled, "steps": {p: runs[p]["steps"] for p in runs},
            "wall_median_s": {p: statistics.median(v) for p, v in walls.items()},
            "loop_ran": {p: runs[p]["loop"] for p in runs},
            "wall_all_s": walls, "compile_s": {p: runs[p]["compile_s"] for p in runs},
            "l1_rho_cuda": norms.errors(sol, problem)["L1"]["rho"], "device": runs["cuda-grid"]["device"]}
    return rows


def speed_vs_error(particles_n=(400, 800, 1600, 3200, 6400, 12800), best_n=(720, 1200, 2400),
                   cells=(100, 200, 400, 800, 1600, 3200, 6400)):
    """Classic Sod: L1(rho) against the time loop for SPH (summation with uniform h, and
    the scene sod-adaptive-switch, both on CUDA) and MUSCL-Hancock (CUDA and CPU), each
    timed on its second run (the first compiles)."""
    from studies.run import mesh
    from studies import problems
    problem = problems.load("sod")
    rows = []
    sph_runs = (("sph-summation", "sod", particles_n), ("sph-adaptive-switch", "sod-adaptive-switch", best_n))
    for solver, scene_name, ns in sph_runs:
        for n in ns:
            _, method = scenes.method_for(scene_name, {"n": n})
            for _ in range(2):
                sol, _ = particles.run_sph(problem, method, backend="cuda")
            rows.append({"solver": solver, "backend": "cuda", "resolution": n,
                         "l1_rho": norms.errors(sol, problem)["L1"]["rho"], "wall_s": sol.attrs["wall_s"]})
    for backend in ("cuda", "cpu"):
        for c in cells:
            for _ in range(2):
                sol = mesh.run_reference(problem, "muscl", c, backend=backend)
            rows.append({"solver": "muscl", "backend": backend, "resolution": c,
                         "l1_rho": norms.errors(sol, problem)["L1"]["rho"], "wall_s": sol.attrs["wall_s"]})
    return rows


def batched_throughput(cases=32):
    """Seed-sized Sod scenes alone against batched (`sph-verify bench-batch --dim 1`)."""
    from studies.bench import batch as bench_batch
    ds = bench_batch.measure(1, cases)
    return {"cases": cases, "sequential_s": ds.attrs["sequential_s"], "batch_s": ds.attrs["batch_s"],
            "speedup": ds.attrs["speedup"], "max_rel_diff_rho": float(ds.max_rel_diff_rho.max()),
            "steps": [int(k) for k in ds.steps.values]}


if __name__ == "__main__":
    outdir = Path(next((a for a in sys.argv[1:] if not a.startswith("--")), "."))
    result = {"host": platform.node(), "seed": {} if "--scenes-only" in sys.argv else compare_seed()}
    write_text(outdir / "gpu_check.json", json.dumps(result, indent=1))
    for density, r in result["seed"].items():
        print(f"sod-seed {density} on {r['device']}: L1(rho) {r['l1_rho_cuda']:.4e}; steps {r['steps']}")
        for path, median in r["wall_median_s"].items():
            d = r["max_rel_diff"].get(path)
            worst = f"max rel diff from cpu {max(d.values()):.2e}" if d else ""
            print(f"  {path:12s} {r['loop_ran'][path]:6s} time loop median {median * 1e3:9.3f} ms  "
                  f"compile {r['compile_s'][path]:6.2f} s  {worst}")
        print("  max |cuda - cpu| / max |cpu| per field:", json.dumps(r["max_diff_over_field_max"]))
    if "--scenes" in sys.argv or "--scenes-only" in sys.argv:
        result["scenes"] = compare_scenes(lambda rows: write_text(outdir / "gpu_check.json",
                                                                  json.dumps(dict(result, scenes=rows), indent=1)))
    if "--seed-only" in sys.argv or "--scenes-only" in sys.argv:
        sys.exit(0)
    result["batched"] = batched_throughput()
    write_text(outdir / "gpu_check.json", json.dumps(result, indent=1))
    result["speed_vs_error"] = speed_vs_error()
    write_text(outdir / "gpu_check.json", json.dumps(result, indent=1))
    b = result["batched"]
    print(f"batched sweep: {b['cases']} cases, one after another {b['sequential_s']:.4f} s, batched "
          f"{b['batch_s']:.4f} s, speedup {b['speedup']:.1f}x, max rel diff {b['max_rel_diff_rho']:.1e}")
    print("classic Sod, L1(rho) against time loop:")
    for r in result["speed_vs_error"]:
        print(f"  {r['solver']:20s} {r['backend']:5s} {r['resolution']:6d}  L1 {r['l1_rho']:.3e}  {r['wall_s'] * 1e3:10.3f} ms")
