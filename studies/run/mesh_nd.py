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
from studies.problems import shear as shear_series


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


def _solution(problem, pos, w, dx, t, solver, method, result):
    g = problem.gamma
    fields = {"rho": w[0], "v": w[1], "p": w[4], "e": w[4] / ((g - 1.0) * w[0]), "V": np.full(w.shape[1], dx**problem.dim)}
    for k, axis in enumerate("yz"[:problem.dim - 1], start=1):
        fields[axis], fields[f"v{axis}"] = pos[k], w[1 + k]
    return make_solution(pos[0], fields, t=t, solver=solver, method=method, wall_s=result["wall_s"],
                         steps=result["steps"], problem=problem.name, dx=dx, compile_s=result["compile_s"])


def run_pde(problem, cells, cfl):
    """A 2D problem in a periodic box on py-pde (`reference.pde_mesh.solve_2d`): central
    differences and RK4, for smooth flow."""
    from reference import pde_mesh
    pos, _, dx, _ = cells_of(problem, cells)
    w = initial_state(problem, pos, dx)
    grid = w[[0, 1, 2, 4]].reshape(4, cells, cells).transpose(0, 2, 1)  # py-pde's [x, y]
    result = pde_mesh.solve_2d(np.ascontiguousarray(grid), problem.domain, problem.t_end, problem.gamma, cfl=cfl)
    out = np.zeros_like(w)
    out[[0, 1, 2, 4]] = result["w"].transpose(0, 2, 1).reshape(4, -1)
    method = {"cells": cells, "shape": [cells, cells], "cfl": cfl, "scheme": "central differences, RK4 (py-pde)"}
    return _solution(problem, pos, out, dx, result["t"], "pde", method, result)


def run(problem, scheme, cells, flux, limiter, cfl, backend, max_steps=None):
    """The Solution of `scheme` on the problem's mesh at t_end (or after max_steps); a
    shear flow's carries its mode amplitude every SERIES_EVERY (`mode_amplitude`, on
    `series_t`), the run continued from each sample to the next."""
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
    w = initial_state(problem, pos, dx)
    vol = np.full(w.shape[1], dx**problem.dim)  # the shear flow's measure weighs cells by it
    shear = problem.kind == "kelvin-helmholtz" and max_steps is None
    every = shear_series.SERIES_EVERY if shear else problem.t_end
    t, steps, wall, compile_s = 0.0, 0, 0.0, 0.0
    series = [(0.0, shear_series.amplitude_of(pos[0], pos[1], w[2], vol))] if shear else []
    while t < problem.t_end * (1.0 - 1e-12) and (max_steps is None or steps < max_steps):
        target = min(t + every, problem.t_end)
        result = fv.solve(w, shape, dx, target - t, problem.gamma, scheme=scheme, flux=flux, limiter=limiter,
                          cfl=cfl, boundary=boundary, max_steps=max_steps, steps0=steps)
        w, t, steps = result["w"], target if max_steps is None else t + result["t"], steps + result["steps"]
        wall, compile_s = wall + result["wall_s"], compile_s + result["compile_s"]
        if shear:
            series.append((t, shear_series.amplitude_of(pos[0], pos[1], w[2], vol)))
    method = {"cells": int(cells), "shape": list(shape), "scheme": scheme, "flux": flux, "cfl": cfl,
              "backend": backend, "split": "alternating x-y-z / z-y-x"}
    if scheme == "muscl":
        method["limiter"] = limiter
    sol = _solution(problem, pos, w, dx, t, scheme, method, {"wall_s": wall, "steps": steps, "compile_s": compile_s})
    if series:
        times, amplitude = np.array(series).T
        sol = sol.assign(mode_amplitude=("series_t", amplitude)).assign_coords(series_t=times)
    return sol
