"""A solid's formulas against hand-computed cases: the Jaumann stress rate, von Mises'
return with Johnson & Cook's hardening, Monaghan's artificial stress, and the tensile
instability it removes from a stretched lattice."""
import math

import numpy as np
import pytest

from sph import engine, strength
from sph.engine import Scene, SceneError

G = 2.0


def rate(grad, s=(0.0,) * 6):
    return np.array(strength.stress_rate(tuple(float(g) for g in np.ravel(grad)), s, G))


def test_uniaxial_compression_rate():
    """dv_x/dx = -r: eps' = diag(-2r/3, r/3, r/3), dS = 2 G eps' (Hooke)."""
    r = 0.3
    grad = np.zeros((3, 3))
    grad[0, 0] = -r
    assert rate(grad) == pytest.approx([-4 * G * r / 3, 2 * G * r / 3, 2 * G * r / 3, 0, 0, 0], abs=1e-15)


def test_simple_shear_rate_with_spin():
    """v_x = k y: eps_xy = k / 2 and Omega_xy = k / 2; from S = diag(s, -s, 0) the Jaumann
    terms give (Omega S - S Omega)_xy = Omega_xy (S_yy - S_xx) = -k s and _xx = 0."""
    k, s = 0.4, 1.5
    grad = np.zeros((3, 3))
    grad[0, 1] = k
    out = rate(grad, (s, -s, 0.0, 0.0, 0.0, 0.0))
    assert out == pytest.approx([0.0, 0.0, 0.0, G * k - k * s, 0.0, 0.0], abs=1e-15)


def test_rigid_rotation_turns_the_stress():
    """v = omega x r (no strain): integrated, S turns with the body, R(theta) S R^T, and
    its invariants stay."""
    omega, t, steps = 1.0, 0.5, 20000
    grad = np.zeros((3, 3))
    grad[0, 1], grad[1, 0] = -omega, omega
    s = np.array([1.0, -0.4, -0.6, 0.3, 0.0, 0.0])
    dt = t / steps
    for _ in range(steps):  # midpoint rule: second order
        half = s + 0.5 * dt * rate(grad, tuple(s))
        s = s + dt * rate(grad, tuple(half))
    c, sn = math.cos(omega * t), math.sin(omega * t)
    rot = np.array([[c, -sn], [sn, c]])
    s0 = np.array([[1.0, 0.3], [0.3, -0.4]])
    want = rot @ s0 @ rot.T
    assert [s[0], s[1], s[3]] == pytest.approx([want[0, 0], want[1, 1], want[0, 1]], abs=1e-8)
    assert s[2] == pytest.approx(-0.6, abs=1e-12)
    assert strength.von_mises(tuple(s)) == pytest.approx(strength.von_mises((1.0, -0.4, -0.6, 0.3, 0.0, 0.0)),
                                                         rel=1e-8)


def test_radial_return_by_hand():
    """S = (3, -1.5, -1.5): sqrt(3 J2) = sqrt(1.5 (9 + 2.25 + 2.25)) = 4.5; onto Y = 3 by
    the factor 2/3, adding (4.5 - 3) / (3 G) of plastic strain; inside it, nothing."""
    s = (3.0, -1.5, -1.5, 0.0, 0.0, 0.0)
    assert strength.von_mises(s) == pytest.approx(4.5, rel=1e-15)
    factor, deps = strength.radial_return(s, 3.0, G)
    assert factor == pytest.approx(2.0 / 3.0, rel=1e-15)
    assert deps == pytest.approx(1.5 / (3.0 * G), rel=1e-15)
    assert strength.radial_return(s, 5.0, G) == (1.0, 0.0)


def test_johnson_cook_hardening():
    """Y = A + B eps_p^n: copper's A = 90 MPa, B = 292 MPa, n = 0.31 (Johnson & Cook 1983)
    at eps_p = 0.5: 90 + 292 * 0.5^0.31 = 90 + 292 * 0.80664 = 325.54 MPa; B = 0, or no plastic strain: A."""
    assert strength.yield_stress(0.5, 90e6, 292e6, 0.31) == pytest.approx(90e6 + 292e6 * 0.5**0.31, rel=1e-14)
    assert strength.yield_stress(0.5, 90e6, 292e6, 0.31) / 1e6 == pytest.approx(325.54, abs=0.01)
    assert strength.yield_stress(0.0, 90e6, 292e6, 0.31) == 90e6
    assert strength.yield_stress(0.5, 90e6, 0.0, 0.31) == 90e6


