"""The cell-list pair loops against an all-pairs evaluation on random particle sets.

The brute force below is written independently of the engine (numpy, every pair), for
free, periodic and wall boundaries. Tolerances: density and accelerations to 1e-12
relative (the sums differ only in order), energy rates to 1e-12 of their scale."""
import numpy as np
import pytest

from sph import engine
from sph.cpu import CpuBackend


def cubic(q):
    return np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0)) * 2 / 3


def dcubic(q):
    return np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0)) * 2 / 3


def brute_force(scene, boundary, conductivity=False):
    x, v = scene.pos[0], scene.vel[0]
    m, h, e, g = scene.m, scene.h, scene.e, scene.gamma
    a, b = scene.domain
    dx = x[:, None] - x[None, :]
    vj = np.broadcast_to(v[None, :], dx.shape)
    pairs = [(dx, vj, ~np.eye(x.size, dtype=bool))]
    if boundary == "periodic":
        dx = dx - (b - a) * np.floor(dx / (b - a) + 0.5)
        pairs = [(dx, vj, ~np.eye(x.size, dtype=bool))]
    if boundary == "walls":
        for wall in (a, b):
            near = np.abs(x - wall) < 2 * h
            img = x[:, None] - (2 * wall - x[None, :])
            mask = near[:, None] & np.ones_like(img, dtype=bool)
            pairs.append((img, -vj, mask))
    hij = 0.5 * (h[:, None] + h[None, :])
    rho = np.zeros(x.size)
    for d, _, mask in pairs:
        keep = mask | (d == 0) if d is pairs[0][0] else mask
        rho += np.sum(np.where(keep, m[None, :] * cubic(np.abs(d) / hij) / hij, 0.0), axis=1)
    p = (g - 1) * rho * e
    c = np.sqrt(g * p / rho)
    acc = np.zeros(x.size)
    de = np.zeros(x.size)
    for d, vjj, mask in pairs:
        r = np.abs(d)
        ok = mask & (r > 0) & (r < 2 * hij)
        rs = np.where(ok, r, 1.0)
        f = np.where(ok, dcubic(rs / hij) / hij**2 / rs, 0.0)
        vij = v[:, None] - vjj
        vr = vij * d
        mu = hij * vr / (d * d + 0.01 * hij**2)
        visc = np.where(vr < 0, (-scene.alpha * 0.5 * (c[:, None] + c[None, :]) * mu + scene.beta * mu**2)
                        / (0.5 * (rho[:, None] + rho[None, :])), 0.0)
        coef = m[None, :] * (p[:, None] / rho[:, None] ** 2 + p[None, :] / rho[None, :] ** 2 + visc) * f
        acc -= np.sum(coef * d, axis=1)
        de += 0.5 * np.sum(coef * vr, axis=1)
        if conductivity:  # Price (2008): alpha_u sqrt(|dp| / rho_ij) (e_i - e_j) / rho_ij dW/dr
            rho_ij = 0.5 * (rho[:, None] + rho[None, :])
            vsig = np.sqrt(np.abs(p[:, None] - p[None, :]) / rho_ij)
            de += np.sum(m[None, :] * scene.alpha_u * vsig * (e[:, None] - e[None, :]) / rho_ij * f * rs, axis=1)
    return rho, acc, de


# each boundary and term set compiles the engine anew (15 to 60 s on the CI machine):
# conductivity runs in CI with free ends (the seed's conductivity test compiles the same
# loops), with the others under --runslow
@pytest.mark.parametrize("boundary,conductivity", [("free", False), ("periodic", False), ("walls", False),
                                                   ("free", True),
                                                   pytest.param("periodic", True, marks=pytest.mark.slow),
                                                   pytest.param("walls", True, marks=pytest.mark.slow)])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_cell_lists_match_all_pairs(boundary, seed, conductivity):
    rng = np.random.default_rng(seed)
    n = 300
    domain = (0.0, 1.0)
    x = rng.uniform(0.02, 0.98, n)
    if seed != 3:  # seeds 1 and 2 start in cell order (the sort is skipped), 3 in draw order
        x = np.sort(x)
    h = np.full(n, 0.02) if boundary == "periodic" else rng.uniform(0.01, 0.03, n)
    scene = engine.Scene(pos=x[None, :], vel=rng.normal(0, 1, (1, n)), rho=np.ones(n),
                         e=rng.uniform(0.5, 2.0, n), m=rng.uniform(0.5, 1.5, n) / n, h=h, gamma=1.4,
                         t_end=1.0, domain=domain, boundary=boundary, alpha_u=0.7,
                         terms=("summation-density", "momentum", "energy", "monaghan-viscosity")
                         + (("artificial-conductivity",) if conductivity else ()))
    be = CpuBackend(engine.compiled_bodies(scene), n)
    be.load(engine.initial_state(scene))
    be.init()
    got = engine._sorted(be.fetch(("pid", "rho", "acc", "de")))
    rho, acc, de = brute_force(scene, boundary, conductivity)
    assert np.allclose(got["rho"], rho, rtol=1e-12, atol=0)
    assert np.allclose(got["acc"][0], acc, rtol=1e-12, atol=1e-12 * np.abs(acc).max())
    assert np.allclose(got["de"], de, rtol=1e-12, atol=1e-12 * np.abs(de).max())
