"""The cell-list pair loops in 2D and 3D against an all-pairs evaluation on random
particle sets, for every mix of free and periodic axes (periodic in two or three axes
wraps round the corners too) and for walls on axis 0.

The brute force is numpy over every pair and every image, written apart from the engine.
Tolerances as in 1D: density and accelerations to 1e-12 relative (the sums differ only in
order), energy rates to 1e-12 of their scale."""
import itertools
import math

import numpy as np
import pytest

from sph import engine
from sph.cpu import CpuBackend

SIGMA = {2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}  # the cubic spline's normalisation


def cubic(q, d):
    return SIGMA[d] * np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0))


def dcubic(q, d):
    return SIGMA[d] * np.where(q < 1, -3 * q + 2.25 * q**2, np.where(q < 2, -0.75 * (2 - q) ** 2, 0.0))


def images(scene):
    """(separations (d, n, n), velocities of j as seen by i (d, n, n), mask) of every image
    a pair interacts through: the minimum image on periodic axes, and for the particles
    within a support of walls j's mirror across each of them and, near a corner, across
    several (each mirrored axis's velocity reversed)."""
    pos, vel, h = scene.pos, scene.vel, scene.h
    d, n = pos.shape
    bounds = [scene.domain] + list(scene.box)
    sep = pos[:, :, None] - pos[:, None, :]
    for k, mode in enumerate(scene.boundaries):
        if mode == "periodic":
            period = bounds[k][1] - bounds[k][0]
            sep[k] -= period * np.floor(sep[k] / period + 0.5)
    vj = np.broadcast_to(vel[:, None, :], sep.shape)
    walled = [k for k, mode in enumerate(scene.boundaries) if mode == "walls"]
    out = []
    # each walled axis: no mirror, the lower wall's or the upper wall's
    for sides in itertools.product((None, 0, 1), repeat=len(walled)):
        mirror, vm, mask = sep.copy(), np.array(vj), np.ones(n, bool)
        for k, side in zip(walled, sides):
            if side is not None:
                wall = bounds[k][side]
                mirror[k] = pos[k][:, None] - (2 * wall - pos[k][None, :])
                vm[k] = -vm[k]
                mask &= np.abs(pos[k] - wall) < 2 * h
        out.append((mirror, vm, np.broadcast_to(mask[:, None], (n, n))))
    return out


def brute_force(scene):
    d = scene.dim
    m, h, e, g = scene.m, scene.h, scene.e, scene.gamma
    hij = 0.5 * (h[:, None] + h[None, :])
    pairs = images(scene)
    rho = np.zeros(scene.n)
    for sep, _, mask in pairs:
        r = np.sqrt(np.sum(sep**2, axis=0))
        rho += np.sum(np.where(mask, m[None, :] * cubic(r / hij, d) / hij**d, 0.0), axis=1)
    p = (g - 1) * rho * e
    c = np.sqrt(g * p / rho)
    acc = np.zeros((d, scene.n))
    de = np.zeros(scene.n)
    for sep, vj, mask in pairs:
        r = np.sqrt(np.sum(sep**2, axis=0))
        ok = mask & (r > 0) & (r < 2 * hij)
        rs = np.where(ok, r, 1.0)
        f = np.where(ok, dcubic(rs / hij, d) / hij ** (d + 1) / rs, 0.0)
        vr = np.sum((scene.vel[:, :, None] - vj) * sep, axis=0)
        mu = hij * vr / (r * r + 0.01 * hij**2)
        visc = np.where(vr < 0, (-scene.alpha * 0.5 * (c[:, None] + c[None, :]) * mu + scene.beta * mu**2)
                        / (0.5 * (rho[:, None] + rho[None, :])), 0.0)
        coef = m[None, :] * (p[:, None] / rho[:, None] ** 2 + p[None, :] / rho[None, :] ** 2 + visc) * f
        acc -= np.sum(coef[None] * sep, axis=2)
        de += 0.5 * np.sum(coef * vr, axis=1)
    return rho, acc, de


# each mix of modes compiles the engine anew (15 to 40 s on the CI machine): CI runs a 2D
# box periodic in y (sod-2d's mix, compiled once for both) and a 3D box with walls in x
# and y, whose corners meet the periodic z
SLOW = pytest.mark.slow
CASES = [(2, ("free", "periodic")), (3, ("walls", "walls", "periodic")),
         pytest.param(2, ("periodic", "periodic"), marks=SLOW), pytest.param(2, ("walls", "periodic"), marks=SLOW),
         pytest.param(2, ("free", "free"), marks=SLOW), pytest.param(2, ("periodic", "free"), marks=SLOW),
         pytest.param(2, ("walls", "walls"), marks=SLOW), pytest.param(2, ("free", "walls"), marks=SLOW),
         pytest.param(3, ("walls", "free", "periodic"), marks=SLOW),
         pytest.param(3, ("walls", "periodic", "periodic"), marks=SLOW),
         pytest.param(3, ("walls", "walls", "walls"), marks=SLOW),
         pytest.param(3, ("periodic", "periodic", "periodic"), marks=SLOW)]


