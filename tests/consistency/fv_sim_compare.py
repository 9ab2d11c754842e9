"""MUSCL-Hancock and Godunov on the CPU and as CUDA kernels under numba's simulator
(NUMBA_ENABLE_CUDASIM=1 set before numba is imported): largest relative difference of
the final cells per field, and the step counts, as JSON. Used by test_fv_cuda_simulator."""
import json

import numpy as np

from reference import finite_volume, finite_volume_cuda
from studies import problems
import sim_yield

CASES = {"sod-muscl": ("sod", "muscl", "mc", ("transmissive",) * 2),
         "toro-3-godunov": ("toro-3", "godunov", "mc", ("transmissive",) * 2),
         "sod-muscl-walls": ("sod", "muscl", "vanleer", ("reflective",) * 2)}


def compare(name, cells=16):
    pname, scheme, limiter, boundary = CASES[name]
    problem = problems.load(pname)
    a, b = problem.domain
    dx = (b - a) / cells
    w0 = problem.initial(a + dx * (np.arange(cells) + 0.5))
    out = {}
    for key, solver in (("cpu", finite_volume.solve), ("cuda", finite_volume_cuda.solve)):
        out[key] = solver(w0, dx, problem.t_end, problem.gamma, scheme=scheme, limiter=limiter,
                          boundary=boundary, **({"check_every": 8} if key == "cuda" else {}))
    diff = float(np.max(np.abs(out["cpu"]["w"] - out["cuda"]["w"]) / np.abs(out["cpu"]["w"]).max(axis=1, keepdims=True)))
    return {"max_rel_diff": diff, "steps": [out[k]["steps"] for k in out], "t": [out[k]["t"] for k in out]}


if __name__ == "__main__":
    sim_yield.install()
    print(json.dumps({name: compare(name) for name in CASES}))
