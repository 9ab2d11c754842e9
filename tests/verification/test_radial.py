"""The radial solver (reference/radial.py) against the exact radial solutions: Noh's
plateau, Sedov's front (the issue's 0.1% at its finest), and the properties of its
finite-volume form (mass and energy to round-off, gas at rest kept at rest)."""
import math

import numpy as np
import pytest

from reference import radial, sedov
from studies import problems
from studies.io import norms
from studies.run.mesh import radial_initial, run_reference


@pytest.mark.parametrize("dim", [2, 3])
def test_gas_at_rest_stays_at_rest_and_a_blast_keeps_mass_and_energy(dim):
    w = np.array([np.linspace(1.0, 2.0, 200), np.zeros(200), np.full(200, 3.0)])
    out = radial.solve(w, 1.0, 0.2, 1.4, dim)["w"]
    assert np.max(np.abs(out[1])) < 1e-13 and np.max(np.abs(out[2] - 3.0)) < 1e-12  # pressure balance, exactly
    problem = problems.load(f"sedov-{dim}d")
    w = radial_initial(problem, 400)
    before = radial.totals(w, problem.domain[1], dim, problem.gamma)
    # the core holds the blast's energy exactly, as its particles do
    assert before[1] == pytest.approx(problem.blast["energy"] + problem.blast["p0"] / (problem.gamma - 1.0)
                                      * (math.pi if dim == 2 else 4.0 / 3.0 * math.pi) * 0.5**dim, rel=1e-12)
    after = radial.totals(radial.solve(w, problem.domain[1], problem.t_end, problem.gamma, dim)["w"],
                          problem.domain[1], dim, problem.gamma)
    assert after == pytest.approx(before, rel=1e-12)


@pytest.mark.parametrize("name,exact", [("noh-2d", 16.0), ("noh-3d", 64.0)])
def test_noh_plateau(name, exact):
    problem = problems.load(name)
    sol = run_reference(problem, "radial", 1600)
    # measured 15.97 and 63.68: the wall heating at the centre lies inside a quarter of the shock radius
    assert norms.implosion_plateau(sol, problem) == pytest.approx(exact, rel=0.01)


def test_a_point_like_blast_lands_on_the_similarity_front():
    # a core of 0.01 where the front is at 0.365: the 0.1% (measured 0.017% at 4000
    # cells); sedov-2d's own core of 0.04 puts the converged front 0.38% inside the point
    # blast's, the finite core's effect on a reference that assumes a point
    problem = problems.load("sedov-2d")
    w = radial_initial(problem, 4000)
    _, r, volume = radial.shells(0.5, 4000, 2)
    w[2] = np.where(r < 0.01, problem.blast["p0"] + (problem.gamma - 1.0) / (2.0 * np.pi * volume[r < 0.01].sum()),
                    problem.blast["p0"])
    rho = radial.solve(w, 0.5, problem.t_end, problem.gamma, 2)["w"][0]
    peak = int(np.argmax(rho))
    half = 0.5 * (rho[peak] + 1.0)
    k = peak + int(np.flatnonzero(rho[peak:] < half)[0])
    front = r[k - 1] + (rho[k - 1] - half) / (rho[k - 1] - rho[k]) * (r[k] - r[k - 1])
    exact = sedov.shock_radius(problem.t_end, 1.0, 1.0, problem.gamma, nu=2)
    assert abs(front / exact - 1.0) < 1e-3
