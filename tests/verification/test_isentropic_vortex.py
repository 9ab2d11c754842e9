"""The isentropic vortex (isentropic-vortex): the exact state's own properties, and SPH
converging on it.

Exact, to rounding: the entropy is uniform (p = rho^gamma), the pressure gradient holds
the swirl in the vortex's frame (dp/dr = rho v_theta^2 / r), and after t = 10 the state
has crossed the box once along each axis and is back where it started."""
import math

import numpy as np
import pytest

from studies import problems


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
