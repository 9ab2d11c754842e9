"""One directional sweep of MUSCL-Hancock (or Godunov) for the Euler equations in 2D and
3D, as per-cell numba functions shared by the CPU loop (`reference.finite_volume_nd`) and
the CUDA kernels (`reference.finite_volume_nd_cuda`): one source for both.

The state is primitive (rho, vx, vy, vz, p) per cell, shape (5, N), cells numbered
x fastest. A sweep along an axis is the 1D scheme of `reference.finite_volume` on every
line of cells along it, the velocity along the axis taking the place of v and the other
two carried as passive scalars: their momentum and kinetic-energy fluxes are the mass
flux times the value upwind of the contact, which is what HLLC's star states and the
exact Riemann solution give. Each cell computes the fluxes through both its faces from
its five neighbours along the axis (the face between two cells is the same arithmetic
on the same numbers from either side, so the sweep conserves to round-off) and writes its
new state to a second array: no face or ghost arrays. Boundaries map a neighbour index
past an end back into the mesh: periodic wraps, transmissive mirrors, reflective mirrors
and flips the velocity along the axis.
"""
import math

import numba

from reference.finite_volume import pieces

VARS = 5  # rho, vx, vy, vz, p


@numba.njit
def neighbour(ia, offset, n, lo, hi):
    """(index along the axis, sign of the velocity along it) of the cell `offset` away
    from index ia on a line of n cells with boundary codes lo, hi
    (`finite_volume.BOUNDARIES`)."""
    t = ia + offset
    if t < 0:
        if lo == 2:
            return t + n, 1.0
        return -1 - t, -1.0 if lo == 1 else 1.0
    if t >= n:
        if hi == 2:
            return t - n, 1.0
        return 2 * n - 1 - t, -1.0 if hi == 1 else 1.0
    return t, 1.0


@numba.njit
def _load(w, c, axis, sign):
    """Cell c's (rho, u, t1, t2, p): u along the axis (times sign), t1, t2 the others."""
    return (w[0, c], sign * w[1 + axis, c], w[1 + (axis + 1) % 3, c], w[1 + (axis + 2) % 3, c], w[4, c])


@numba.njit
def _conserved(s, g):
    r, u, t1, t2, p = s
    return (r, r * u, r * t1, r * t2, p / (g - 1.0) + 0.5 * r * (u * u + t1 * t1 + t2 * t2))


@numba.njit
def _primitive(q, g):
    r = q[0]
    u, t1, t2 = q[1] / r, q[2] / r, q[3] / r
    return (r, u, t1, t2, (g - 1.0) * (q[4] - 0.5 * r * (u * u + t1 * t1 + t2 * t2)))


@numba.njit
def _physical(s, g):
    r, u, t1, t2, p = s
    energy = p / (g - 1.0) + 0.5 * r * (u * u + t1 * t1 + t2 * t2)
    m = r * u
    return (m, m * u + p, m * t1, m * t2, u * (energy + p))


