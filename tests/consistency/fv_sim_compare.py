"""MUSCL-Hancock and Godunov on the CPU and as CUDA kernels under numba's simulator
(NUMBA_ENABLE_CUDASIM=1 set before numba is imported), both CUDA loops (one block for the
whole time loop, a launch per phase): for each, the largest relative difference from the
CPU of the final cells per field, and the step counts, as JSON. Used by
test_fv_cuda_simulator."""
import json

import numpy as np

from reference import finite_volume, finite_volume_cuda
from studies import problems
import sim_fixes

CASES = {"sod-muscl": ("sod", "muscl", "mc", ("transmissive",) * 2),
         "toro-3-godunov": ("toro-3", "godunov", "mc", ("transmissive",) * 2),
         "sod-muscl-walls": ("sod", "muscl", "vanleer", ("reflective",) * 2)}


def compare(name, loop, cells=20):
    """cells: more than the simulator's BLOCK_THREADS, so its threads take several cells each."""
    pname, scheme, limiter, boundary = CASES[name]
    problem = problems.load(pname)
    a, b = problem.domain
    dx = (b - a) / cells
    w0 = problem.initial(a + dx * (np.arange(cells) + 0.5))
    run = dict(scheme=scheme, limiter=limiter, boundary=boundary)
    cpu = finite_volume.solve(w0, dx, problem.t_end, problem.gamma, **run)
    gpu = finite_volume_cuda.solve(w0, dx, problem.t_end, problem.gamma, check_every=8, loop=loop, **run)
    diff = float(np.max(np.abs(cpu["w"] - gpu["w"]) / np.abs(cpu["w"]).max(axis=1, keepdims=True)))
    return {"max_rel_diff": diff, "steps": [cpu["steps"], gpu["steps"]], "t": [cpu["t"], gpu["t"]],
            "loop": gpu["loop"]}


if __name__ == "__main__":
    sim_fixes.install()
    print(json.dumps({f"{name}/{loop}": compare(name, loop) for name in CASES for loop in ("block", "phases")}))
