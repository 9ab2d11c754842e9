"""Boundaries along axis 0: what a pair's separation is across them (the periodic
minimum image, a wall's mirror image), which images a particle sees, and what a drift
across them does (back into a periodic box; an open end's buffer particle joins the
fluid inside, a fluid particle leaving becomes buffer).

Modes: free (0), periodic (1), walls (2). Open ends compile as free ends: whether they
are open is read at run time from grid_f, the grid's values (sph.neighbours)."""
import math
from types import SimpleNamespace

import numba

from sph.kernels import SUPPORT
from sph.state import FROZEN

BOUNDARY_MODES = {"free": 0, "periodic": 1, "walls": 2, "open": 0}


def make_boundary(dim, mode):
    periodic = mode == 1
    walls = mode == 2

    @numba.njit(inline="always")
    def separation(i, j, s, mirror):
        """x_i - x_j along each axis (as a 3-tuple; unused axes 0), with the periodic
        minimum image, or with j's mirror image across wall `mirror` (1 lo, 2 hi)."""
        r0 = s.pos[0, i] - s.pos[0, j]
        if periodic:
            period = s.grid_f[2 * dim]
            r0 -= period * math.floor(r0 / period + 0.5)
        if mirror == 1:
            r0 = s.pos[0, i] - (2.0 * s.grid_f[2 * dim + 1] - s.pos[0, j])
        elif mirror == 2:
            r0 = s.pos[0, i] - (2.0 * s.grid_f[2 * dim + 2] - s.pos[0, j])
        r1 = s.pos[1, i] - s.pos[1, j] if dim > 1 else 0.0
        r2 = s.pos[2, i] - s.pos[2, j] if dim > 2 else 0.0
        return r0, r1, r2

    @numba.njit(inline="always")
    def image_vel0(j, s, mirror):
        """Axis-0 velocity of j's image: reversed in a wall's mirror."""
        return -s.vel[0, j] if mirror != 0 else s.vel[0, j]

    @numba.njit(inline="always")
    def images(i, s):
        """How many wall images to visit for particle i: 1 (none) or more."""
        if not walls:
            return 1
        reach = SUPPORT * s.h[i]
        n = 1
        if s.pos[0, i] - s.grid_f[2 * dim + 1] < reach:
            n = 2
        if s.grid_f[2 * dim + 2] - s.pos[0, i] < reach:
            n = 3
        return n

    @numba.njit(inline="always")
    def image_kind(i, s, img):
        """Mirror code of image number img for particle i (0: the particle itself, -1: none)."""
        if img == 0 or not walls:
            return 0
        reach = SUPPORT * s.h[i]
        if img == 1 and s.pos[0, i] - s.grid_f[2 * dim + 1] < reach:
            return 1
        if img == 2 and s.grid_f[2 * dim + 2] - s.pos[0, i] < reach:
            return 2
        return -1

    @numba.njit(inline="always")
    def after_drift(i, s):
        """A drifted particle back into a periodic box (which the cell search assumes);
        across an open end, fluid becomes buffer and buffer fluid."""
        lo, hi = s.grid_f[2 * dim + 1], s.grid_f[2 * dim + 2]
        if s.kind[i] == FROZEN:
            if s.grid_f[2 * dim + 3] != 0.0 and lo <= s.pos[0, i] <= hi:
                s.kind[i] = 0
            return
        if periodic:
            s.pos[0, i] = lo + (s.pos[0, i] - lo) % s.grid_f[2 * dim]
        if s.grid_f[2 * dim + 3] != 0.0 and not lo <= s.pos[0, i] <= hi:
            s.kind[i] = FROZEN

    return SimpleNamespace(separation=separation, image_vel0=image_vel0, images=images, image_kind=image_kind,
                           after_drift=after_drift)