def random_scene(dim, axes):
    rng = np.random.default_rng(dim * 10 + len(set(axes)))
    n = 400 if dim == 2 else 500
    box = [(0.0, 1.0)] * dim
    pos = rng.uniform(0.02, 0.98, (dim, n))
    h = rng.uniform(0.04, 0.06, n) if dim == 2 else rng.uniform(0.08, 0.1, n)
    return engine.Scene(pos=pos, vel=rng.normal(0, 1, (dim, n)), rho=np.ones(n), e=rng.uniform(0.5, 2.0, n),
                        m=rng.uniform(0.5, 1.5, n) / n, h=h, gamma=1.4, t_end=1.0, domain=box[0],
                        boundary=axes[0], box=tuple(box[1:]), transverse=tuple(axes[1:]),
                        terms=("summation-density", "momentum", "energy", "monaghan-viscosity"))


def first_rates(scene, names):
    be = CpuBackend(engine.compiled_bodies(scene), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    return be.fetch(names)


@pytest.mark.parametrize("dim,axes", CASES, ids=lambda c: "-".join(c) if isinstance(c, tuple) else f"{c}d")
def test_cell_lists_match_all_pairs_in_more_dimensions(dim, axes):
    scene = random_scene(dim, axes)
    got = engine._sorted(first_rates(scene, ("pid", "rho", "acc", "de")))
    rho, acc, de = brute_force(scene)
    assert np.allclose(got["rho"], rho, rtol=1e-12, atol=0)
    assert np.allclose(got["acc"], acc, rtol=1e-12, atol=1e-12 * np.abs(acc).max())
    assert np.allclose(got["de"], de, rtol=1e-12, atol=1e-12 * np.abs(de).max())


def test_the_pair_list_holds_every_neighbour_and_image_and_gives_the_same_forces(monkeypatch):
    """The density pass's pair list (sph.pairs) on the 3D walled box of the test above:
    each particle's list is its set of neighbours and their mirror images as the all-pairs
    count finds them (itself included, as in the density sum); and with a list too short
    for some particles (they visit the cells instead) or none at all, the forces are the
    same bit for bit (the same pairs, summed in the same order)."""
    scene = random_scene(3, ("walls", "walls", "periodic"))
    full = first_rates(scene, ("pid", "nbr", "rho", "acc", "de"))
    pid, nbr = full["pid"], full["nbr"].astype(np.int64)
    hij = 0.5 * (scene.h[:, None] + scene.h[None, :])
    walled = [k for k, mode in enumerate(scene.boundaries) if mode == "walls"]
    want = {i: set() for i in range(scene.n)}
    for (sep, _, mask), sides in zip(images(scene), itertools.product((None, 0, 1), repeat=len(walled))):
        code = sum((side + 1) << (2 * k) for k, side in zip(walled, sides) if side is not None)
        near = mask & (np.sqrt(np.sum(sep**2, axis=0)) < 2 * hij)
        for i, j in zip(*np.nonzero(near)):
            want[i].add((j, code))
    mirrors = 1 << (2 * scene.dim)
    counts = nbr[0]
    assert counts.max() < nbr.shape[0]  # the default list holds all of this box's neighbours
    for slot in range(scene.n):
        got = {(pid[e // mirrors], e % mirrors) for e in nbr[1:counts[slot] + 1, slot]}
        assert got == want[pid[slot]]
    for rows in (int(np.median(counts)) + 1, 0):
        monkeypatch.setattr(engine, "LIST_ROWS", {**engine.LIST_ROWS, 3: rows})
        other = first_rates(scene, ("pid", "rho", "acc", "de"))
        for name in ("pid", "rho", "acc", "de"):
            assert np.array_equal(other[name], full[name]), (rows, name)


def test_a_periodic_axis_wraps_a_drifted_particle_back():
    """A lattice periodic in y drifting along y: every particle crosses y = 1 and must
    come back in at y = 0, each row moved by v t (x is free: the gas expands along it, the
    same for every row; the modes and terms are the all-pairs test's 2D case, so it reuses
    that compile)."""
    k = (np.arange(8) + 0.5) / 8
    x, y = (a.ravel() for a in np.meshgrid(k, k, indexing="ij"))
    n = x.size
    vel = np.zeros((2, n))
    vel[1] = 3.0
    scene = engine.Scene(pos=np.array([x, y]), vel=vel, rho=np.ones(n), e=np.ones(n), m=np.full(n, 1.0 / n),
                         h=np.full(n, 0.15), gamma=1.4, t_end=0.5, domain=(0.0, 1.0), boundary="free",
                         box=((0.0, 1.0),), transverse=("periodic",),
                         terms=("summation-density", "momentum", "energy", "monaghan-viscosity"))
    out = engine.run(scene, backend="cpu")["state"]
    assert np.all((out["pos"][1] >= 0.0) & (out["pos"][1] < 1.0))
    shift = (out["pos"][1] - y - 3.0 * 0.5 + 0.5) % 1.0 - 0.5
    assert np.abs(shift).max() < 1e-9 and np.abs(out["vel"][1] - 3.0).max() < 1e-9
