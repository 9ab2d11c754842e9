"""Each optional term against a small case worked by hand: three particles on a line,
h = 1, spacing 0.5, so every pair is inside the support and the cubic spline's values
are the textbook ones (q = 0.5: dW/dq = -(2/3)(3q - 2.25q^2) = -0.625; q = 1: -0.5).
The rates are read after the first force evaluation (the CPU backend's init)."""
import numpy as np
import pytest

from sph import engine
from sph.cpu import CpuBackend
from sph.state import FROZEN
from studies import scenes

DW = {0.5: -0.625, 1.0: -0.5}  # dW/dr for the cubic spline in 1D, h = 1
BASE = ("momentum", "energy", "monaghan-viscosity")
# adaptive h with sod-adaptive-switch's terms, read from the scene: one compile serves the
# adaptive-h tests at rest and that scene's verification (test_sod_adaptive_switch.py);
# between particles at rest the viscosity, whatever its switch, adds exactly 0
ADAPTIVE_AT_REST = tuple(scenes.method_for("sod-adaptive-switch")[1]["terms"])


def _scene(terms, v=(0.0, 0.0, 0.0), rho=(1.0, 1.0, 1.0), e=(1.0, 1.0, 1.0), **kw):
    scene = engine.Scene(pos=np.array([[0.0, 0.5, 1.0]]), vel=np.array([v], float), rho=np.array(rho, float),
                         e=np.array(e, float), m=np.full(3, 0.5), h=np.ones(3), gamma=5.0 / 3.0, t_end=1.0,
                         domain=(0.0, 1.0), terms=terms, **kw)
    scene.validate()
    return scene


def _rates(terms, alpha0=None, **kw):
    scene = _scene(terms, **kw)
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    host = engine.initial_state(scene)
    if alpha0 is not None:
        host["alpha"][:] = alpha0
    be.load(host)
    be.init()
    return engine._sorted(be.fetch(("pid", "rho", "p", "c", "drho", "dalpha", "alpha", "acc", "de")))


# slow: each of these two compiles a scene specification no other fast test uses (~10 and
# ~15 s on 2 cores); the fast suite verifies density diffusion in the liquid tests and the
# switch in sod-adaptive-switch's error and the isentropic vortex
@pytest.mark.slow
def test_density_diffusion_middle_particle():
    # continuity keeps the initial rho; middle particle 2.0 between two at 1.0, at rest
    rho = (1.0, 2.0, 1.0)
    out = _rates(("continuity-density",) + BASE + ("density-diffusion",), rho=rho, delta=0.1)
    c = out["c"]
    # drho_1 = sum_j delta h (c_1 + c_j) m_j / rho_j (rho_1 - rho_j) (dW/dr / r), r = 0.5 both sides
    f = DW[0.5] / 0.5
    hand = sum(0.1 * 1.0 * (c[1] + c[j]) * 0.5 / rho[j] * (rho[1] - rho[j]) * f for j in (0, 2))
    assert out["drho"][1] == pytest.approx(hand, rel=1e-12)
    assert hand < 0  # the peak diffuses down
    # the end particles gain: diffusion pulls them toward the middle's density
    assert out["drho"][0] > 0 and out["drho"][2] > 0


@pytest.mark.slow
def test_viscosity_switch_rate():
    # particles converging on the middle one (v = +1, 0, -1), alpha started at 0.5 of a
    # maximum 1.5: dalpha = max(-div v, 0) (alpha_max - alpha) - (alpha - alpha_min) sigma c / h
    out = _rates(("summation-density",) + BASE + ("viscosity-switch",), v=(1.0, 0.0, -1.0),
                 alpha0=0.5, alpha=1.5, alpha_min=0.2, switch_sigma=0.1)
    rho, c = out["rho"], out["c"]
    # -rho_1 div v_1 = sum_j m_j (v_1 - v_j)(x_1 - x_j) dW/dr / r over j = 0, 2
    compression = sum(0.5 * (0.0 - vj) * (0.5 - xj) * DW[0.5] / 0.5 for vj, xj in ((1.0, 0.0), (-1.0, 1.0)))
    assert compression == pytest.approx(0.625)
    hand = compression / rho[1] * (1.5 - 0.5) - (0.5 - 0.2) * 0.1 * c[1] / 1.0
    assert out["dalpha"][1] == pytest.approx(hand, rel=1e-12)
    # diverging instead: no source, only the decay
    out = _rates(("summation-density",) + BASE + ("viscosity-switch",), v=(-1.0, 0.0, 1.0),
                 alpha0=0.5, alpha=1.5, alpha_min=0.2, switch_sigma=0.1)
    assert out["dalpha"][1] == pytest.approx(-(0.5 - 0.2) * 0.1 * out["c"][1], rel=1e-12)


