"""The 1D shallow-water dam break: still water of depth h_l left of x0 and h_r >= 0 right
of it, released at t = 0. Exact: Ritter (1892) on a dry bed (h_r = 0): one rarefaction
from x0 - c_l t to the front at x0 + 2 c_l t, c = sqrt(g h); Stoker (1957) on a wet bed:
the rarefaction, a uniform middle state (h_m, u_m) and a bore (a shock) into the still
water. And a Godunov scheme with the HLL flux (Einfeldt's wave speeds), whose dry cells
stay at h = 0, with transmissive ends, or walls at both (a column released in a tank). The equations hold once the flow is long against its
depth: not in a column's first instants, where the water falls more than it spreads."""
import math

import numpy as np
from scipy.optimize import brentq

G = 9.81
DRY = 1e-12  # a depth below this is a dry cell: velocity 0


def middle_state(h_l, h_r, g=G):
    """(h_m, u_m, bore speed) of Stoker's wet-bed dam break: u_m = 2 (c_l - c_m) along the
    rarefaction's Riemann invariant, u_m = (h_m - h_r) sqrt(g (h_m + h_r) / (2 h_m h_r))
    across the bore, whose speed h_m u_m / (h_m - h_r) conserves the mass."""
    if not h_l > h_r > 0.0:
        raise ValueError(f"h_l = {h_l}, h_r = {h_r}: a wet-bed dam break needs h_l > h_r > 0")
    c_l = math.sqrt(g * h_l)

    def mismatch(h):
        return 2.0 * (c_l - math.sqrt(g * h)) - (h - h_r) * math.sqrt(g * (h + h_r) / (2.0 * h * h_r))

    h_m = brentq(mismatch, h_r, h_l, xtol=1e-15, rtol=1e-15)
    u_m = 2.0 * (c_l - math.sqrt(g * h_m))
    return h_m, u_m, h_m * u_m / (h_m - h_r)


def exact(x, t, h_l, h_r, x0=0.0, g=G):
    """(h, u) at positions x and time t > 0: Ritter where h_r = 0, else Stoker."""
    x = np.asarray(x, dtype=np.float64)
    c_l = math.sqrt(g * h_l)
    xi = (x - x0) / t
    fan_h = (2.0 * c_l - xi) ** 2 / (9.0 * g)
    fan_u = 2.0 / 3.0 * (c_l + xi)
    if h_r == 0.0:
        inside = (xi > -c_l) & (xi < 2.0 * c_l)
        h = np.where(xi <= -c_l, h_l, np.where(inside, fan_h, 0.0))
        u = np.where(inside, fan_u, 0.0)
        return h, u
    h_m, u_m, bore = middle_state(h_l, h_r, g)
    tail = u_m - math.sqrt(g * h_m)
    h = np.select([xi <= -c_l, xi < tail, xi < bore], [h_l, fan_h, h_m], h_r)
    u = np.select([xi <= -c_l, xi < tail, xi < bore], [0.0, fan_u, u_m], 0.0)
    return h, u


def _flux(h, q, g):
    u = np.where(h > DRY, q / np.maximum(h, DRY), 0.0)
    return np.array([q, q * u + 0.5 * g * h * h]), u


def godunov(h_l, h_r, cells, t_end, domain=(-1.0, 1.0), x0=0.0, cfl=0.9, g=G):
    """(cell centres, h, u) of the Godunov / HLL scheme at t_end, from the dam break at x0."""
    a, b = domain
    dx = (b - a) / cells
    x = a + (np.arange(cells) + 0.5) * dx
    h, q = _advance(np.where(x < x0, float(h_l), float(h_r)), np.zeros(cells), dx, t_end, False, cfl, g)
    return x, h, np.where(h > DRY, q / np.maximum(h, DRY), 0.0)


def column(height, width, length, cells, times, cfl=0.9, g=G):
    """A column of water `height` deep over [0, width] released in a tank [0, length]
    with walls at both ends: (cell centres, depths (len(times), cells)) of the Godunov /
    HLL scheme at each of the increasing `times`."""
    dx = length / cells
    x = (np.arange(cells) + 0.5) * dx
    h, q = np.where(x < width, float(height), 0.0), np.zeros(cells)
    depths, t = [], 0.0
    for target in times:
        h, q = _advance(h, q, dx, target - t, True, cfl, g)
        t = target
        depths.append(h.copy())
    return x, np.array(depths)


def _advance(h, q, dx, span, walls, cfl, g):
    """(h, q) advanced by `span`; ghost cells copy each end cell (transmissive ends), or
    with `walls` mirror it (its discharge reversed: reflecting ends)."""
    t = 0.0
    sign = -1.0 if walls else 1.0
    while t < span:
        hg, qg = np.concatenate([h[:1], h, h[-1:]]), np.concatenate([sign * q[:1], q, sign * q[-1:]])
        f, u = _flux(hg, qg, g)
        c = np.sqrt(g * hg)
        hl, hr, ul, ur, cl, cr = hg[:-1], hg[1:], u[:-1], u[1:], c[:-1], c[1:]
        # Einfeldt's speeds from the Roe average, with the dry side's own bound (2 c)
        root_l, root_r = np.sqrt(hl), np.sqrt(hr)
        wet = (hl > DRY) | (hr > DRY)
        u_roe = np.where(wet, (root_l * ul + root_r * ur) / np.maximum(root_l + root_r, DRY), 0.0)
        c_roe = np.sqrt(0.5 * g * (hl + hr))
        s_l = np.minimum(np.where(hl > DRY, ul - cl, ur - 2.0 * cr), u_roe - c_roe)
        s_r = np.maximum(np.where(hr > DRY, ur + cr, ul + 2.0 * cl), u_roe + c_roe)
        s_l, s_r = np.minimum(s_l, 0.0), np.maximum(s_r, 0.0)
        span_lr = np.where(s_r - s_l > 0.0, s_r - s_l, 1.0)
        face = (s_r * f[:, :-1] - s_l * f[:, 1:] + s_l * s_r * np.array([hr - hl, qg[1:] - qg[:-1]])) / span_lr
        fastest = float(np.max(np.abs(u) + c))
        dt = min(cfl * dx / fastest, span - t)
        h = h - dt / dx * (face[0, 1:] - face[0, :-1])
        q = q - dt / dx * (face[1, 1:] - face[1, :-1])
        h = np.maximum(h, 0.0)
        q = np.where(h > DRY, q, 0.0)
        t += dt
    return h, q
