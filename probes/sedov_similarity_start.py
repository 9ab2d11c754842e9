"""Sedov 3D on the split MUSCL-Hancock mesh (CPU), started either from the problem's
finite core (R0 = 0) or from the similarity solution at the time t0 its front is at R0
(cell averages of mass, momentum and energy from 4^3 points a cell), and run to t_end:
how much of the mesh's front lead is its start's and how much its propagation's.
Prints one line a run: the energy on the mesh, both fronts against the exact one, the
fit's spread, the peak density, steps and wall time.

    python -m probes.sedov_similarity_start CELLS[,CELLS...] R0[,R0...]"""
import sys
import time

import numpy as np

from reference import finite_volume_nd as fv
from reference import sedov
from studies import problems
from studies.io import norms
from studies.run.mesh_nd import _solution, cells_of, initial_state

SUB = 4  # points a cell along each axis for the cell averages
RHO_FLOOR = 1e-2  # of rho0: the similarity core's vanishing density, whose sound speed would stall the step


def similarity_start(problem, pos, dx, t0):
    """Primitive (rho, vx, vy, vz, p) cell averages of the similarity solution at t0."""
    b, g = problem.blast, problem.gamma
    offsets = (np.arange(SUB) + 0.5) / SUB - 0.5
    mass, mom, energy = np.zeros(pos.shape[1]), np.zeros((3, pos.shape[1])), np.zeros(pos.shape[1])
    for ox in offsets:
        for oy in offsets:
            for oz in offsets:
                q = pos + dx * np.array([[ox], [oy], [oz]])
                r = np.sqrt((q**2).sum(0))
                s = sedov.sample(r, t0, b["energy"], b["rho0"], b["p0"], g, nu=3)
                vel = s["v"] * q / np.maximum(r, 1e-300)
                mass += s["rho"]
                mom += s["rho"] * vel
                energy += 0.5 * s["rho"] * (vel**2).sum(0) + s["p"] / (g - 1.0)
    mass, mom, energy = mass / SUB**3, mom / SUB**3, energy / SUB**3
    w = np.zeros((5, pos.shape[1]))
    w[0] = np.maximum(mass, RHO_FLOOR * b["rho0"])
    w[1:4] = mom / w[0]
    w[4] = np.maximum((g - 1.0) * (energy - 0.5 * w[0] * (w[1:4]**2).sum(0)), b["p0"])
    return w


def main(argv):
    problem = problems.load("sedov-3d")
    b, g = problem.blast, problem.gamma
    _, alpha = sedov.similarity(g, 3)
    exact = sedov.shock_radius(problem.t_end, b["energy"], b["rho0"], g, nu=3)
    for cells in (int(c) for c in argv[0].split(",")):
        for r0 in (float(r) for r in argv[1].split(",")):
            pos, shape, dx, bc = cells_of(problem, cells)
            t0 = float(np.sqrt(r0**5 * alpha * b["rho0"] / b["energy"]))
            w = initial_state(problem, pos, dx) if r0 == 0.0 else similarity_start(problem, pos, dx, t0)
            blast = float(np.sum(0.5 * w[0] * (w[1:4]**2).sum(0) + (w[4] - b["p0"]) / (g - 1.0)) * dx**3)
            start = time.perf_counter()
            res = fv.solve(w, shape, dx, problem.t_end - t0, g, boundary=bc)
            sol = _solution(problem, pos, res["w"], dx, t0 + res["t"], "muscl", {"cells": cells}, res)
            f = norms.fronts(sol, problem)
            print(f"{cells}^3, R0 = {r0:g} (t0 = {t0:.3e}), energy on the mesh {blast:.5f}: front by half-height "
                  f"{100 * (f['front'] / exact - 1):+.2f}%, fitted {100 * (f['fitted'] / exact - 1):+.2f}% (spread "
                  f"{f['spread']:.2f} cells), peak {f['peak']:.3f}, {res['steps']} steps, "
                  f"{time.perf_counter() - start:.0f} s", flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1:])