def make_sweep(scheme, flux="hllc", limiter="mc"):
    """(signal, sweep) for one scheme, flux and limiter: the cell's largest signal speed
    over the axes, and one cell's update along an axis (True where its density or
    pressure went non-positive)."""
    riemann, slope = pieces(scheme, flux, limiter)

    @numba.njit
    def faces(a, b, c, half, g):
        """Cell b's (left, right) face states, limited from its neighbours a and c and
        evolved half a step; b's own state on both where that would lose positivity."""
        d = (slope(b[0] - a[0], c[0] - b[0]), slope(b[1] - a[1], c[1] - b[1]), slope(b[2] - a[2], c[2] - b[2]),
             slope(b[3] - a[3], c[3] - b[3]), slope(b[4] - a[4], c[4] - b[4]))
        left = (b[0] - 0.5 * d[0], b[1] - 0.5 * d[1], b[2] - 0.5 * d[2], b[3] - 0.5 * d[3], b[4] - 0.5 * d[4])
        right = (b[0] + 0.5 * d[0], b[1] + 0.5 * d[1], b[2] + 0.5 * d[2], b[3] + 0.5 * d[3], b[4] + 0.5 * d[4])
        if not (left[0] > 0.0 and right[0] > 0.0 and left[4] > 0.0 and right[4] > 0.0):
            return b, b
        fl, fr = _physical(left, g), _physical(right, g)
        ql, qr = _conserved(left, g), _conserved(right, g)
        el = _primitive((ql[0] + half * (fl[0] - fr[0]), ql[1] + half * (fl[1] - fr[1]), ql[2] + half * (fl[2] - fr[2]),
                         ql[3] + half * (fl[3] - fr[3]), ql[4] + half * (fl[4] - fr[4])), g)
        er = _primitive((qr[0] + half * (fl[0] - fr[0]), qr[1] + half * (fl[1] - fr[1]), qr[2] + half * (fl[2] - fr[2]),
                         qr[3] + half * (fl[3] - fr[3]), qr[4] + half * (fl[4] - fr[4])), g)
        if not (el[0] > 0.0 and er[0] > 0.0 and el[4] > 0.0 and er[4] > 0.0):
            return b, b
        return el, er

    @numba.njit
    def interface(left, right, g):
        """The flux between a left and a right face state: the 1D flux, the transverse
        velocities carried upwind of the contact (the mass flux's sign)."""
        f0, f1, f2 = riemann(left[0], left[1], left[4], right[0], right[1], right[4], g)
        t1, t2 = (left[2], left[3]) if f0 >= 0.0 else (right[2], right[3])
        return (f0, f1, f0 * t1, f0 * t2, f2 + 0.5 * f0 * (t1 * t1 + t2 * t2))

    @numba.njit
    def signal(c, w, g):
        a = math.sqrt(g * w[4, c] / w[0, c])
        return max(abs(w[1, c]), abs(w[2, c]), abs(w[3, c])) + a

    @numba.njit
    def sweep(c, w, out, axis, nx, ny, nz, lo, hi, lam, g):
        i, j, k = c % nx, (c // nx) % ny, c // (nx * ny)
        if axis == 0:
            ia, n, stride = i, nx, 1
        elif axis == 1:
            ia, n, stride = j, ny, nx
        else:
            ia, n, stride = k, nz, nx * ny
        base = c - ia * stride
        m2, sm2 = neighbour(ia, -2, n, lo, hi)
        m1, sm1 = neighbour(ia, -1, n, lo, hi)
        p1, sp1 = neighbour(ia, 1, n, lo, hi)
        p2, sp2 = neighbour(ia, 2, n, lo, hi)
        a2 = _load(w, base + m2 * stride, axis, sm2)
        a1 = _load(w, base + m1 * stride, axis, sm1)
        b0 = _load(w, c, axis, 1.0)
        c1 = _load(w, base + p1 * stride, axis, sp1)
        c2 = _load(w, base + p2 * stride, axis, sp2)
        half = 0.5 * lam
        _, right_m = faces(a2, a1, b0, half, g)
        left_0, right_0 = faces(a1, b0, c1, half, g)
        left_p, _ = faces(b0, c1, c2, half, g)
        fl = interface(right_m, left_0, g)
        fr = interface(right_0, left_p, g)
        q = _conserved(b0, g)
        new = _primitive((q[0] - lam * (fr[0] - fl[0]), q[1] - lam * (fr[1] - fl[1]), q[2] - lam * (fr[2] - fl[2]),
                          q[3] - lam * (fr[3] - fl[3]), q[4] - lam * (fr[4] - fl[4])), g)
        out[0, c] = new[0]
        out[1 + axis, c] = new[1]
        out[1 + (axis + 1) % 3, c] = new[2]
        out[1 + (axis + 2) % 3, c] = new[3]
        out[4, c] = new[4]
        return not (new[0] > 0.0 and new[4] > 0.0)

    return signal, sweep
