"""Run on the GPU machine: CUDA against the CPU twin on sod-seed, both density methods,
and the time loop's speed on each. Prints a table, writes JSON to the folder given
(default: .). Per-kernel speed is `sph-verify bench --backend cuda`.

    PYTHONPATH=. python3 -m studies.gpu_check OUTDIR
"""
import json
import platform
import statistics
import sys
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


if __name__ == "__main__":
    outdir = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    result = {"host": platform.node(), "seed": compare_seed()}
    (outdir / "gpu_check.json").write_text(json.dumps(result, indent=1))
    for density, r in result["seed"].items():
        print(density, r["device"], "steps", r["steps"], "max rel diff", r["max_rel_diff"],
              "median loop s", r["wall_median_s"], "compile", r["compile_s"], "L1 rho", r["l1_rho_cuda"])
