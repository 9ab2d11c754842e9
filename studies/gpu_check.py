"""Run on the GPU machine: CUDA against the CPU twin on sod-seed, and the time loop's
speed. Prints a table, writes JSON to the folder given (default: .).

    PYTHONPATH=. python3 -m studies.gpu_check OUTDIR
"""
import json
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from sph import engine
from studies import norms, particles, scenes


def compare_seed():
    problem, method = scenes.method_for("sod-seed")
    rows = {}
    for density in ("summation", "continuity"):
        m = scenes.with_density(method, density)
        scene = scenes.build(problem, m)
        runs = {b: engine.run(scene, backend=b) for b in ("cpu", "cuda")}
        diff = {}
        for key in ("pos", "vel", "rho", "e"):
            a, b = runs["cpu"]["state"][key], runs["cuda"]["state"][key]
            diff[key] = float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1e-300)))
        walls = {b: [engine.run(scene, backend=b)["wall_s"] for _ in range(7)] for b in ("cpu", "cuda")}
        sol, _ = particles.run_sph(problem, m, backend="cuda")
        rows[density] = {
            "max_rel_diff": diff, "steps": [runs[b]["steps"] for b in ("cpu", "cuda")],
            "wall_median_s": {b: statistics.median(v) for b, v in walls.items()},
            "wall_all_s": walls, "compile_s": {b: runs[b]["compile_s"] for b in runs},
            "l1_rho_cuda": norms.errors(sol, problem)["L1"]["rho"], "device": runs["cuda"]["device"]}
    return rows


def scaling(ns=(1_000, 10_000, 100_000, 1_000_000), steps=50):
    """Seconds per step of the whole step on a Sod-type scene (free ends, fixed h),
    timed after warm-up with a device synchronisation around `steps` steps."""
    from sph.cuda import CudaBackend
    out = {}
    problem, method = scenes.method_for("sod")
    for n in ns:
        scene = scenes.build(problem, dict(method, n=n))
        scene.t_end = 1e9  # never reached: time a fixed number of steps
        be = CudaBackend(engine.compiled_bodies(scene), scene.n)
        be.load(engine.initial_state(scene))
        be.init()
        be.run_steps(5)
        be.synchronize()
        times = []
        for _ in range(5):
            t = time.perf_counter()
            be.run_steps(steps)
            be.synchronize()
            times.append((time.perf_counter() - t) / steps)
        out[n] = {"s_per_step": statistics.median(times), "particles": scene.n,
                  "particle_steps_per_s": scene.n / statistics.median(times)}
    return out


if __name__ == "__main__":
    outdir = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    result = {"host": platform.node(), "seed": compare_seed(), "scaling": scaling()}
    (outdir / "gpu_check.json").write_text(json.dumps(result, indent=1))
    for density, r in result["seed"].items():
        print(density, r["device"], "steps", r["steps"], "max rel diff", r["max_rel_diff"],
              "median loop s", r["wall_median_s"], "compile", r["compile_s"], "L1 rho", r["l1_rho_cuda"])
    for n, r in result["scaling"].items():
        print(f"N={n:>9d} {r['s_per_step'] * 1e3:9.3f} ms/step {r['particle_steps_per_s']:.3e} particle-steps/s")
