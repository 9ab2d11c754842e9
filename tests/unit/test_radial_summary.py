"""The line `run` prints for a radial problem, on the exact solution sampled at a lattice's
points: the blast's front where the similarity solution has it, to within one shell of
the lattice (the front is found in shells one spacing wide), Noh's plateau at 16."""
import numpy as np
import pytest

from studies import problems
from studies.io import norms
from studies.io.solution import make_solution


def _sampled(name, n):
    problem = problems.load(name)
    a, b = problem.domain
    dx = (b - a) / n
    axis = a + (np.arange(n) + 0.5) * dx
    x, y = (g.ravel() for g in np.meshgrid(axis, axis, indexing="ij"))
    pos = np.array([x, y])
    exact = problem.exact_at(pos, problem.t_end)
    unit = pos / np.maximum(np.hypot(x, y), 1e-300)
    # equal masses on a uniform lattice: the rho0 of the undisturbed gas times the cell
    fields = {"rho": exact["rho"], "v": exact["v"] * unit[0], "p": exact["p"], "e": exact["e"],
              "m": np.full(x.size, dx * dx), "h": np.full(x.size, 1.3 * dx), "y": y, "vy": exact["v"] * unit[1]}
    return problem, make_solution(x, fields, t=problem.t_end, solver="sph", method={}, wall_s=0.0, steps=0)


def test_the_blast_front_of_the_exact_solution_is_the_exact_front():
    problem, sol = _sampled("sedov-2d", 256)
    line = norms.radial_summary(sol, problem)
    front = float(line.split("r = ")[1].split()[0])
    exact = float(line.split("exact ")[1].split(",")[0])
    assert exact == pytest.approx(0.365, abs=5e-4)  # docs/results.md: the shock at r = 0.365 at t = 0.1
    assert abs(front - exact) < 1.0 / 256


def test_the_implosion_plateau_of_the_exact_solution_is_sixteen():
    problem, sol = _sampled("noh-2d", 200)
    assert norms.radial_summary(sol, problem) == "post-shock plateau rho = 16 (exact 16)"


def test_other_problems_have_no_summary():
    problem, sol = _sampled("gresho", 16)
    assert norms.radial_summary(sol, problem) is None
