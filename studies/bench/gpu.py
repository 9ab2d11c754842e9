"""The CUDA step split per kernel, against the card's own bandwidth floor.

For a Sod-type scene (free ends, uniform h) at each particle count: the median time of
a whole step launched per phase (CUDA events around 20 steps, after warm-up,
repeated) and, up to GRID_LOOP_BENCH_MAX particles, of the cooperative-grid time loop
(beyond the engine's GRID_LOOP_MAX, to find where it stops paying), and up to
ONE_BLOCK_MAX of the one-block loop, the median time of
each launch group of the step (an event between launches), the bytes each group must
move (each array it touches read or written once: `BYTES`), and the floor those bytes
give at the copy bandwidth measured on the same card in the same run."""
import statistics

import numpy as np

from sph import state as S
from sph import engine
from studies import scenes

# Arrays each launch group must read and write once per particle and step (1D, so pos,
# vel, acc are one value each). Neighbour re-reads are taken to hit cache.
BYTES_READ = {
    "advance": ("pos", "vel", "acc", "e", "de"), "keys": ("pos",), "count": ("keys",),
    "scan": (), "scatter": ("keys", "order"), "gather": S.PERMUTED + ("order",),
    "density": ("pos", "m", "h", "e", "kind"),
    "forces": ("pos", "vel", "m", "h", "rho", "e", "p", "c", "kind"),
    "reduce_dt": ("dt_i", "kind"),
    "correct": ("pid", "pos", "vel", "acc", "acc_old", "rho", "e", "de", "de_old", "kind"),
    "finish": ()}
BYTES_WRITTEN = {
    "advance": ("pos", "vel", "acc_old", "e", "de_old"), "keys": ("keys",), "count": (),
    "scan": (), "scatter": ("order",), "gather": S.PERMUTED, "density": ("rho", "p", "c"),
    "forces": ("acc", "de", "dt_i"), "reduce_dt": (), "correct": ("vel", "e", "code"), "finish": ()}
INTEGER_SIZE = {"kind": 4, "pid": 8, "keys": 8, "order": 8, "code": 8}
# up to about 1e5 particles (block 0 alone sorts in the grid loop: ~100 a thread there)
GRID_LOOP_BENCH_MAX = 200_000


def bytes_per_particle(phase, precision="float64"):
    return sum(INTEGER_SIZE.get(a) or engine.field_dtype(a, precision).itemsize
               for a in BYTES_READ[phase] + BYTES_WRITTEN[phase])


def copy_bandwidth(nbytes=2 << 30, repeats=20):
    """Device-to-device copy bandwidth in bytes/s, counting bytes read plus written
    (median of `repeats` copies of an `nbytes` buffer, after one warm-up)."""
    from numba import cuda
    n = nbytes // 8
    a = cuda.to_device(np.random.default_rng(0).random(n))
    b = cuda.device_array_like(a)
    b.copy_to_device(a)
    times = []
    for _ in range(repeats):
        start, stop = cuda.event(), cuda.event()
        start.record()
        b.copy_to_device(a)
        stop.record()
        stop.synchronize()
        times.append(start.elapsed_time(stop) * 1e-3)
    return 2 * n * 8 / statistics.median(times)


def scene_at(n, precision="float64"):
    problem, method = scenes.method_for("sod", {"n": n, "precision": precision})
    return scenes.build(problem, method)


def step_split(n, steps=20, repeats=7, warmup=5, precision="float64"):
    """One row of the table for a Sod scene of about n fluid particles."""
    from sph import cuda as sph_cuda
    scene = scene_at(n, precision)
    host = engine.initial_state(scene)
    host["ctl"][S.T_END] = 1e30  # time a fixed number of steps; the dt floor stays the scene's
    be = sph_cuda.CudaBackend(engine.compiled_bodies(scene), scene.n)
    be.load(host)
    be.init()
    whole_loop = {"block": np.nan, "grid": np.nan}  # the time loop in one launch
    sizes = {"block": sph_cuda.ONE_BLOCK_MAX, "grid": GRID_LOOP_BENCH_MAX}
    for loop in whole_loop:
        if scene.n <= sizes[loop]:
            be.loop = loop
            be.run_steps(warmup)
            if be.loop == loop:  # else it cannot run here (the backend warned): NaN
                whole_loop[loop] = statistics.median(be.time_steps(steps) / steps for _ in range(repeats))
    be.loop = "phases"
    be.run_steps(warmup)
    be.synchronize()
    whole = [be.time_steps(steps) / steps for _ in range(repeats)]
    split = be.profile(steps)
    ctl, fail = be.control()
    if fail[0] != S.NO_FAIL or ctl[S.DONE] != 0.0:
        raise RuntimeError(f"n = {n}: the timed run stopped (fail code {fail[0]}); its times are void")
    return {"particles": scene.n, "ms_per_step": statistics.median(whole),
            "ms_per_step_min": min(whole), "ms_per_step_max": max(whole),
            "ms_per_step_one_block": whole_loop["block"], "ms_per_step_grid_loop": whole_loop["grid"],
            "phase_ms": {k: statistics.median(v) for k, v in split.items()},
            "device": be.device}


