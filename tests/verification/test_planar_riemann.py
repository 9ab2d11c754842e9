"""Planar Riemann problems in 2D and 3D (sod-2d, sod-3d): the 1D lattice repeated along
periodic transverse axes, so the particle spacing along x is the 1D one, and the exact 1D
solution is the reference. What the d-dimensional code must show: the 1D accuracy (the
issue's target: L1(rho) within 5% of the 1D result at the same spacing) and a flow that
stays planar (no transverse velocity beyond round-off, the rows where they started).

Measured on the 2-core CI-like machine, L1(rho) on [-0.5, 0.5]: n = 200: 1D 1.715e-2,
2D 1.597e-2, 3D 1.567e-2; n = 400: 1D 8.586e-3, 2D 8.058e-3. The 2D and 3D runs are 6 to 9%
*more* accurate than 1D, outside the 5% band on the good side: a planar 2D kernel sum is a
1D sum with the projection of the 2D kernel (wider shoulders than the 1D cubic), and the
viscosity sees a pair's approach speed along its separation, less for pairs offset across
the flow, so the planar run is a slightly different 1D scheme. The tests hold the band's
upper side (no worse than 1D by more than 5%) and a lower one that catches a lost
neighbour or a wrong normalisation (both move L1 by far more than 15%)."""
import numpy as np
import pytest

from studies import scenes
from studies.io import norms
from studies.run import particles

# the n = 200 1D value, measured with this code (deterministic); the planar runs are
# compared with a 1D run made in the test at n = 400
L1_1D_200 = 1.7153e-2


def _check(name, n, reference):
    problem, method = scenes.method_for(name, {"n": n})
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    l1 = norms.errors(sol, problem)["L1"]["rho"]
    assert 0.85 * reference <= l1 <= 1.05 * reference, (l1, reference)
    c_max = float(np.sqrt(problem.gamma * np.max(sol.p / sol.rho)))
    scene = scenes.build(problem, method)
    for k, axis in enumerate("yz"[:problem.dim - 1], start=1):
        assert float(np.abs(sol[f"v{axis}"]).max()) < 1e-12 * c_max
        rows = np.unique(scene.pos[k])
        assert np.abs(sol[axis].values[:, None] - rows[None, :]).min(axis=1).max() < 1e-12


def test_sod_2d_has_the_1d_accuracy():
    _check("sod-2d", 200, L1_1D_200)


@pytest.mark.slow
def test_sod_2d_at_400_and_3d_at_200_have_the_1d_accuracy():
    problem, method = scenes.method_for("sod", {"n": 400})
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    _check("sod-2d", 400, norms.errors(sol, problem)["L1"]["rho"])
    _check("sod-3d", 200, L1_1D_200)


def test_a_1d_only_problem_in_2d_is_refused():
    import tomllib
    from studies import problems
    from studies.io.errors import InputError
    data = dict(tomllib.loads((problems.CATALOG / "density-wave.toml").read_text()), dim=2)
    with pytest.raises(InputError, match=r"^dim = 2: a density-wave problem is set up in 1D only$"):
        problems.parse(data)
