"""Boundaries, per axis: what a pair's separation is across them (the periodic minimum
image, a wall's mirror image), which images a particle sees, and what a drift across them
does (back into a periodic box; an open end's buffer particle joins the fluid inside, a
fluid particle leaving becomes buffer).

Modes: free (0), periodic (1), walls (2). Any axis may be free, periodic or walled; open
ends are on axis 0 (buffer particles feed the flow along x). Open ends compile as free
ends: whether they are open is read at run time from grid_f, the grid's values
(sph.neighbours).

A particle within a support of a wall sees every neighbour's mirror image across it as
well, and near a corner of walls the images across each of them and across both: a
mirror code holds, per axis k, 0 (no mirror), 1 (the lower wall) or 2 (the upper) in bits
2k and 2k + 1. An image within reach of i is a neighbour within reach of i mirrored, so
the cells around i hold every candidate."""
from types import SimpleNamespace

import numba

from sph.kernels import SUPPORT
from sph.state import FROZEN

BOUNDARY_MODES = {"free": 0, "periodic": 1, "walls": 2, "open": 0}
# the modes an axis other than 0 may have
TRANSVERSE = ("free", "periodic", "walls")


def modes_of(boundaries):
    """The per-axis modes (BOUNDARY_MODES values) of per-axis boundary names."""
    return tuple(BOUNDARY_MODES[b] for b in boundaries)


def wrap_mask(modes):
    """The periodic axes of per-axis modes, as bits (axis k: bit k)."""
    return sum(1 << k for k, mode in enumerate(modes) if mode == 1)


def grid_slots(dim):
    """Where grid_f holds the walls' lower and upper positions (one per axis) and the
    open-ends flag."""
    return 3 * dim, 4 * dim, 5 * dim


def mirror_codes(dim, modes):
    """How many mirror codes a pair list must tell apart (sph.pairs): 4^dim with walls."""
    return 1 << (2 * dim) if 2 in modes else 1


