"""The Sedov-Taylor blast in 2D and 3D (sedov-2d, sedov-3d: E = 1, rho = 1, gamma 5/3 at
the centre of a periodic box, as in SWIFT's examples) against the self-similar solution:
the shock radius, L1(rho) over the disc or ball r <= 0.45, the peak density (the strong
shock's 4) and the energy.

Measured with the shipped scenes (summation density, conductivity, cfl 0.15) on the 2-core
CI-like machine:
  2D  32^2: L1 0.278, front +6.1%, peak 1.85, energy -2.9e-4
      64^2: L1 0.172, front +1.5%, peak 2.50, energy -1.4e-4
     128^2: L1 0.134, front -1.4%, peak 2.98, energy -6.9e-5
  3D  32^3: L1 0.232, front +8%, peak 1.63
The front is where the shell-averaged density outside its peak falls halfway to the
ambient (norms.blast_front). The issue's 1% on the 3D front needs more than the 32^3 a
CPU run affords; the bounds below are these measurements with a margin, the energy bar is
Phantom's 5e-4."""
import numpy as np
import pytest

from reference import sedov
from studies import problems, scenes
from studies.io import norms
from studies.run import particles


def _run(name, n):
    problem, method = scenes.method_for(name, {"n": n})
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    radius, peak = norms.blast_front(sol, problem)
    return problem, sol, radius / _exact_radius(problem) - 1.0, peak


def _exact_radius(problem):
    b = problem.blast
    return sedov.shock_radius(problem.t_end, b["energy"], b["rho0"], problem.gamma, nu=problem.dim)


def test_the_2d_and_3d_problems_are_the_swift_setups():
    for name, radius in (("sedov-2d", 0.3649), ("sedov-3d", 0.3474)):
        problem = problems.load(name)
        assert problem.radial and problem.blast["energy"] == 1.0 and problem.gamma == pytest.approx(5 / 3)
        assert _exact_radius(problem) == pytest.approx(radius, abs=1e-4)
        # the shock stays inside the window, which stays off the periodic box's faces
        assert _exact_radius(problem) < problem.window[1] < problem.domain[1]
        scene = scenes.build(*scenes.method_for(name, {"n": 32}))
        e0 = problem.blast["p0"] / ((problem.gamma - 1.0) * problem.blast["rho0"])
        assert np.sum(scene.m * (scene.e - e0)) == pytest.approx(1.0, rel=1e-12)


def test_sedov_2d_front_and_energy_at_64_squared():
    _, sol, front, peak = _run("sedov-2d", 64)
    assert abs(sol.attrs["energy_drift"]) < 5e-4
    assert abs(front) < 0.02
    assert 2.0 < peak < 4.0


@pytest.mark.slow
def test_sedov_2d_converges():
    runs = [_run("sedov-2d", n) for n in (32, 64, 128)]
    l1 = np.array([norms.errors(sol, problem)["L1"]["rho"] for problem, sol, _, _ in runs])
    order = -np.polyfit(np.log([32, 64, 128]), np.log(l1), 1)[0]
    assert np.all(np.diff(l1) < 0) and order >= 0.4, (l1, order)
    assert abs(runs[-1][2]) < 0.02 and all(abs(sol.attrs["energy_drift"]) < 5e-4 for _, sol, _, _ in runs)
    assert runs[-1][3] > runs[0][3]  # the peak rises toward 4 with resolution


@pytest.mark.slow
def test_sedov_3d_at_32_cubed():
    _, sol, front, peak = _run("sedov-3d", 32)
    assert abs(sol.attrs["energy_drift"]) < 5e-4
    assert abs(front) < 0.1 and 1.2 < peak < 4.0
