"""The shallow-water dam break (reference/shallow_water.py): the exact solutions keep
the mass and take the momentum the end pressures give (the integral laws they must obey,
checked on a fine sampling), Stoker's middle state obeys the bore's jump conditions, and
the Godunov / HLL scheme converges to them."""
import math

import numpy as np
import pytest

from reference import shallow_water as sw

CASES = [(1.0, 0.5), (1.0, 0.1), (1.0, 0.0)]  # the last: Ritter's dry bed


@pytest.mark.parametrize("h_l,h_r", CASES)
def test_the_exact_solution_keeps_mass_and_takes_the_end_pressures_momentum(h_l, h_r):
    t = 0.1
    x = np.linspace(-1.0, 1.0, 200001)  # every wave stays inside for t = 0.1 (2 c_l t < 0.63)
    h, u = sw.exact(x, t, h_l, h_r)
    dx = x[1] - x[0]
    # each jump costs the trapezoid rule at most (jump) dx / 2
    assert np.trapezoid(h, x) == pytest.approx(h_l + h_r, abs=2 * dx)
    assert np.trapezoid(h * u, x) == pytest.approx(0.5 * sw.G * (h_l**2 - h_r**2) * t, abs=10 * dx)


def test_stokers_middle_state_obeys_the_jump_conditions():
    h_r = 0.1
    h_m, u_m, bore = sw.middle_state(1.0, h_r)
    assert h_r < h_m < 1.0
    c_l, c_m = math.sqrt(sw.G), math.sqrt(sw.G * h_m)
    assert u_m == pytest.approx(2.0 * (c_l - c_m), rel=1e-12)  # the rarefaction's invariant
    assert bore * (h_m - h_r) == pytest.approx(h_m * u_m, rel=1e-12)  # mass across the bore
    # momentum across the bore: s [h u] = [h u^2 + g h^2 / 2]
    assert bore * h_m * u_m == pytest.approx(h_m * u_m**2 + 0.5 * sw.G * (h_m**2 - h_r**2), rel=1e-12)
    with pytest.raises(ValueError, match="h_l > h_r > 0"):
        sw.middle_state(0.1, 1.0)


@pytest.mark.parametrize("h_l,h_r", CASES)
def test_godunov_converges_to_the_exact_dam_break(h_l, h_r):
    """L1(h) over the tube falls with the cells at order 0.7 to 0.9 (measured: 0.72-0.82,
    0.90-0.78, 0.71-0.77 from 100 to 800 cells): a first-order scheme's rate where the
    solution has a jump (the bore) or a kink (the fan's ends, the dry front)."""
    t, errors = 0.1, []
    for cells in (100, 200, 400, 800):
        x, h, u = sw.godunov(h_l, h_r, cells, t)
        errors.append(np.mean(np.abs(h - sw.exact(x, t, h_l, h_r)[0])) * 2.0)
    orders = -np.diff(np.log(errors)) / math.log(2.0)
    assert np.all(orders > 0.6), (errors, orders)
    assert errors[-1] < 5e-3


def test_a_column_in_a_tank_keeps_its_water_and_is_ritter_until_its_back_wall_is_felt():
    height, width, length = 0.292, 0.146, 0.584
    c = math.sqrt(sw.G * height)
    t_felt = width / c  # the rarefaction's head reaches the back wall
    times = [0.5 * t_felt, 3.0 * t_felt]
    x, depths = sw.column(height, width, length, 2000, times)
    dx = x[1] - x[0]
    for h in depths:  # the walls let nothing out
        assert np.sum(h) * dx == pytest.approx(height * width, rel=1e-12)
    ritter, _ = sw.exact(x, times[0], height, 0.0, x0=width)
    assert np.sum(np.abs(depths[0] - ritter)) * dx / (height * length) < 2e-3
    # later the reflected rarefaction lowers the column: no longer the dam-break fan
    late, _ = sw.exact(x, times[1], height, 0.0, x0=width)
    assert np.sum(np.abs(depths[1] - late)) * dx / (height * length) > 1e-2
