"""Run a reference solver (exact, Godunov, MUSCL-Hancock, py-pde, the radial
MUSCL-Hancock) on a problem and return a Solution on the cell centres (a radial problem's
shells: x the radius; a 2D or 3D mesh's cells: x, y, z)."""
import time

import numpy as np

from reference import finite_volume, radial
from studies.run import mesh_nd
from studies.io.errors import InputError
from studies.io.solution import make_solution

SOLVERS = ("exact", "godunov", "muscl", "pde", "radial")


def cell_centres(problem, cells):
    lo, hi = problem.domain
    dx = (hi - lo) / cells
    return lo + dx * (np.arange(cells) + 0.5), dx


def radial_initial(problem, cells):
    """The initial (rho, v, p) on a radial problem's shells; a blast's core cells hold
    exactly its energy (as its particles do), the shells' volume being the core's only to
    a cell."""
    edges, r, volume = radial.shells(problem.domain[1], cells, problem.dim)
    w = np.array(problem.initial(r), dtype=np.float64)
    if problem.kind == "sedov":
        b = problem.blast
        core = r < b["width"]
        if core.sum() < 2:
            raise InputError(f"cells = {cells}: the blast core (width {b['width']}) holds {int(core.sum())} cells; "
                             "raise cells")
        angle = 2.0 * np.pi if problem.dim == 2 else 4.0 * np.pi
        w[2, core] = b["p0"] + (problem.gamma - 1.0) * b["energy"] / (angle * float(np.sum(volume[core])))
    return w


def run_reference(problem, solver, cells, flux="hllc", limiter="mc", cfl=0.9, backend="cpu", loop="auto",
                  max_steps=None):
    """A reference Solution; `backend` cuda runs Godunov / MUSCL-Hancock on the GPU, in 1D
    its time loop in one block or launched per phase (`loop`, as `finite_volume_cuda.solve`).
    A 2D or 3D problem that fills a box runs on the split mesh (`studies.run.mesh_nd`), there for at most
    max_steps steps where given (a benchmark's)."""
    if solver not in SOLVERS:
        raise InputError(f"solver = {solver!r}: must be one of {', '.join(SOLVERS)}")
    if solver == "radial" and not (problem.radial and problem.kind in ("sedov", "implosion")):
        raise InputError(f"solver = 'radial': for the 2D and 3D blasts and implosions (cylindrical or spherical), "
                         f"not {problem.name} (kind {problem.kind}, dim = {problem.dim})")
    if problem.dim > 1 and solver == "pde" and not (problem.dim == 2 and problem.fills_box
                                                    and problem.boundary == "periodic"):
        raise InputError(f"solver = 'pde': py-pde solves the 1D problems and 2D ones in a periodic box; "
                         f"{problem.name} is {problem.dim}D, {problem.boundary} (solver = 'muscl' solves it)")
    if isinstance(cells, bool) or not isinstance(cells, (int, np.integer)) or cells < 2:
        raise InputError(f"cells = {cells!r}: must be an integer >= 2")
    if flux not in finite_volume.FLUXES:
        raise InputError(f"flux = {flux!r}: must be one of {', '.join(finite_volume.FLUXES)}")
    if limiter not in finite_volume.LIMITERS:
        raise InputError(f"limiter = {limiter!r}: must be one of {', '.join(finite_volume.LIMITERS)}")
    if not 0.0 < cfl <= 1.0:
        raise InputError(f"cfl = {cfl!r}: must be in (0, 1]")
    if problem.fills_box and solver == "pde":
        return mesh_nd.run_pde(problem, int(cells), min(cfl, 0.4))
    if problem.fills_box and solver in ("godunov", "muscl"):  # a planar one is the 1D problem along x
        if loop != "auto":
            raise InputError(f"loop = {loop!r}: the 2D and 3D mesh has one GPU time loop")
        return mesh_nd.run(problem, solver, int(cells), flux, limiter, cfl, backend, max_steps)
    x, dx = cell_centres(problem, int(cells))
    method = {"cells": int(cells)}
    if problem.radial:  # shells from the centre out to the box's edge
        _, x, _ = radial.shells(problem.domain[1], int(cells), problem.dim)
        dx = problem.domain[1] / int(cells)
    if solver == "radial":
        if backend != "cpu":
            raise InputError(f"backend = {backend!r}: the radial solver runs on the cpu")
        method.update(flux=flux, limiter=limiter, cfl=cfl)
        result = radial.solve(radial_initial(problem, int(cells)), problem.domain[1], problem.t_end, problem.gamma,
                              problem.dim, flux=flux, limiter=limiter, cfl=cfl)
        method["backend"] = backend
    elif solver == "exact":
        start = time.perf_counter()
        exact = problem.exact(x, problem.t_end)
        result = {"w": np.array([exact["rho"], exact["v"], exact["p"]]), "steps": 0,
                  "wall_s": time.perf_counter() - start, "compile_s": 0.0}
    elif solver == "pde":
        from reference import pde_mesh
        cfl = min(cfl, 0.4)
        method["cfl"] = cfl
        boundary = "periodic" if problem.boundary == "periodic" else "transmissive"
        result = pde_mesh.solve(problem.initial(x), problem.domain, problem.t_end, problem.gamma,
                                cfl=cfl, boundary=boundary)
    else:
        method.update(flux=flux, cfl=cfl)
        if solver == "muscl":
            method["limiter"] = limiter
        if backend not in ("cpu", "cuda"):
            raise InputError(f"backend = {backend!r}: the mesh solvers run on cpu or cuda")
        if backend == "cpu" and loop != "auto":  # else a timing labelled "block" would be the CPU's
            raise InputError(f"loop = {loop!r}: the CPU solvers have one time loop; loop is for backend = 'cuda'")
        run = dict(scheme=solver, flux=flux, limiter=limiter, cfl=cfl, boundary=(problem.boundary, problem.boundary))
        if backend == "cuda":
            from reference import finite_volume_cuda as fv
            run["loop"] = loop
        else:
            fv = finite_volume
        result = fv.solve(problem.initial(x), dx, problem.t_end, problem.gamma, **run)
        method["backend"] = backend
    rho, v, p = result["w"]
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(rho > 0, p / ((problem.gamma - 1.0) * rho), 0.0)
    return make_solution(x, {"rho": rho, "v": v, "p": p, "e": e}, t=problem.t_end, solver=solver,
                         method=method, wall_s=result["wall_s"], steps=result["steps"],
                         problem=problem.name, dx=dx, compile_s=result["compile_s"],
                         **({"loop": result["loop"]} if "loop" in result else {}))
