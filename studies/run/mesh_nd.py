"""A 2D or 3D gas problem on the split MUSCL-Hancock / Godunov mesh
(`reference.finite_volume_nd`, on the GPU `finite_volume_nd_cuda`): the cells, their
initial state from the problem, and the Solution at the cell centres with V_i the cell's
volume, so that norms, maps and studies treat cells and particles alike.

The mesh has `cells` cells along every axis of the problem's box (domain^dim), its
boundaries the problem's (free: transmissive). A planar problem is the 1D one along x,
which the 1D solvers serve.
"""
import numpy as np

from studies.io.errors import InputError
from studies.io.solution import make_solution


def cells_of(problem, cells):
    """(positions (dim, N), cell counts per axis, dx, per-axis boundary names), x fastest."""
    a, b = problem.domain
    dx = (b - a) / cells
    along = a + (np.arange(cells) + 0.5) * dx
    grids = np.meshgrid(*[along] * problem.dim, indexing="ij")[::-1]  # x fastest: the last index
    pos = np.array([g.ravel() for g in grids])
    bc = problem.boundary if problem.boundary != "free" else "transmissive"
    return pos, (cells,) * problem.dim, dx, ((bc, bc),) * problem.dim


def initial_state(problem, pos, dx):
    """Primitive (rho, vx, vy, vz, p) of the cells at positions pos; a blast's core cells
    (inside its width) hold exactly its energy, as its particles do."""
    rho, v, p = (np.array(q, dtype=np.float64) for q in problem.initial_at(pos))
    vel = np.asarray(problem.velocity(pos, v), dtype=np.float64)
    w = np.zeros((5, pos.shape[1]))
    w[0], w[1:1 + vel.shape[0]], w[4] = rho, vel, p
    if problem.kind == "sedov":
        b = problem.blast
        core = problem.coordinate(pos) < b["width"]
        if core.sum() < 2:
            raise InputError(f"cells = {round(pos.shape[1] ** (1 / problem.dim))}: the blast core (width "
                             f"{b['width']}) holds {int(core.sum())} cells; raise cells")
        w[4] = np.where(core, b["p0"] + (problem.gamma - 1.0) * b["energy"] / (core.sum() * dx**problem.dim), b["p0"])
    return w


def run(problem, scheme, cells, flux, limiter, cfl, backend, max_steps=None):
    """The Solution of `scheme` on the problem's mesh at t_end (or after max_steps)."""
    if not problem.fills_box or problem.constants():
        raise InputError(f"problem = {problem.name!r}: the 2D/3D mesh is for a gamma-law gas filling a box, "
                         f"not a {problem.kind} problem")
    if backend == "cuda":
        from reference import finite_volume_nd_cuda as fv
    elif backend == "cpu":
        from reference import finite_volume_nd as fv
    else:
        raise InputError(f"backend = {backend!r}: the mesh solvers run on cpu or cuda")
    pos, shape, dx, boundary = cells_of(problem, cells)
    w0 = initial_state(problem, pos, dx)
    result = fv.solve(w0, shape, dx, problem.t_end, problem.gamma, scheme=scheme, flux=flux, limiter=limiter,
                      cfl=cfl, boundary=boundary, max_steps=max_steps)
    w, g = result["w"], problem.gamma
    fields = {"rho": w[0], "v": w[1], "p": w[4], "e": w[4] / ((g - 1.0) * w[0]), "V": np.full(w.shape[1], dx**problem.dim)}
    for k, axis in enumerate("yz"[:problem.dim - 1], start=1):
        fields[axis], fields[f"v{axis}"] = pos[k], w[1 + k]
    method = {"cells": int(cells), "shape": list(shape), "scheme": scheme, "flux": flux, "cfl": cfl,
              "backend": backend, "split": "alternating x-y-z / z-y-x"}
    if scheme == "muscl":
        method["limiter"] = limiter
    return make_solution(pos[0], fields, t=result["t"], solver=scheme, method=method, wall_s=result["wall_s"],
                         steps=result["steps"], problem=problem.name, dx=dx, compile_s=result["compile_s"])