def test_pressure_energy_smoothed_pressure_and_rates():
    # e = 1, 2, 3 and v = 1, 0, -1, no viscosity: P_i = (gamma - 1) sum_j m_j e_j W_ij
    # (self included; W(0) = 2/3, W(0.5) = 23/48, W(1) = 1/6), then
    # a_i = -sum_j m_j (gamma - 1)^2 e_i e_j (1 / P_i + 1 / P_j) F_ij x_ij and
    # de_i = sum_j m_j (gamma - 1)^2 e_i e_j / P_i F_ij v_ij x_ij, F = dW/dr / r
    # (viscosity's term with zero coefficients adds exactly 0, and makes these the seed's
    # pressure-energy terms: one compile serves both tests)
    e, v, x = np.array([1.0, 2.0, 3.0]), np.array([1.0, 0.0, -1.0]), np.array([0.0, 0.5, 1.0])
    out = _rates(("summation-density", "momentum", "energy", "monaghan-viscosity", "pressure-energy"),
                 v=tuple(v), e=tuple(e), alpha=0.0, beta=0.0)
    g1 = 2.0 / 3.0
    w = {0.0: 2.0 / 3.0, 0.5: 23.0 / 48.0, 1.0: 1.0 / 6.0}
    p = [g1 * sum(0.5 * e[j] * w[abs(x[i] - x[j])] for j in range(3)) for i in range(3)]
    np.testing.assert_allclose(out["p"], p, rtol=1e-12)
    assert out["p"][1] == pytest.approx(g1 * 0.5 * (23.0 / 48.0 * 4.0 + 2.0 * 2.0 / 3.0), rel=1e-12)
    for i in range(3):
        acc = de = 0.0
        for j in range(3):
            if j == i:
                continue
            d = x[i] - x[j]
            f = DW[abs(d)] / abs(d)
            acc -= 0.5 * g1**2 * e[i] * e[j] * (1.0 / p[i] + 1.0 / p[j]) * f * d
            de += 0.5 * g1**2 * e[i] * e[j] / p[i] * f * (v[i] - v[j]) * d
        assert out["acc"][0][i] == pytest.approx(acc, rel=1e-12)
        assert out["de"][i] == pytest.approx(de, rel=1e-12)
    # pairwise antisymmetric forces: momentum is conserved; the work balances the heating
    assert abs(np.sum(0.5 * out["acc"][0])) < 1e-14
    assert np.sum(0.5 * (out["de"] + v * out["acc"][0])) == pytest.approx(0.0, abs=1e-14)


@pytest.mark.parametrize("terms,field,value,match", [
    (("summation-density",) + BASE + ("density-diffusion",), None, None, "continuity-density only"),
    (("summation-density", "momentum", "energy", "viscosity-switch"), None, None, "needs monaghan-viscosity"),
    (("summation-density",) + BASE + ("viscosity-switch",), "alpha_min", 3.0, "alpha_min = 3.0"),
    (("continuity-density",) + BASE + ("pressure-energy",), None, None, "built on summation-density"),
])
def test_bad_term_combinations_are_named(terms, field, value, match):
    kw = {field: value} if field else {}
    with pytest.raises(engine.SceneError, match=match):
        _scene(terms, **kw)


