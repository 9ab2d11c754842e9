"""The isentropic vortex (isentropic-vortex): the exact state's own properties, and SPH
converging on it.

Exact, to rounding: the entropy is uniform (p = rho^gamma), the pressure gradient holds
the swirl in the vortex's frame (dp/dr = rho v_theta^2 / r), and after t = 10 the state
has crossed the box once along each axis and is back where it started."""
import math

import numpy as np
import pytest

from studies import problems, scenes
from studies.io import norms
from studies.run import particles


def test_the_vortex_is_isentropic_and_in_balance():
    problem = problems.load("isentropic-vortex")
    g = problem.gamma
    r = np.linspace(0.05, 4.0, 400)
    rho, vx, vy, p = problem.state(r, np.zeros_like(r))  # on the x axis the swirl is along y
    assert np.allclose(p, rho**g, rtol=1e-13)
    assert np.allclose(vx, problem.vortex["vx"], atol=0)
    step = 1e-6
    dpdr = (problem.state(r + step, 0 * r)[3] - problem.state(r - step, 0 * r)[3]) / (2 * step)
    swirl = vy - problem.vortex["vy"]
    # the central difference of p ~ 1 over 2e-6 rounds to some 1e-10
    assert np.allclose(dpdr, rho * swirl**2 / r, rtol=1e-7, atol=1e-9)
    centre = problem.state(np.zeros(1), np.zeros(1))
    temperature = 1 - (g - 1) * 25 / (8 * g * math.pi**2) * math.e
    assert centre[0][0] == pytest.approx(temperature ** (1 / (g - 1)), rel=1e-14)


def test_the_state_comes_back_after_one_crossing():
    problem = problems.load("isentropic-vortex")
    rng = np.random.default_rng(2)
    pos = rng.uniform(-5, 5, (2, 300))
    start, back = problem.exact_at(pos, 0.0), problem.exact_at(pos, problem.t_end)
    half = problem.exact_at(pos, 0.5 * problem.t_end)
    for q in ("rho", "v", "p"):
        assert np.allclose(back[q], start[q], rtol=1e-12, atol=1e-14), q
    assert not np.allclose(half["rho"], start["rho"], rtol=1e-3)


def test_the_variant_chosen_on_gresho_converges_on_the_smooth_vortex():
    """The Gresho study's best settings (viscosity switch, Wendland C4 at h = 2 dx), on a
    problem they were not chosen on: L1(rho) and L1(v) fall from 32^2 to 64^2 at an order
    of at least 0.5, the 2D/3D issue's bar for the vortex (measured on the 2-core CI-like
    machine: rho 1.77e-2, 1.03e-2, 5.58e-3 and v 3.19e-2, 1.69e-2, 9.36e-3 at 32^2, 64^2,
    128^2, orders 0.8 to 0.9; the defaults' v 3.65e-2, 2.67e-2, 2.00e-2, order 0.4).
    In CI in place of the Gresho test (slow: 68 s on the CI-like machine), which
    shares its compile."""
    errors = []
    for n in (32, 64):
        problem, method = scenes.method_for("isentropic-vortex", {
            "n": n, "kernel": "wendland-c4", "eta": 2.0,
            "terms": ["summation-density", "momentum", "energy", "monaghan-viscosity", "viscosity-switch"]})
        sol, _ = particles.run_sph(problem, method, backend="cpu")
        errors.append(norms.errors(sol, problem)["L1"])
    for q in ("rho", "v"):
        assert math.log2(errors[0][q] / errors[1][q]) >= 0.5, (q, errors)
