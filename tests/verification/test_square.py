"""The Saitoh-Makino square (square, square-moving): a dense square in pressure balance
must stay square at uniform pressure.

The issue's target is max |p / p0 - 1| <= 1e-2 for the pressure-energy variant (scene
square-pe, its settings those of the 1D stationary contact); standard SPH shows the
spurious surface tension. Measured on the 2-core CI-like machine at t = 2, max |p/p0 - 1|:
pressure-energy 1.2e-3, 9.8e-4, 4.2e-3 at 16, 32, 64 particles along x; standard SPH
(h = 4/3 dx) 0.17, 0.165, 0.18. The moving square returns to its start at t = 2 and must
match the square at rest to rounding (SPH's forces depend on relative velocities only):
measured 2.4e-13 in rho at 16 along x."""
import numpy as np
import pytest

from studies import problems, scenes
from studies.io import norms
from studies.run import particles

P0 = 2.5


def _run(name, n, scene="square-pe"):
    """Problem `name` with the method of `scene` at n particles along x."""
    _, method = scenes.method_for(scene, {"n": n})
    problem = problems.load(name)
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    return sol, problem


def test_the_lattice_carries_equal_masses_at_both_densities():
    problem = problems.load("square")
    lattice = problem.lattice({"n": 16, "domain": "full"})
    pos = np.vstack([lattice.x[None], lattice.transverse])
    rho = problem.initial_at(pos)[0]
    assert np.allclose(lattice.mass / lattice.spacing**2, rho, rtol=1e-12)
    assert lattice.mass * pos.shape[1] == pytest.approx(0.25 * 4.0 + 0.75 * 1.0, rel=1e-12)


def test_pressure_energy_keeps_the_square_at_rest_and_moving():
    still, _ = _run("square", 16)
    assert norms.pressure_uniformity(still, P0) <= 1e-2
    moving, _ = _run("square-moving", 16)
    for q in ("rho", "p", "e"):
        assert np.allclose(np.sort(moving[q].values), np.sort(still[q].values), rtol=1e-9, atol=0), q


@pytest.mark.slow
def test_standard_sph_shows_the_surface_tension_pressure_energy_does_not():
    for n in (16, 32):
        standard, _ = _run("square", n, scene="square")
        pe, _ = _run("square", n)
        assert norms.pressure_uniformity(standard, P0) > 0.1, n
        assert norms.pressure_uniformity(pe, P0) <= 1e-2, n
