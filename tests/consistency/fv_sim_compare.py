"""MUSCL-Hancock and Godunov on the CPU and as CUDA kernels under numba's simulator
(NUMBA_ENABLE_CUDASIM=1 set before numba is imported), in 1D both CUDA loops (one block
for the whole time loop, a launch per phase), in 2D and 3D the split mesh with mixed
boundaries: for each, the largest relative difference from the CPU of the final cells
per field, and the step counts, as JSON. Used by test_fv_cuda_simulator."""
import json

import numpy as np

from reference import finite_volume, finite_volume_cuda, finite_volume_nd, finite_volume_nd_cuda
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


# a smooth state with flow across every boundary: (cells per axis, steps, boundaries, scheme, flux)
ND_CASES = {"2d-muscl-hllc": ((12, 10), 5, (("periodic",) * 2, ("reflective", "transmissive")), "muscl", "hllc"),
            "3d-muscl-exact": ((6, 5, 4), 3, (("periodic",) * 2, ("reflective", "transmissive"),
                                              ("reflective",) * 2), "muscl", "exact"),
            "3d-godunov-hllc": ((5, 4, 6), 3, (("transmissive",) * 2, ("periodic",) * 2, ("reflective",) * 2),
                                "godunov", "hllc")}


def compare_nd(name):
    shape, steps, boundary, scheme, flux = ND_CASES[name]
    axes = np.meshgrid(*[np.arange(n) * 0.7 for n in shape[::-1]], indexing="ij")[::-1]
    x, y = axes[0].ravel(), axes[1].ravel()
    z = axes[2].ravel() if len(shape) == 3 else 0.0 * x
    w0 = np.array([1.0 + 0.2 * np.sin(x + 0.5 * y), 0.3 * np.cos(y - z), 0.2 + 0.1 * np.sin(x * y),
                   0.1 * np.sin(z + x) if len(shape) == 3 else 0.0 * x, 1.0 + 0.1 * np.cos(x - z)])
    run = dict(scheme=scheme, flux=flux, boundary=boundary, max_steps=steps)
    cpu = finite_volume_nd.solve(w0, shape, 0.7, 100.0, 1.4, **run)
    gpu = finite_volume_nd_cuda.solve(w0, shape, 0.7, 100.0, 1.4, check_every=2, **run)
    diff = float(np.max(np.abs(cpu["w"] - gpu["w"]) / np.abs(cpu["w"]).max(axis=1, keepdims=True).clip(1e-300)))
    return {"max_rel_diff": diff, "steps": [cpu["steps"], gpu["steps"]], "t": [cpu["t"], gpu["t"]]}


if __name__ == "__main__":
    sim_fixes.install()
    out = {f"{name}/{loop}": compare(name, loop) for name in CASES for loop in ("block", "phases")}
    out.update({name: compare_nd(name) for name in ND_CASES})
    print(json.dumps(out))
