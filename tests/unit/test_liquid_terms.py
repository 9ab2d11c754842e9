"""A liquid's terms against cases worked by hand: Tait's equation of state, and the rates
of a particle beside a floor (gravity, its own wall image carried hydrostatically, the
hydrostatic part left out of density diffusion, a wall that never pulls). Wendland C2 in
2D with h = 0.1: at q = r / h = 1, dW/dr = -(7 / (4 pi)) 5 (1/2)^3 / h^3."""
import math

import numpy as np
import pytest

from sph import engine
from sph.cpu import CpuBackend
from sph.terms import tait

LIQUID = ("continuity-density", "momentum", "tait-eos", "gravity", "monaghan-viscosity", "density-diffusion")
RHO0, C0, G, GAMMA = 1000.0, 10.0, 9.81, 7.0
H = 0.1
DW1 = -7.0 / (4.0 * math.pi) * 5.0 * 0.125 / H**3  # dW/dr at r = h


def test_tait_pressure_and_sound_speed_by_hand():
    # rho / rho0 = 1.01: 1.01^7 = 1.0721353521, B = rho0 c0^2 / 7
    p, c = tait(1010.0, 1000.0, 30.0, 7.0)
    assert p == pytest.approx(1000.0 * 900.0 / 7.0 * 0.0721353521, rel=1e-10)
    assert c == pytest.approx(30.0 * 1.01**3, rel=1e-14)
    assert tait(1000.0, 1000.0, 30.0, 7.0) == (0.0, 30.0)
    scene = _scene((1010.0, 1010.0))
    hp, hc = engine.eos_host(scene, np.array([990.0]), np.zeros(1))
    assert hp[0] == pytest.approx(RHO0 * C0**2 / GAMMA * (0.99**7 - 1.0), rel=1e-13) and hp[0] < 0
    assert hc[0] == pytest.approx(C0 * 0.99**3, rel=1e-14)
    # no-tension floors the pressure at zero and leaves the sound speed
    scene.terms = LIQUID + ("no-tension",)
    fp, fc = engine.eos_host(scene, np.array([990.0, 1010.0]), np.zeros(2))
    assert fp[0] == 0.0 and fc[0] == hc[0]
    assert fp[1] == pytest.approx(RHO0 * C0**2 / GAMMA * (1.01**7 - 1.0), rel=1e-13)


def _scene(rho):
    """Particle A at (0.5, 0.05), B above it at (0.5, 0.15), at rest in a walled unit box:
    A sees B, its own image 0.1 below it, and B's image at 2h, where W' = 0."""
    scene = engine.Scene(pos=np.array([[0.5, 0.5], [0.05, 0.15]]), vel=np.zeros((2, 2)), rho=np.array(rho, float),
                         e=np.zeros(2), m=np.full(2, 10.0), h=np.full(2, H), gamma=GAMMA, t_end=1.0,
                         domain=(0.0, 1.0), boundary="walls", box=((0.0, 1.0),), transverse=("walls",),
                         terms=LIQUID, kernel="wendland-c2", alpha=0.02, beta=0.0, delta=0.1,
                         rho0=RHO0, c0=C0, g=G)
    scene.validate()
    return scene


def _rates(rho):
    scene = _scene(rho)
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    return engine._sorted(be.fetch(("pid", "rho", "p", "c", "drho", "acc")))


@pytest.mark.parametrize("rho_a,rho_b", [(1000.5, 1000.2), (985.0, 990.0)])
def test_floor_image_is_the_particle_carried_down_hydrostatically(rho_a, rho_b):
    out = _rates((rho_a, rho_b))
    (pa, pb), (ca, cb), m = out["p"], out["c"], 10.0
    f = DW1 / H  # dW/dr / r at r = h
    # the image of A, dz = 2 x 0.05 below A: rho_A (1 + g dz / c_A^2), and the pressure
    # up by the pair's mean density times g dz
    rho_i = rho_a * (1.0 + G * 0.1 / ca**2)
    p_i = pa + 0.5 * (rho_a + rho_i) * G * 0.1
    pressure_b = pa / rho_a**2 + pb / rho_b**2
    pressure_image = max(pa / rho_a**2 + p_i / rho_i**2, 0.0)  # a wall pushes, never pulls
    # a_A = -sum_j m_j (P term) f (y_A - y_j) - g; y_A - y_B = -0.1, y_A - y_image = +0.1
    hand = -m * pressure_b * f * (-0.1) - m * pressure_image * f * 0.1 - G
    assert out["acc"][1, 0] == pytest.approx(hand, rel=1e-12)
    assert out["acc"][0, 0] == 0.0
    if rho_a < RHO0:  # A under tension: its image's pull is dropped, B's kept
        assert pressure_image == 0.0 and pa / rho_a**2 + p_i / rho_i**2 < 0.0
    # density diffusion of the departure from hydrostatics: the pressure jump plus
    # rho_ij g (y_A - y_j), over c_ij^2, times delta h (c_A + c_j) m_j / rho_j f
    drho = 0.0
    for rho_j, p_j, c_j, rz in ((rho_b, pb, cb, -0.1), (rho_i, p_i, ca, 0.1)):
        jump = (pa - p_j + 0.5 * (rho_a + rho_j) * G * rz) / (0.5 * (ca + c_j)) ** 2
        drho += 0.1 * H * (ca + c_j) * m / rho_j * jump * f
    assert out["drho"][0] == pytest.approx(drho, rel=1e-10)


def test_a_hydrostatic_column_has_no_diffusion_rate():
    # B's pressure below A's by the pair's mean density times g (0.1 apart), as A's
    # image's is above it: every jump is zero, and so is A's density rate
    rho_a = 1000.5
    pa = tait(rho_a, RHO0, C0, GAMMA)[0]
    rho_b = rho_a
    for _ in range(50):
        rho_b = RHO0 * (1.0 + (pa - 0.5 * (rho_a + rho_b) * G * 0.1) * GAMMA / (RHO0 * C0**2)) ** (1.0 / GAMMA)
    out = _rates((rho_a, rho_b))
    scale = 0.1 * H * 2.0 * C0 * 10.0 / RHO0 * abs(DW1 / H) * rho_a  # one term's size per unit relative jump
    assert abs(out["drho"][0]) < 1e-12 * scale
    assert abs(_rates((rho_a, rho_a + 0.01))["drho"][0]) > 1e-6 * scale  # and it does see a departure


@pytest.mark.parametrize("terms,match", [
    (("continuity-density", "momentum", "energy", "tait-eos"), "energy acts on the energy"),
    (("summation-density", "momentum", "tait-eos", "adaptive-h"), "adaptive-h is built for a gas only"),
    (("continuity-density", "momentum", "monaghan-viscosity"), "gas dynamics needs 'energy'"),
    (("continuity-density", "momentum", "energy", "no-tension"), "no-tension floors a liquid's pressure"),
])
def test_liquid_term_combinations_are_named(terms, match):
    with pytest.raises(engine.SceneError, match=match):
        engine.check_terms(terms)


def test_gravity_needs_a_vertical_axis():
    scene = engine.Scene(pos=np.array([[0.0, 0.5, 1.0]]), vel=np.zeros((1, 3)), rho=np.full(3, RHO0),
                         e=np.zeros(3), m=np.ones(3), h=np.ones(3), gamma=GAMMA, t_end=1.0, domain=(0.0, 1.0),
                         terms=LIQUID, rho0=RHO0, c0=C0, g=G)
    with pytest.raises(engine.SceneError, match="gravity pulls along the last axis"):
        scene.validate()