def measure(ns, steps=20, repeats=7, precisions=("float64",)):
    """The split table for each storage precision and particle count, with the copy
    bandwidth and the floors."""
    import xarray as xr
    bandwidth = copy_bandwidth()
    tables = [_table([step_split(n, steps, repeats, precision=p) for n in ns], p, bandwidth)
              for p in precisions]
    ds = xr.concat(tables, dim="precision")
    ds.attrs.update({"copy_bandwidth_Bps": bandwidth, "steps_timed": steps, "repeats": repeats,
                     "statistic": "median over repeats of CUDA-event time of `steps_timed` steps; "
                                  "phases: median over steps with an event between launches"})
    return ds


def _table(rows, precision, bandwidth):
    import xarray as xr
    phases = list(BYTES_READ)
    per_particle = np.array([bytes_per_particle(k, precision) for k in phases], float)
    sizes = np.array([r["particles"] for r in rows])
    ms = np.array([r["ms_per_step"] for r in rows])
    phase_ms = np.array([[r["phase_ms"].get(k, 0.0) for k in phases] for r in rows])
    used = phase_ms.sum(axis=0) > 0  # density is absent with continuity density
    floor_ms = sizes[:, None] * (per_particle * used)[None, :] / bandwidth * 1e3
    big = sizes >= 10_000
    exponent = float(np.polyfit(np.log(sizes[big]), np.log(ms[big]), 1)[0]) if big.sum() >= 2 else np.nan
    return xr.Dataset(
        {"ms_per_step": ("size", ms),
         "ms_per_step_min": ("size", np.array([r["ms_per_step_min"] for r in rows])),
         "ms_per_step_max": ("size", np.array([r["ms_per_step_max"] for r in rows])),
         "ms_per_step_one_block": ("size", np.array([r["ms_per_step_one_block"] for r in rows])),
         "ms_per_step_grid_loop": ("size", np.array([r["ms_per_step_grid_loop"] for r in rows])),
         "particle_steps_per_s": ("size", sizes / (ms * 1e-3)),
         "phase_ms": (("size", "phase"), phase_ms),
         "phase_bytes_per_particle": ("phase", per_particle),
         "floor_ms": ("size", floor_ms.sum(axis=1)),
         "phase_floor_ms": (("size", "phase"), floor_ms),
         "fraction_of_floor": ("size", floor_ms.sum(axis=1) / ms),
         "cost_exponent_1e4_up": ((), exponent)},
        coords={"size": sizes, "phase": phases, "precision": precision},
        attrs={"device": rows[0]["device"]})


def print_table(ds):
    print(f"{ds.attrs['device']}: copy bandwidth {ds.attrs['copy_bandwidth_Bps'] / 1e12:.2f} TB/s (read + write)")
    for precision in ds.precision.values:
        _print_one(ds.sel(precision=precision))


def _print_one(ds):
    print(f"{ds.precision.item()}: cost exponent over N >= 1e4: {float(ds.cost_exponent_1e4_up):.3f}")
    phases = [str(p) for p in ds.phase.values]
    print(f"{'N':>9s} {'ms/step':>9s} {'spread':>13s} {'p-steps/s':>10s} {'floor ms':>9s} {'of floor':>8s}  "
          + " ".join(f"{p[:8]:>8s}" for p in phases))
    for k, n in enumerate(ds["size"].values):
        r = ds.isel(size=k)
        print(f"{n:9d} {float(r.ms_per_step):9.4f} {float(r.ms_per_step_min):6.4f}-{float(r.ms_per_step_max):6.4f} "
              f"{float(r.particle_steps_per_s):10.3e} {float(r.floor_ms):9.4f} {float(r.fraction_of_floor):8.1%}  "
              + " ".join(f"{float(v):8.4f}" for v in r.phase_ms.values))
    for n, block, grid in zip(ds["size"].values, ds.ms_per_step_one_block.values, ds.ms_per_step_grid_loop.values):
        if np.isfinite(block) or np.isfinite(grid):
            print(f"N = {n}: time loop in one launch: one block {block:.4f} ms/step, cooperative grid "
                  f"{grid:.4f} ms/step")
    print(f"{'B/particle':>9s} " + " " * 55 + " ".join(f"{int(b):8d}" for b in ds.phase_bytes_per_particle.values))