def _cubic(q):
    return np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0)) * 2 / 3


def _dcubic(q):
    return np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0)) * 2 / 3


def test_adaptive_h_solves_density_and_grad_h_forces():
    """40 particles on a jittered lattice with free ends: the engine's h_i, rho_i and
    omega_i against the defining equations evaluated over all pairs, and the grad-h
    accelerations and energy rates (at rest: no viscous force) likewise."""
    rng = np.random.default_rng(7)
    n, dx, eta = 40, 0.025, 1.2
    x = np.arange(n) * dx + rng.uniform(-0.2, 0.2, n) * dx
    m = np.full(n, dx)
    e = rng.uniform(1.0, 2.0, n)
    scene = engine.Scene(pos=x[None, :], vel=np.zeros((1, n)), rho=np.ones(n), e=e, m=m,
                         h=np.full(n, eta * dx), gamma=1.4, t_end=1.0, domain=(-0.1, 1.1), eta=eta,
                         terms=ADAPTIVE_AT_REST)
    scene.validate()
    be = CpuBackend(engine.compiled_bodies(scene), n)
    be.load(engine.initial_state(scene))
    be.init()
    got = engine._sorted(be.fetch(("pid", "pos", "rho", "h", "omega", "acc", "de")))
    xs, h, rho, omega = got["pos"][0], got["h"], got["rho"], got["omega"]
    d = xs[:, None] - xs[None, :]
    r = np.abs(d)
    q = r / h[:, None]
    w = _cubic(q) / h[:, None]
    dwdr = _dcubic(q) / h[:, None] ** 2
    np.testing.assert_allclose(rho, (m[None, :] * w).sum(axis=1), rtol=1e-12)
    np.testing.assert_allclose(rho, m * eta / h, rtol=1e-9)  # the h-rho relation, 1D
    dwdh = -(w + r * dwdr) / h[:, None]
    np.testing.assert_allclose(omega, 1 + h / rho * (m[None, :] * dwdh).sum(axis=1), rtol=1e-12)
    assert np.ptp(h) > 0.05 * h.mean()  # the lattice's jitter and free ends do vary h
    # forces: a_i = -sum_j m_j [P_i / (omega_i rho_i^2) F_ij(h_i) + P_j / (omega_j rho_j^2) F_ij(h_j)] x_ij
    p = 0.4 * rho * e
    g = p / (omega * rho**2)
    with np.errstate(divide="ignore", invalid="ignore"):
        fi = np.where(r > 0, dwdr / r, 0.0)
        fj = np.where(r > 0, _dcubic(r / h[None, :]) / h[None, :] ** 2 / r, 0.0)
    acc = -(m[None, :] * (g[:, None] * fi + g[None, :] * fj) * d).sum(axis=1)
    scale = np.abs(acc).max()
    np.testing.assert_allclose(got["acc"][0], acc, rtol=1e-10, atol=1e-12 * scale)
    np.testing.assert_allclose(got["de"], 0.0, atol=1e-14)  # at rest: no work done