def test_johnson_cook_rate_and_heat_factors_by_hand():
    """(1 + C ln(rate / 1 s^-1)) (1 - T*^m) with copper's C = 0.025 and m = 1.09 (Johnson
    & Cook 1983): at 1e4 /s 1 + 0.025 ln(1e4) = 1.2302585; below 1 /s no change; at
    T* = 0.5, 1 - 0.5^1.09 = 1 - exp(-1.09 ln 2) = 0.5302386; at and above the melting point no strength."""
    c, m = 0.025, 1.09
    assert strength.rate_and_heat_factor(1e4, 0.0, c, m) == pytest.approx(1.2302585, rel=1e-7)
    assert strength.rate_and_heat_factor(0.5, 0.0, c, m) == 1.0
    assert strength.rate_and_heat_factor(1.0, 0.5, c, m) == pytest.approx(0.5302386, rel=1e-7)
    assert strength.rate_and_heat_factor(1e4, 0.5, c, m) == pytest.approx(1.2302585 * 0.5302386, rel=1e-7)
    assert strength.rate_and_heat_factor(1e4, 1.2, c, m) == 0.0


def test_equivalent_strain_rate_by_hand():
    """sqrt(2/3 eps' : eps'): dv_x/dx = r gives eps' = diag(2r/3, -r/3, -r/3), 2 r / 3;
    v_x = k y gives eps'_xy = k / 2, k / sqrt(3); a rigid spin none."""
    r, k = 3e3, 1e4
    grad = np.zeros((3, 3))
    grad[0, 0] = r
    assert strength.equivalent_rate(tuple(grad.ravel())) == pytest.approx(2 * r / 3, rel=1e-15)
    grad = np.zeros((3, 3))
    grad[0, 1] = k
    assert strength.equivalent_rate(tuple(grad.ravel())) == pytest.approx(k / math.sqrt(3), rel=1e-15)
    grad[1, 0] = -k
    assert strength.equivalent_rate(tuple(grad.ravel())) == 0.0


def test_plastic_heating_by_hand():
    """0.9 of the work Y deps per unit volume over rho c_p: Y = 100 MPa, deps = 0.01 in
    copper (8920 kg/m^3, 383 J/(kg K)): 0.9e6 / 3,416,360 = 0.2634383 K."""
    assert strength.plastic_heating(1e8, 0.01, 8920.0, 383.0) == pytest.approx(0.2634383, rel=1e-7)


@pytest.mark.slow  # two compiles of their own (85 s on 2 cores); the factors' formulas are tested above
def test_johnson_cook_without_rate_or_heat_is_plain_von_mises():
    """The term johnson-cook with C = 0 and no melting point scales the yield by exactly 1:
    the plastic piston's run is the same bit for bit as without the term."""
    from studies import scenes
    problem, method = scenes.method_for("piston-1d", {"n": 100})
    plain = scenes.build(problem, method)
    jc = scenes.build(problem, dict(method, terms=method["terms"] + ["johnson-cook"]))
    assert "von-mises" in plain.terms and jc.jc_c == 0.0 and jc.t_melt == 0.0
    a, b = engine.run(plain, backend="cpu")["state"], engine.run(jc, backend="cpu")["state"]
    assert a["eps_p"].max() > 0.0  # the plastic wave went through: the yield acted
    for name in ("pos", "vel", "rho", "S", "eps_p"):
        assert np.array_equal(a[name], b[name]), name


def test_artificial_stress_principal_axes():
    """Uniaxial tension s along x: R_xx = -eps s / rho^2 alone; the same tension along
    the diagonal: R = R_1 n n^T, all three components R_1 / 2; compression: none."""
    eps, s, rho = 0.3, 2.0, 1.25
    r1 = -eps * s / rho**2
    assert strength.artificial_stress(s, 0.0, 0.0, rho, eps) == pytest.approx((r1, 0.0, 0.0), abs=1e-15)
    assert strength.artificial_stress(s / 2, s / 2, s / 2, rho, eps) == pytest.approx((r1 / 2, r1 / 2, r1 / 2),
                                                                                       abs=1e-15)
    assert strength.artificial_stress(-s, -s / 2, 0.1, rho, eps) == (0.0, 0.0, 0.0)


def _stretched(eps, n=16, eta=1.3):
    """A periodic 2D lattice at 0.9 rho0, in uniform tension, from positions nudged by
    up to 1% of a spacing; the smallest pair distance (spacings) after 40 dx / c0. With
    eps = 0 the artificial stress is zero, the plain scheme (one compiled set for both)."""
    dx = 1.0 / n
    axis = (np.arange(n) + 0.5) * dx
    pos = np.array([g.ravel() for g in np.meshgrid(axis, axis, indexing="ij")])
    pos += np.random.default_rng(1).uniform(-0.01, 0.01, pos.shape) * dx
    count = pos.shape[1]
    rho = np.full(count, 0.9)
    terms = ("continuity-density", "momentum", "stiff-eos", "elastic", "monaghan-viscosity", "artificial-stress")
    scene = Scene(pos=pos, vel=np.zeros((2, count)), rho=rho, e=np.zeros(count), m=rho * dx * dx,
                  h=np.full(count, eta * dx), gamma=7.0, t_end=40.0 * dx, domain=(0.0, 1.0), boundary="periodic",
                  box=((0.0, 1.0),), transverse=("periodic",), terms=terms, rho0=1.0, c0=1.0, shear=0.5, dp=dx,
                  stress_eps=eps)
    out = engine.run(scene, backend="cpu")["state"]["pos"]
    d = out[:, :, None] - out[:, None, :]
    d -= np.round(d)
    return float((np.sqrt((d**2).sum(0)) + 9.0 * np.eye(count)).min() / dx)


