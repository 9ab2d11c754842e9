"""The blast front measures on the similarity solution itself, smoothed the way a solver
smooths a shock (a cubic spline kernel as SPH's, a box of a few cells) and averaged in
shells one cell wide: the fitted front stays within 0.1% of the exact one, a fifth of
the mesh issue's 0.5% on the front, whatever the smoothing; the half-height point moves
out by percents, the bias docs/results.md puts beside the mesh and SPH fronts."""
import numpy as np
import pytest
from scipy.ndimage import convolve1d

from reference import sedov
from studies import problems
from studies.io import norms

STEP = 1e-5  # the fine grid the exact profile is smoothed on


def _spline(q):
    q = np.abs(q)
    return np.where(q < 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))


def _smoothed_shells(problem, cells, kernel, width):
    """Shell means (one cell of 1 / cells wide) of the exact density at t_end, convolved
    along r with `kernel` ('spline' of h = width cells, or 'box' width cells wide)."""
    b = problem.blast
    r = np.arange(0.0, 0.5, STEP) + 0.5 * STEP
    rho = sedov.sample(r, problem.t_end, b["energy"], b["rho0"], b["p0"], problem.gamma, nu=problem.dim)["rho"]
    dx = 1.0 / cells
    reach = (2.0 if kernel == "spline" else 0.5) * width * dx
    u = np.arange(-int(reach / STEP), int(reach / STEP) + 1) * STEP
    weights = _spline(u / (width * dx)) if kernel == "spline" else np.ones_like(u)
    rho = convolve1d(rho, weights / weights.sum(), mode="nearest")
    index = (r / dx).astype(int)
    shell_volume = r ** (problem.dim - 1)
    means = np.bincount(index, rho * shell_volume) / np.bincount(index, shell_volume)
    return (np.arange(means.size) + 0.5) * dx, means, dx


@pytest.mark.parametrize("name, cells, kernel, width", [
    ("sedov-3d", 64, "spline", 1.5), ("sedov-3d", 64, "spline", 2.5), ("sedov-3d", 64, "box", 3.0),
    ("sedov-3d", 128, "spline", 1.5), ("sedov-2d", 128, "spline", 2.0)])
def test_the_fitted_front_is_the_exact_front_under_smoothing(name, cells, kernel, width):
    problem = problems.load(name)
    centres, means, dx = _smoothed_shells(problem, cells, kernel, width)
    exact = norms.exact_front(problem, problem.t_end)
    fitted, spread = norms.fitted_front(centres, means, dx, problem, problem.t_end)
    assert abs(fitted / exact - 1.0) < 1e-3
    assert 0.2 * width * dx < spread < width * dx  # the Gaussian's spread follows the smoothing's


def test_the_half_height_point_lies_outside_a_smoothed_front():
    problem = problems.load("sedov-3d")
    exact = norms.exact_front(problem, problem.t_end)
    fronts = [norms.half_height(*_smoothed_shells(problem, 64, "spline", h)[:2], problem.blast["rho0"])[0]
              for h in (1.5, 2.5)]
    # docs/results.md: +2.6% and +5.2% at 1/64, the more the smoother
    assert 0.02 < fronts[0] / exact - 1.0 < fronts[1] / exact - 1.0