# slow: a scene specification no other fast test uses (~22 s of compile on 2 cores); the fast
# suite checks adaptive h against all pairs and pressure-energy against a hand sum above
@pytest.mark.slow
def test_adaptive_pressure_energy_against_all_pairs():
    """The same jittered lattice, moving, with pressure-energy and adaptive h: P_i, the
    grad-h coefficient A_i = h_i dP_i/dh_i / ((gamma - 1) d rho_i omega_i) and the rates
    a_i = -sum_j m_j (g-1)^2 e_i e_j [f_ij / P_i F_ij(h_i) + f_ji / P_j F_ij(h_j)] x_ij and
    de_i = sum_j m_j (g-1)^2 e_i e_j f_ij / P_i F_ij(h_i) v_ij x_ij, f_ij = 1 - A_i / e_j
    (Hopkins 2013), over all pairs; and the pair forces conserve momentum and energy."""
    rng = np.random.default_rng(11)
    n, dx, eta, g1 = 40, 0.025, 1.2, 0.4
    x = np.arange(n) * dx + rng.uniform(-0.2, 0.2, n) * dx
    m = np.full(n, dx)
    e = rng.uniform(1.0, 2.0, n)
    v = rng.normal(0.0, 0.3, n)
    scene = engine.Scene(pos=x[None, :], vel=v[None, :], rho=np.ones(n), e=e, m=m,
                         h=np.full(n, eta * dx), gamma=1.4, t_end=1.0, domain=(-0.1, 1.1), eta=eta,
                         terms=("summation-density", "momentum", "energy", "adaptive-h", "pressure-energy"))
    scene.validate()
    be = CpuBackend(engine.compiled_bodies(scene), n)
    be.load(engine.initial_state(scene))
    be.init()
    got = engine._sorted(be.fetch(("pid", "pos", "vel", "e", "rho", "p", "h", "omega", "acc", "de")))
    xs, vs, es, h, rho = got["pos"][0], got["vel"][0], got["e"], got["h"], got["rho"]
    d = xs[:, None] - xs[None, :]
    r = np.abs(d)
    w = _cubic(r / h[:, None]) / h[:, None]
    dwdr = _dcubic(r / h[:, None]) / h[:, None] ** 2
    dwdh = -(w + r * dwdr) / h[:, None]
    p = g1 * (m[None, :] * es[None, :] * w).sum(axis=1)
    np.testing.assert_allclose(got["p"], p, rtol=1e-12)
    omega = 1 + h / rho * (m[None, :] * dwdh).sum(axis=1)
    a_coef = h * g1 * (m[None, :] * es[None, :] * dwdh).sum(axis=1) / (g1 * rho * omega)
    np.testing.assert_allclose(got["omega"], a_coef, rtol=1e-10, atol=1e-14)
    with np.errstate(divide="ignore", invalid="ignore"):
        fi = np.where(r > 0, dwdr / r, 0.0)
        fj = np.where(r > 0, _dcubic(r / h[None, :]) / h[None, :] ** 2 / r, 0.0)
    pe = g1**2 * es[:, None] * es[None, :]
    f_ij = 1 - a_coef[:, None] / es[None, :]
    f_ji = 1 - a_coef[None, :] / es[:, None]
    acc = -(m[None, :] * pe * (f_ij / p[:, None] * fi + f_ji / p[None, :] * fj) * d).sum(axis=1)
    de = (m[None, :] * pe * f_ij / p[:, None] * fi * (vs[:, None] - vs[None, :]) * d).sum(axis=1)
    np.testing.assert_allclose(got["acc"][0], acc, rtol=1e-10, atol=1e-12 * np.abs(acc).max())
    np.testing.assert_allclose(got["de"], de, rtol=1e-10, atol=1e-12 * np.abs(de).max())
    assert abs(np.sum(m * got["acc"][0])) < 1e-12 * np.sum(m * np.abs(acc))
    assert abs(np.sum(m * (got["de"] + vs * got["acc"][0]))) < 1e-12 * np.sum(m * np.abs(de))


def test_free_and_open_ends_share_one_compile_and_only_open_turns_a_leaver_into_buffer():
    terms, kinds = BASE + ("summation-density",), {}
    for boundary in ("free", "open"):
        scene = _scene(terms, v=(0.0, 0.0, 20.0), boundary=boundary)
        be = CpuBackend(engine.compiled_bodies(scene), scene.n)
        be.load(engine.initial_state(scene))
        be.init()
        be.run_steps(20)
        out = engine._sorted(be.fetch(("pid", "pos", "kind")))
        kinds[boundary], x_open = out["kind"], out["pos"][0]
    assert engine.compile_key(_scene(terms, boundary="free")) == engine.compile_key(_scene(terms, boundary="open"))
    assert list(kinds["free"]) == [0, 0, 0]
    left = (x_open < 0.0) | (x_open > 1.0)  # the domain is [0, 1]; the fast particle is past x = 1
    assert left[2] and list(kinds["open"] == FROZEN) == list(left)
