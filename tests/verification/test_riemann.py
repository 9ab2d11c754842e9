"""The exact Riemann solver against Toro's Table 4.3, an independent root finder, and
the conservation laws its sampled solution must satisfy."""
import csv
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from reference import riemann

COLUMNS = {"p_star": "p", "u_star": "v", "rho_star_l": "rho_left", "rho_star_r": "rho_right"}


def _rows(path):
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    return list(csv.DictReader(lines))


def test_toro_table_4_3_to_the_printed_digits(toro_table):
    rows = _rows(toro_table)
    assert len(rows) == 5
    checked = 0
    for row in rows:
        left = tuple(float(row[k]) for k in ("rho_l", "u_l", "p_l"))
        right = tuple(float(row[k]) for k in ("rho_r", "u_r", "p_r"))
        star = riemann.star_state(left, right, 1.4)
        for column, attr in COLUMNS.items():
            printed = row[column]
            decimals = len(printed.split(".")[1]) if "." in printed else 0
            value = getattr(star, attr)
            # Agreement to the printed digits (Toro truncates: p* = 1691.6470 is printed
            # 1691.64), or to 1e-5 relative: test 5 starts from the rounded star states of
            # tests 3 and 4, so its last printed digits are not all significant.
            tolerance = max(10.0**-decimals, 1e-5 * abs(float(printed)))
            assert abs(value - float(printed)) < tolerance, (row["test"], column, value)
            checked += 1
    assert checked == 20


def _f(p, rho, pk, g):
    a = math.sqrt(g * pk / rho)
    if p > pk:
        return (p - pk) * math.sqrt(2.0 / ((g + 1) * rho) / (p + (g - 1) / (g + 1) * pk))
    return 2 * a / (g - 1) * ((p / pk) ** ((g - 1) / (2 * g)) - 1)


def test_star_pressure_matches_bisection_on_random_states():
    rng = np.random.default_rng(20261214)
    compared = 0
    for _ in range(400):
        g = rng.choice([1.4, 5.0 / 3.0, 1.1, 3.0])
        rl, rr = 10.0 ** rng.uniform(-3, 1, 2)
        pl, pr = 10.0 ** rng.uniform(-3, 3, 2)
        ul, ur = rng.uniform(-3, 3, 2)
        star = riemann.star_state((rl, ul, pl), (rr, ur, pr), g)
        al, ar = math.sqrt(g * pl / rl), math.sqrt(g * pr / rr)
        if 2 * (al + ar) / (g - 1) <= ur - ul:
            assert star.vacuum
            continue
        func = lambda p: _f(p, rl, pl, g) + _f(p, rr, pr, g) + ur - ul
        p_ref = brentq(func, 1e-300, 1e8, xtol=1e-300, rtol=1e-14, maxiter=2000)
        assert star.p == pytest.approx(p_ref, rel=1e-10)
        u_ref = 0.5 * (ul + ur) + 0.5 * (_f(p_ref, rr, pr, g) - _f(p_ref, rl, pl, g))
        assert star.v == pytest.approx(u_ref, rel=1e-8, abs=1e-8 * (abs(ul) + abs(ur) + al + ar))
        compared += 1
    assert compared > 300


@pytest.mark.parametrize("left,right,g", [
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 1.4),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 1.4),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 1.4),
    ((1.0, -5.0, 0.4), (1.0, 5.0, 0.4), 1.4),       # generates vacuum
    ((1.0, 0.0, 1.0), (0.0, 0.0, 0.0), 5.0 / 3.0),  # expansion into vacuum
])
def test_sampled_solution_conserves_mass_momentum_energy(left, right, g):
    """With the domain wide enough that no wave leaves it, d/dt of the integrals equals
    the boundary fluxes of the constant end states."""
    t = 2.5 / riemann.max_signal_speed(left, right, g)  # the fastest front stops at |x| = 2.5
    x = np.linspace(-3.0, 3.0, 6_000_001)
    dx = x[1] - x[0]
    s = riemann.sample(x, t, left, right, g)
    v = np.nan_to_num(s["v"])
    energy = s["p"] / (g - 1) + 0.5 * s["rho"] * v**2

    def flux(state):
        rho, u, p = state
        en = p / (g - 1) + 0.5 * rho * u * u
        return np.array([rho * u, rho * u * u + p, u * (en + p)])

    def integral(state, lo, hi):
        rho, u, p = state
        return np.array([rho, rho * u, p / (g - 1) + 0.5 * rho * u * u]) * (hi - lo)

    initial = integral(left, x[0], 0.0) + integral(right, 0.0, x[-1])
    expected = initial + t * (flux(left) - flux(right))
    got = np.array([np.trapezoid(q, dx=dx) for q in (s["rho"], s["rho"] * v, energy)])
    # the trapezoid rule errs by at most |jump| dx / 2 at each of <= 4 discontinuities, so
    # relative to max|q| L the error is below 4 dx / L = 7e-7; a wave speed off by 1e-4
    # would move an integral by more than 2e-6 of that scale
    length = x[-1] - x[0]
    scale = length * np.array([np.max(np.abs(q)) for q in (s["rho"], s["rho"] * v, energy)])
    assert np.all(np.abs(got - expected) / scale < 2e-6), (got, expected)


def test_vacuum_is_a_result_not_an_exception():
    star = riemann.star_state((1.0, -5.0, 0.4), (1.0, 5.0, 0.4), 1.4)
    assert star.vacuum and star.p == 0.0 and star.rho_left == 0.0 and math.isnan(star.v)
    s = riemann.sample(np.array([-0.1, 0.0, 0.1]), 0.1, (1.0, -5.0, 0.4), (1.0, 5.0, 0.4), 1.4)
    assert s["rho"][1] == 0.0 and s["p"][1] == 0.0
    assert riemann.star_state((1.0, 0.0, 1.0), (0.0, 0.0, 0.0), 1.4).vacuum


def test_star_state_values_inside_the_star_region():
    left, right = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1)
    star = riemann.star_state(left, right, 1.4)
    s = riemann.sample(np.array([star.v * 0.2 - 1e-3, star.v * 0.2 + 1e-3]), 0.2, left, right, 1.4)
    assert s["p"] == pytest.approx([star.p, star.p], rel=1e-12)
    assert s["rho"] == pytest.approx([star.rho_left, star.rho_right], rel=1e-12)


@pytest.mark.parametrize("bad", [((0.0, 0.0, 1.0), "left"), ((1.0, 0.0, -1.0), "left")])
def test_bad_states_name_the_side(bad):
    state, side = bad
    with pytest.raises(ValueError, match=side):
        riemann.star_state(state, (1.0, 0.0, 1.0), 1.4)
    with pytest.raises(ValueError, match="gamma"):
        riemann.star_state((1.0, 0.0, 1.0), (1.0, 0.0, 1.0), 1.0)
