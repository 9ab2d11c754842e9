"""Total-Lagrangian SPH (sph.lagrangian) against exact answers: a block given a uniform
deformation (the patch test: F exact at every particle, the surface's and corners'
included, so density, pressure and stress follow Saint Venant-Kirchhoff's law exactly
there, and the interior feels no force), a rigid rotation (no stress at all), momentum
conserved to round-off, and bad input refused. Tolerances: round-off on O(1) sums of
some 20 pairs (1e-12), and the law itself evaluated in numpy."""
import math

import numpy as np
import pytest

from sph import engine, strength
from sph.cpu import CpuBackend

RHO0, C0, SHEAR = 1000.0, 50.0, 7.0e5
LAM = RHO0 * C0 * C0 - 2.0 * SHEAR / 3.0


def block(dim, side=7, quadratic=False):
    dx = 1.0 / side
    axis = (np.arange(side) + 0.5) * dx
    pos = np.array([g.ravel() for g in np.meshgrid(*[axis] * dim, indexing="ij")])
    count = pos.shape[1]
    return engine.Scene(pos=pos, vel=np.zeros((dim, count)), rho=np.full(count, RHO0), e=np.zeros(count),
                        m=np.full(count, RHO0 * dx**dim), h=np.full(count, (1.5 if quadratic else 1.3) * dx),
                        gamma=7.0, t_end=1.0,
                        domain=(0.0, 1.0), boundary="free", box=((0.0, 1.0),) * (dim - 1),
                        transverse=("free",) * (dim - 1), kernel="wendland-c2",
                        terms=("total-lagrangian", "momentum", "stiff-eos") + (("quadratic-fit",) if quadratic else ()),
                        rho0=RHO0, c0=C0, shear=SHEAR)


def rates_at(scene, deform):
    """The first rates with each particle at deform(reference position)."""
    host = engine.initial_state(scene)
    host["pos"] = deform(host["ref"])
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    be.load(host)
    be.init()
    return be.fetch(("ref", "pos", "rho", "p", "Q", "acc", "m"))


def law(f):
    """Numpy's Saint Venant-Kirchhoff: (P, J) of a 3 x 3 F."""
    e = 0.5 * (f.T @ f - np.eye(3))
    return f @ (LAM * np.trace(e) * np.eye(3) + 2.0 * SHEAR * e), np.linalg.det(f)


def full(f2, dim):
    f = np.eye(3)
    f[:dim, :dim] = f2
    return f


# 3D compiles a scene specification of its own (18 s on the 2-core CI machine): slow
@pytest.mark.parametrize("dim", [2, pytest.param(3, marks=pytest.mark.slow)])
def test_a_uniform_deformation_is_exact_at_every_particle(dim):
    rng = np.random.default_rng(3)
    f2 = np.eye(dim) + 0.02 * rng.standard_normal((dim, dim))
    shift = rng.standard_normal((dim, 1))
    side = 15 if dim == 2 else 5
    got = rates_at(block(dim, side), lambda x: f2 @ x + shift)
    pk, det = law(full(f2, dim))
    assert np.max(np.abs(got["rho"] / (RHO0 / det) - 1.0)) < 1e-12
    pressure = -np.sum(pk * full(f2, dim)) / (3.0 * det)
    assert np.max(np.abs(got["p"] - pressure)) < 1e-12 * np.max(np.abs(pk))
    # particles two supports from every face (whose neighbours' moment matrices are the
    # lattice's own) feel no force; the block's total is zero
    x, reach = got["ref"], 2.0 * 2.0 * 1.3 / side
    inner = np.all((x > reach) & (x < 1.0 - reach), axis=0) if dim == 2 else None
    scale = np.max(np.abs(pk)) / (RHO0 / side)  # a surface particle's acceleration is of this order
    if inner is not None:
        assert inner.sum() >= 4
        assert np.max(np.abs(got["acc"][:, inner])) < 1e-11 * scale
    assert np.max(np.abs(got["acc"] @ got["m"])) < 1e-12 * scale * got["m"].sum()
    assert np.max(np.abs(got["acc"])) > 0.1 * scale  # the free surface is pulled back


