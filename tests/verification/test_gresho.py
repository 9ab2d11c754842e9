"""The Gresho-Chan vortex (gresho): the exact state's own balance, the azimuthal velocity
the norms take, and SPH's L1(v_phi) against the steady exact solution.

The exact checks hold to rounding: the pressure gradient balances the centrifugal force
(a steady solution of the Euler equations), the pressure is continuous at r = 0.2 and
0.4, and outside the vortex it is 3 + 4 ln 2, the value Liska & Wendroff (2003) give for
p0 = 5."""
import math

import numpy as np
import pytest
import xarray as xr

from studies import problems, scenes
from studies.io import norms
from studies.report.study_plots import fit_order
from studies.run import particles


def test_the_vortex_is_in_equilibrium():
    problem = problems.load("gresho")
    r = np.linspace(0.01, 0.49, 2000)
    r = r[(np.abs(r - 0.2) > 2e-4) & (np.abs(r - 0.4) > 2e-4)]  # the gradient has kinks there
    step = 1e-5
    rho, v, _ = problem.initial(r)
    dpdr = (problem.initial(r + step)[2] - problem.initial(r - step)[2]) / (2 * step)
    assert np.allclose(dpdr, rho * v**2 / r, rtol=1e-8, atol=1e-8)
    for edge in (0.2, 0.4):
        below, above = problem.initial(np.array([edge * (1 - 1e-12), edge]))[2]
        assert above == pytest.approx(below, abs=1e-9)
    assert problem.initial(np.array([0.45]))[2][0] == pytest.approx(3.0 + 4.0 * math.log(2.0), rel=1e-15)


def test_the_norm_takes_the_azimuthal_velocity():
    """A solution turning counter-clockwise at the exact v_phi, plus an outward
    velocity, has v = v_phi exactly: the outward part is not the reference's."""
    problem = problems.load("gresho")
    rng = np.random.default_rng(3)
    pos = rng.uniform(-0.5, 0.5, (2, 500))
    rho, v, p = problem.initial(problem.coordinate(pos))
    vel = problem.velocity(pos, v) + 0.3 * pos / np.sqrt(np.sum(pos**2, axis=0))
    sol = xr.Dataset({"rho": ("x", rho), "v": ("x", vel[0]), "vy": ("x", vel[1]), "p": ("x", p),
                      "e": ("x", p / ((problem.gamma - 1) * rho)), "m": ("x", np.full(500, 1 / 500)),
                      "y": ("x", pos[1])}, coords={"x": pos[0]}, attrs={"t": 1.0})
    _, fields = problem.profile(sol)
    assert np.allclose(fields["v"], v, atol=1e-14)
    assert norms.errors(sol, problem)["Linf"]["v"] < 1e-14


def _l1_v(variant, n):
    over = {"n": n, "terms": ["summation-density", "momentum", "energy", "monaghan-viscosity", "viscosity-switch"]}
    if variant == "switch-wendland-c4":
        over.update(kernel="wendland-c4", eta=2.0)
    problem, method = scenes.method_for("gresho", over)
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    return norms.errors(sol, problem)["L1"]["v"]


@pytest.mark.slow
def test_the_best_variant_converges_on_the_vortex():
    """The viscosity switch with the Wendland C4 kernel at h = 2 dx: L1(v_phi) from 32^2
    to 64^2 particles falls at an order of at least 0.5, the issue's target for the best
    variant (measured on the 2-core CI-like machine: 0.129 and 0.0651, order 0.99)."""
    coarse, fine = _l1_v("switch-wendland-c4", 32), _l1_v("switch-wendland-c4", 64)
    assert math.log2(coarse / fine) >= 0.5, (coarse, fine)


@pytest.mark.slow
def test_constant_viscosity_stalls_where_the_best_variant_converges():
    """32^2 to 128^2: the defaults (cubic spline, h = 4/3 dx, constant alpha = 1) lose the
    vortex's speed to viscosity and converge at order 0.3 (measured: 0.230, 0.184, 0.150,
    and 0.133 at 256^2; the best variant 0.129, 0.0651, 0.0399, 0.0265: reports/gresho/);
    the best variant's order is at least 0.5 and its error below half the defaults' at
    every resolution."""
    resolutions = (32, 64, 128)
    best = [_l1_v("switch-wendland-c4", n) for n in resolutions]
    plain = []
    for n in resolutions:
        problem, method = scenes.method_for("gresho", {"n": n})
        sol, _ = particles.run_sph(problem, method, backend="cpu")
        plain.append(norms.errors(sol, problem)["L1"]["v"])
    assert fit_order(resolutions, best)[0] >= 0.5, best
    assert fit_order(resolutions, plain)[0] < 0.5, plain
    assert all(b < 0.5 * p for b, p in zip(best, plain)), (best, plain)