def make_boundary(dim, modes):
    """The boundary functions for per-axis modes (a tuple of dim BOUNDARY_MODES values)."""
    wrap = wrap_mask(modes)
    walled = sum(1 << k for k, mode in enumerate(modes) if mode == 2)
    wall_lo, wall_hi, open_end = grid_slots(dim)

    @numba.njit(inline="always")
    def near_wall(i, k, s):
        """0, or the wall of axis k within a support of particle i: 1 lower, 2 upper (a
        walled axis is at least two supports long, so never both)."""
        reach = SUPPORT * s.h[i]
        if s.pos[k, i] - s.grid_f[wall_lo + k] < reach:
            return 1
        if s.grid_f[wall_hi + k] - s.pos[k, i] < reach:
            return 2
        return 0

    @numba.njit(inline="always")
    def box(k, slot, axes, s):
        """grid_f's value for axis k from `slot` on, where axis k is one of `axes`, else 0."""
        return s.grid_f[slot + k] if k < dim and (axes >> k) & 1 else 0.0

    @numba.njit(inline="always")
    def origin(i, s):
        """What every separation from particle i reads of it and the box: its position,
        and each axis's period and walls (0 where the axis has none), as one tuple
        (x_0.., period_0.., lower wall_0.., upper wall_0..), read once a particle. A pair
        loop's stores to the neighbour list keep the compiler from hoisting these reads
        out of the loop itself: inside it they would be six loads a candidate in 3D."""
        x = (s.pos[0, i], s.pos[1, i] if dim > 1 else 0.0, s.pos[2, i] if dim > 2 else 0.0)
        return x + (box(0, 2 * dim, wrap, s), box(1, 2 * dim, wrap, s), box(2, 2 * dim, wrap, s),
                    box(0, wall_lo, walled, s), box(1, wall_lo, walled, s), box(2, wall_lo, walled, s),
                    box(0, wall_hi, walled, s), box(1, wall_hi, walled, s), box(2, wall_hi, walled, s))

    @numba.njit(inline="always")
    def axis_separation(o, j, k, s, mirror):
        """x_i - x_j along axis k, from particle i's origin o: the periodic minimum
        image, or to j's mirror image. On a periodic axis every particle lies in its box
        or within a spacing of it (a lattice's first row may sit on or just past an end
        until after_drift wraps it), so |r| < 1.5 periods and a compare finds the image,
        with no division a candidate; where |r| is half a period either image is more
        than a support away (a periodic axis spans several), so no pair sum depends on
        which."""
        if (walled >> k) & 1:
            side = (mirror >> (2 * k)) & 3
            if side == 1:
                return o[k] - (2.0 * o[6 + k] - s.pos[k, j])
            if side == 2:
                return o[k] - (2.0 * o[9 + k] - s.pos[k, j])
        r = o[k] - s.pos[k, j]
        if (wrap >> k) & 1:
            period = o[3 + k]
            if r >= 0.5 * period:
                return r - period
            if r < -0.5 * period:
                return r + period
        return r

    @numba.njit(inline="always")
    def separation(o, j, s, mirror):
        """x_i - x_j along each axis (as a 3-tuple; unused axes 0) to j or its image, from
        particle i's origin o."""
        r0 = axis_separation(o, j, 0, s, mirror)
        r1 = axis_separation(o, j, 1, s, mirror) if dim > 1 else 0.0
        r2 = axis_separation(o, j, 2, s, mirror) if dim > 2 else 0.0
        return r0, r1, r2

    @numba.njit(inline="always")
    def image_flip(k, mirror):
        """-1 where an image is mirrored across axis k's wall, else 1: a vector's axis-k
        component takes it, a tensor's (a, b) component the product of a's and b's."""
        return -1.0 if (mirror >> (2 * k)) & 3 else 1.0

    @numba.njit(inline="always")
    def image_vel(j, k, s, mirror):
        """Axis-k velocity of j's image: reversed in a mirror across that axis's wall."""
        return image_flip(k, mirror) * s.vel[k, j]

    @numba.njit(inline="always")
    def images(i, s):
        """How many images to visit for particle i: itself, and twice as many for each
        wall within its support."""
        n = 1
        for k in range(dim):
            if (walled >> k) & 1 and near_wall(i, k, s):
                n *= 2
        return n

    @numba.njit(inline="always")
    def image_kind(i, s, img):
        """Mirror code of image number img for particle i (0: the particle itself): bit b
        of img mirrors across the b-th wall near i."""
        mirror = 0
        b = 0
        for k in range(dim):
            if (walled >> k) & 1:
                side = near_wall(i, k, s)
                if side:
                    if (img >> b) & 1:
                        mirror |= side << (2 * k)
                    b += 1
        return mirror

    @numba.njit(inline="always")
    def after_drift(i, s):
        """A drifted particle back into a periodic box (which the cell search assumes);
        one that crossed a wall reflected back, its velocity along the wall's normal
        reversed (mirror images repel less as a particle nears its own, and not at all
        where the pressure is zero, as at a thin jet's tip); across an open end, fluid
        becomes buffer and buffer fluid."""
        lo, hi = s.grid_f[wall_lo], s.grid_f[wall_hi]
        if s.kind[i] == FROZEN:
            if s.grid_f[open_end] != 0.0 and lo <= s.pos[0, i] <= hi:
                s.kind[i] = 0
            return
        for k in range(dim):
            if (wrap >> k) & 1:  # a periodic axis's grid starts at its box's lower end
                s.pos[k, i] = s.grid_f[k] + (s.pos[k, i] - s.grid_f[k]) % s.grid_f[2 * dim + k]
            if (walled >> k) & 1:
                x, below, above = s.pos[k, i], s.grid_f[wall_lo + k], s.grid_f[wall_hi + k]
                if x < below or x > above:
                    s.pos[k, i] = 2.0 * (below if x < below else above) - x
                    s.vel[k, i] = -s.vel[k, i]
        if s.grid_f[open_end] != 0.0 and not lo <= s.pos[0, i] <= hi:
            s.kind[i] = FROZEN

    return SimpleNamespace(origin=origin, separation=separation, image_vel=image_vel, image_flip=image_flip, images=images,
                           image_kind=image_kind, after_drift=after_drift, mirrors=mirror_codes(dim, modes))
