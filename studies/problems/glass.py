"""A glass: n^dim particles placed at random in a periodic box by a seeded generator,
then moved by particle shifting (Lind, Xu, Stansby & Rogers 2012: dx = -D grad C, with C
the kernel sum of the particles' volumes, 1 where they are spread evenly) until C varies
by less than GLASS_SPREAD. It is disordered as a fluid at rest is, with no lattice's
preferred directions, and reproducible from its seed."""
import math

import numpy as np

GLASS_SPREAD = 0.01  # std / mean of C at which the relaxation stops
GLASS_ITERATIONS = 400  # at most; 2D at 64^2 reaches the spread in about 120
ETA = 1.3  # h / spacing of the relaxation's kernel
DIFFUSION = 0.5  # D / h^2: 1 overshoots and the spread stops falling
CAP = 0.1  # the largest move in one iteration, in spacings
SIGMA = {2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}  # the cubic spline's normalisation


def _slope(q):
    """dW/dq of the cubic spline, held at its value at q = 2/3 below it (Thomas &
    Couchman 1992), so that a close pair still pushes apart: with the spline's own
    slope, which vanishes at q = 0, pairs clump at a fifth of a spacing."""
    return np.where(q < 2.0 / 3.0, -1.0, np.where(q < 1.0, -3.0 * q + 2.25 * q * q, -0.75 * (2.0 - q) ** 2))


def _pairs(pos, period, reach):
    from scipy.spatial import cKDTree
    pairs = cKDTree(pos, boxsize=period).query_pairs(reach, output_type="ndarray")
    d = pos[pairs[:, 0]] - pos[pairs[:, 1]]
    d -= period * np.round(d / period)
    return pairs, d, np.sqrt(np.sum(d * d, axis=1))


def spread(pos, period, spacing):
    """std / mean of C = sum_j V_j W_ij (the particle itself included) over a glass."""
    count, dim = pos.shape
    h = ETA * spacing
    pairs, _, r = _pairs(pos, period, 2.0 * h)
    q = r / h
    w = SIGMA[dim] / h**dim * spacing**dim * np.where(q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q**3, 0.25 * (2.0 - q) ** 3)
    c = np.full(count, SIGMA[dim] / h**dim * spacing**dim)
    np.add.at(c, pairs[:, 0], w)
    np.add.at(c, pairs[:, 1], w)
    return float(np.std(c) / np.mean(c))


def glass(a, b, n, dim, seed):
    """Positions (dim, n^dim) in [a, b)^dim."""
    period = b - a
    count = n**dim
    spacing = period / n
    h = ETA * spacing
    pos = np.random.default_rng(seed).random((count, dim)) * period
    for k in range(GLASS_ITERATIONS):
        if k % 10 == 0 and spread(pos, period, spacing) < GLASS_SPREAD:
            return pos.T + a
        pairs, d, r = _pairs(pos, period, 2.0 * h)
        g = SIGMA[dim] / h ** (dim + 1) * spacing**dim * _slope(r / h) / np.maximum(r, 1e-300)
        grad = np.zeros_like(pos)
        np.add.at(grad, pairs[:, 0], g[:, None] * d)
        np.add.at(grad, pairs[:, 1], -g[:, None] * d)
        step = -DIFFUSION * h * h * grad
        size = np.sqrt(np.sum(step * step, axis=1))
        step *= np.minimum(1.0, CAP * spacing / np.maximum(size, 1e-300))[:, None]
        pos = (pos + step) % period
    return pos.T + a