def test_the_quadratic_fit_is_exact_for_a_bending_at_every_particle():
    """A quadratic displacement (a bending's: u_y = k x^2 / 2, u_x = -k x y, plus a
    stretch): with quadratic-fit F is its exact gradient at every particle, corners and
    edges included, so each one's density is rho0 / det F(X_i); without it the edges'
    are not (F exact for linear fields only)."""
    k = 0.05

    def bend(x):
        return np.array([x[0] * 1.01 - k * x[0] * x[1], x[1] + 0.5 * k * x[0] ** 2])

    def exact_rho(x):
        fxx, fxy, fyx, fyy = 1.01 - k * x[1], -k * x[0], k * x[0], np.ones_like(x[0])
        return RHO0 / (fxx * fyy - fxy * fyx)

    got = rates_at(block(2, 9, quadratic=True), bend)
    assert np.max(np.abs(got["rho"] / exact_rho(got["ref"]) - 1.0)) < 1e-12
    x = got["ref"]
    pressure = []
    for fxx, fxy, fyx in zip(1.01 - k * x[1], -k * x[0], k * x[0]):
        f = full(np.array([[fxx, fxy], [fyx, 1.0]]), 2)
        pk, det = law(f)
        pressure.append(-np.sum(pk * f) / (3.0 * det))
    assert np.max(np.abs(got["p"] - np.array(pressure))) < 1e-10 * np.max(np.abs(pressure))
    plain = rates_at(block(2, 9), bend)
    assert np.max(np.abs(plain["rho"] / exact_rho(plain["ref"]) - 1.0)) > 1e-4
    # the forces still sum to zero over the block: momentum is conserved pair by pair
    assert np.max(np.abs(got["acc"] @ got["m"])) < 1e-12 * np.max(np.abs(got["acc"])) * got["m"].sum()


def test_a_rigid_rotation_holds_no_stress():
    turn = math.radians(30.0)
    rot = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    got = rates_at(block(2), lambda x: rot @ x)
    assert np.max(np.abs(got["rho"] / RHO0 - 1.0)) < 1e-13
    # the stress of a 1% stretch, against which the rotation's round-off is measured
    stretch = law(full(np.diag([1.01, 1.0]), 2))[0]
    assert np.max(np.abs(got["p"])) < 1e-11 * np.max(np.abs(stretch))
    assert np.max(np.abs(got["acc"])) < 1e-9 * np.max(np.abs(stretch)) / (RHO0 / 7)


def test_saint_venant_kirchhoff_matches_numpy():
    f = np.eye(3) + 0.1 * np.random.default_rng(5).standard_normal((3, 3))
    pk, det = strength.saint_venant_kirchhoff(tuple(f.ravel()), LAM, SHEAR)
    want, want_det = law(f)
    assert np.allclose(np.array(pk).reshape(3, 3), want, rtol=1e-13, atol=1e-13 * np.max(np.abs(want)))
    assert det == pytest.approx(want_det, rel=1e-14)


@pytest.mark.parametrize("terms,match", [
    (("total-lagrangian", "momentum", "stiff-eos", "continuity-density"), "whole method"),
    (("total-lagrangian", "momentum", "stiff-eos", "monaghan-viscosity"), "whole method"),
    (("total-lagrangian", "momentum"), "whole method"),
    (("continuity-density", "momentum", "stiff-eos", "elastic", "quadratic-fit"), "an option of total-lagrangian")])
def test_total_lagrangian_takes_no_other_terms(terms, match):
    with pytest.raises(engine.SceneError, match=match):
        engine.check_terms(terms)


def test_the_quadratic_fit_is_2d_only():
    scene = block(3, 4, quadratic=True)
    with pytest.raises(engine.SceneError, match=r"quadratic-fit is built for 2D"):
        scene.validate()


def test_total_lagrangian_needs_free_axes():
    scene = block(2)
    scene.transverse = ("walls",)
    with pytest.raises(engine.SceneError, match=r"boundary = \['free', 'walls'\]: total-lagrangian"):
        scene.validate()