def test_artificial_stress_removes_the_tensile_instability():
    """Without it the stretched lattice clumps (measured: pairs at 0.40 dx), with
    Monaghan's eps = 0.3, n = 4 it stays a lattice (0.97 dx); the bounds are halfway."""
    assert _stretched(0.0) < 0.7
    assert _stretched(0.3) > 0.9


SOLID_BAR = ((("continuity-density", "momentum", "stiff-eos"), 1.0),
             (("continuity-density", "momentum", "stiff-eos", "elastic"), math.sqrt(1.0 + 4.0 / 3.0)))


def _bar(terms):
    pos = ((np.arange(20) + 0.5) / 20)[None]
    return Scene(pos=pos, vel=np.zeros_like(pos), rho=np.ones(20), e=np.zeros(20), m=np.full(20, 0.05),
                 h=np.full(20, 0.1), gamma=7.0, t_end=1.0, domain=(0.0, 1.0), terms=terms, shear=1.0)


@pytest.mark.parametrize("terms, want", SOLID_BAR)
def test_stiff_eos_speed_takes_shear_only_with_elastic(terms, want):
    """A bar at rest: with stiff-eos alone the signal speed is the bulk c0 (no shear
    stiffness, whatever the scene's shear), with elastic the longitudinal
    sqrt(c0^2 + 4 G / (3 rho))."""
    scene = _bar(terms)
    assert engine.eos_host(scene, scene.rho, scene.e)[1] == pytest.approx(np.full(20, want), rel=1e-15)


@pytest.mark.slow  # two compiles of their own (76 s on 2 cores)
@pytest.mark.parametrize("terms, want", SOLID_BAR)
def test_the_compiled_loops_give_the_hosts_solid_speed(terms, want):
    from sph.cpu import CpuBackend
    scene = _bar(terms)
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    be.run_steps(1)
    assert be.fetch(("c",))["c"] == pytest.approx(np.full(20, want), rel=1e-12), terms


@pytest.mark.parametrize("terms, why", [
    (("continuity-density", "momentum", "elastic"), "elastic is a solid's deviatoric stress"),
    (("continuity-density", "momentum", "stiff-eos", "von-mises"), "von-mises limits"),
    (("summation-density", "momentum", "stiff-eos", "elastic"), "elastic needs continuity-density"),
    (("continuity-density", "momentum", "stiff-eos", "tait-eos"), "one equation of state"),
    (("continuity-density", "momentum", "stiff-eos", "energy"), "a solid's pressure"),
    (("continuity-density", "momentum", "stiff-eos", "elastic", "johnson-cook"), "johnson-cook scales the yield"),
])
def test_solid_terms_refused(terms, why):
    with pytest.raises(SceneError, match=why):
        engine.check_terms(terms)


def test_solid_parameters_refused():
    pos = np.linspace(0.05, 0.95, 10)[None]
    kw = dict(pos=pos, vel=np.zeros_like(pos), rho=np.ones(10), e=np.zeros(10), m=np.full(10, 0.1),
              h=np.full(10, 0.15), gamma=7.0, t_end=1.0, domain=(0.0, 1.0),
              terms=("continuity-density", "momentum", "stiff-eos", "elastic", "von-mises"), shear=1.0)
    with pytest.raises(SceneError, match=r"yield_stress = 0\.0: must be > 0 with von-mises"):
        Scene(**kw).validate()
    with pytest.raises(SceneError, match=r"shear = 0\.0: must be > 0 with elastic"):
        Scene(**dict(kw, shear=0.0, yield_stress=1.0)).validate()
    jc = dict(kw, yield_stress=1.0, terms=kw["terms"] + ("johnson-cook",))
    with pytest.raises(SceneError, match=r"t_melt = 200\.0: must be 0 \(no thermal softening\) or above t_room"):
        Scene(**dict(jc, t_melt=200.0)).validate()
    with pytest.raises(SceneError, match=r"heat_capacity = 0\.0: must be > 0 with t_melt"):
        Scene(**dict(jc, t_melt=1356.0)).validate()
    with pytest.raises(SceneError, match=r"jc_c = -0\.1: must be >= 0"):
        Scene(**dict(jc, jc_c=-0.1)).validate()
