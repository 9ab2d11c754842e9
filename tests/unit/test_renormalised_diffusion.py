"""Antuono et al.'s (2010) renormalised density diffusion against cases with known
answers: on a linear density field its gradient is exact at every particle, the free
edges included, so the diffusion vanishes there, where Molteni & Colagrossi's plain
jump does not; and the term needs density-diffusion."""
import numpy as np
import pytest

from sph import engine
from sph.cpu import CpuBackend
from sph.pairs import solve_moment

# the liquid's terms as the dam break's scene has them (its compiled loops are the CUDA
# simulator twin's and test_liquid_terms'), gravity off: g = 0 below
LIQUID = ("continuity-density", "momentum", "tait-eos", "gravity", "monaghan-viscosity", "density-diffusion")
SLOPE = (3.0, -7.0)  # kg/m^4 on 1000 kg/m^3 across a unit square: a 0.7% rise


def _lattice_rates(terms, n=16):
    """drho/dt and the density gradient of an n x n lattice at rest on a linear density
    field, a unit square in the middle of a walled box twice as wide, so that no wall is
    within a support (every edge of the square is a free surface)."""
    dx = 1.0 / n
    axis = 0.5 + (np.arange(n) + 0.5) * dx
    pos = np.array([g.ravel() for g in np.meshgrid(axis, axis, indexing="ij")])
    rho = 1000.0 + SLOPE[0] * pos[0] + SLOPE[1] * pos[1]
    scene = engine.Scene(pos=pos, vel=np.zeros_like(pos), rho=rho, e=np.zeros(n * n), m=rho * dx * dx,
                         h=np.full(n * n, 2.0 * dx), gamma=7.0, t_end=1.0, domain=(0.0, 2.0), boundary="walls",
                         box=((0.0, 2.0),), transverse=("walls",), terms=terms, kernel="wendland-c2", alpha=0.02,
                         beta=0.0, delta=0.1, rho0=1000.0, c0=10.0, g=0.0)
    scene.validate()
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    return engine._sorted(be.fetch(("pid", "drho", "grad_rho")))


def test_renormalised_gradient_is_exact_for_a_linear_field_at_every_particle():
    out = _lattice_rates(LIQUID + ("renormalised-diffusion",))
    for k, slope in enumerate(SLOPE):
        assert np.abs(out["grad_rho"][k] - slope).max() < 1e-9 * abs(slope)


def test_renormalised_diffusion_leaves_a_linear_field_where_the_plain_form_diffuses_it():
    # at rest the continuity equation's divergence term is zero: drho/dt is the diffusion
    plain = np.abs(_lattice_rates(LIQUID)["drho"]).max()
    renormalised = np.abs(_lattice_rates(LIQUID + ("renormalised-diffusion",))["drho"]).max()
    # the plain jump rho_i - rho_j is the field's own slope across the pair; where the
    # kernel is cut off (the edges) it does not cancel: of order delta h c0 |grad rho| / h
    assert plain > 1e-2
    assert renormalised < 1e-9 * plain


def test_renormalised_diffusion_needs_density_diffusion():
    with pytest.raises(engine.SceneError, match="renormalised-diffusion is density-diffusion's"):
        engine.check_terms(("continuity-density", "momentum", "tait-eos", "renormalised-diffusion"))


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_moment_solve_matches_numpy_and_gives_zero_when_singular(dim):
    rng = np.random.default_rng(dim)
    a = rng.normal(size=(dim, dim))
    m = a @ a.T + 0.1 * np.eye(dim)
    full = np.zeros((3, 3))
    full[:dim, :dim] = m
    packed = (full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2])
    b = rng.normal(size=3)
    got = np.array(solve_moment(packed, tuple(b), dim))
    assert np.allclose(got[:dim], np.linalg.solve(m, b[:dim]), rtol=1e-12, atol=0.0)
    assert np.all(got[dim:] == 0.0)
    # neighbours in a line: rank one, no gradient rather than round-off's
    line = np.outer(np.ones(3), np.ones(3))
    singular = (line[0, 0], line[1, 1], line[2, 2], line[0, 1], line[0, 2], line[1, 2])
    if dim > 1:
        assert solve_moment(singular, tuple(b), dim) == (0.0, 0.0, 0.0)
