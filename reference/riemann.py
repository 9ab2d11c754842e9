"""Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro, ch. 4).

The scalar cores (`star_pv`, `sample_point`) are numba-compiled so the finite-volume
solver can use them as an interface flux; `star_state` and `sample` are the Python API.
States are (rho, v, p). A zero density on either side is a vacuum initial state.
"""
from dataclasses import dataclass
import math

import numba
import numpy as np

_NEWTON_TOL = 1e-12
_NEWTON_MAX = 100


@numba.njit(cache=True)
def _pressure_function(p, rho_k, p_k, a_k, g):
    """f_K(p) and its derivative (Toro eqs. 4.6-4.7, 4.37)."""
    if p > p_k:
        big_a = 2.0 / ((g + 1.0) * rho_k)
        big_b = (g - 1.0) / (g + 1.0) * p_k
        q = math.sqrt(big_a / (p + big_b))
        return (p - p_k) * q, q * (1.0 - 0.5 * (p - p_k) / (big_b + p))
    pr = p / p_k
    f = 2.0 * a_k / (g - 1.0) * (pr ** ((g - 1.0) / (2.0 * g)) - 1.0)
    df = 1.0 / (rho_k * a_k) * pr ** (-(g + 1.0) / (2.0 * g))
    return f, df


@numba.njit(cache=True)
def _initial_guess(rl, ul, pl, al, rr, ur, pr, ar, g):
    """Adaptive guess (Toro 9.5.1): PVRS when the PVRS value lies between the data,
    two-rarefaction when it lies below both, two-shock otherwise."""
    p_pv = max(0.0, 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (al + ar))
    p_min = min(pl, pr)
    p_max = max(pl, pr)
    if p_max / p_min <= 2.0 and p_min <= p_pv <= p_max:
        return max(p_pv, 1e-14 * p_max)
    if p_pv < p_min:
        z = (g - 1.0) / (2.0 * g)
        num = al + ar - 0.5 * (g - 1.0) * (ur - ul)
        den = al / pl ** z + ar / pr ** z
        return max((num / den) ** (1.0 / z), 1e-14 * p_max)
    gl = math.sqrt(2.0 / ((g + 1.0) * rl) / (p_pv + (g - 1.0) / (g + 1.0) * pl))
    gr = math.sqrt(2.0 / ((g + 1.0) * rr) / (p_pv + (g - 1.0) / (g + 1.0) * pr))
    return max((gl * pl + gr * pr - (ur - ul)) / (gl + gr), 1e-14 * p_max)


@numba.njit(cache=True)
def star_pv(rl, ul, pl, rr, ur, pr, g):
    """Star pressure and velocity for non-vacuum data; (0, nan) when vacuum forms."""
    al = math.sqrt(g * pl / rl)
    ar = math.sqrt(g * pr / rr)
    if 2.0 * (al + ar) / (g - 1.0) <= ur - ul:
        return 0.0, math.nan
    p = _initial_guess(rl, ul, pl, al, rr, ur, pr, ar, g)
    for _ in range(_NEWTON_MAX):
        fl, dfl = _pressure_function(p, rl, pl, al, g)
        fr, dfr = _pressure_function(p, rr, pr, ar, g)
        p_new = p - (fl + fr + ur - ul) / (dfl + dfr)
        if p_new <= 0.0:
            p_new = 0.5 * p  # keep the iterate admissible; Newton recovers from below
        change = 2.0 * abs(p_new - p) / (p_new + p)
        p = p_new
        if change < _NEWTON_TOL:
            break
    fl, _ = _pressure_function(p, rl, pl, al, g)
    fr, _ = _pressure_function(p, rr, pr, ar, g)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


@numba.njit(cache=True)
def _star_density(p_star, rho_k, p_k, g):
    if p_star > p_k:
        ratio = p_star / p_k
        gm = (g - 1.0) / (g + 1.0)
        return rho_k * (ratio + gm) / (gm * ratio + 1.0)
    return rho_k * (p_star / p_k) ** (1.0 / g)


@numba.njit(cache=True)
def _sample_side(s, rk, uk, pk, p_star, u_star, g, sign):
    """Sample the left wave (sign = 1) or the right wave (sign = -1) at speed s.
    The right wave is the mirror image of a left wave, so one routine serves both."""
    s_m = sign * s
    u_m = sign * uk
    us_m = sign * u_star
    ak = math.sqrt(g * pk / rk)
    if p_star > pk:
        shock = u_m - ak * math.sqrt((g + 1.0) / (2.0 * g) * p_star / pk + (g - 1.0) / (2.0 * g))
        if s_m <= shock:
            return rk, uk, pk
        return _star_density(p_star, rk, pk, g), u_star, p_star
    head = u_m - ak
    if s_m <= head:
        return rk, uk, pk
    if p_star > 0.0:
        a_star = ak * (p_star / pk) ** ((g - 1.0) / (2.0 * g))
        tail = us_m - a_star
    else:
        tail = u_m + 2.0 * ak / (g - 1.0)
    if s_m >= tail:
        if p_star > 0.0:
            return _star_density(p_star, rk, pk, g), u_star, p_star
        return 0.0, math.nan, 0.0
    c = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * ak) * (u_m - s_m)
    rho = rk * c ** (2.0 / (g - 1.0))
    u = sign * 2.0 / (g + 1.0) * (ak + 0.5 * (g - 1.0) * u_m + s_m)
    return rho, u, pk * c ** (2.0 * g / (g - 1.0))


@numba.njit(cache=True)
def sample_point(s, rl, ul, pl, rr, ur, pr, g):
    """(rho, v, p) of the self-similar solution at speed s = (x - x0) / t.
    Vacuum points return rho = 0, p = 0 and v = nan."""
    if rl <= 0.0 and rr <= 0.0:
        return 0.0, math.nan, 0.0
    if rr <= 0.0:
        return _sample_side(s, rl, ul, pl, 0.0, 0.0, g, 1.0)
    if rl <= 0.0:
        return _sample_side(s, rr, ur, pr, 0.0, 0.0, g, -1.0)
    p_star, u_star = star_pv(rl, ul, pl, rr, ur, pr, g)
    if p_star == 0.0:  # vacuum generated between two rarefactions
        al = math.sqrt(g * pl / rl)
        ar = math.sqrt(g * pr / rr)
        if s <= ul + 2.0 * al / (g - 1.0):
            return _sample_side(s, rl, ul, pl, 0.0, 0.0, g, 1.0)
        if s >= ur - 2.0 * ar / (g - 1.0):
            return _sample_side(s, rr, ur, pr, 0.0, 0.0, g, -1.0)
        return 0.0, math.nan, 0.0
    if s <= u_star:
        return _sample_side(s, rl, ul, pl, p_star, u_star, g, 1.0)
    return _sample_side(s, rr, ur, pr, p_star, u_star, g, -1.0)


@numba.njit(cache=True)
def _sample_many(s, rl, ul, pl, rr, ur, pr, g):
    out = np.empty((3, s.size))
    for i in range(s.size):
        out[0, i], out[1, i], out[2, i] = sample_point(s[i], rl, ul, pl, rr, ur, pr, g)
    return out


@dataclass(frozen=True)
class StarState:
    """Star region of a Riemann problem. `vacuum` is True when no star region exists
    (vacuum initial state or vacuum generated); then p = 0, densities 0 and v = nan."""

    p: float
    v: float
    rho_left: float
    rho_right: float
    vacuum: bool = False


def _check_state(name, state, gamma):
    rho, _, p = (float(q) for q in state)
    if rho < 0.0 or p < 0.0 or (rho == 0.0) != (p == 0.0):
        raise ValueError(f"{name} state {tuple(state)}: need rho >= 0, p >= 0, and rho = 0 only with p = 0")
    if not gamma > 1.0:
        raise ValueError(f"gamma = {gamma}: must be > 1")
    return rho, float(state[1]), p


def star_state(left, right, gamma):
    """Star state of the Riemann problem with `left` and `right` = (rho, v, p)."""
    rl, ul, pl = _check_state("left", left, gamma)
    rr, ur, pr = _check_state("right", right, gamma)
    if rl == 0.0 or rr == 0.0:
        return StarState(0.0, math.nan, 0.0, 0.0, vacuum=True)
    p, u = star_pv(rl, ul, pl, rr, ur, pr, gamma)
    if p == 0.0:
        return StarState(0.0, math.nan, 0.0, 0.0, vacuum=True)
    return StarState(p, u, _star_density(p, rl, pl, gamma), _star_density(p, rr, pr, gamma))


def sample(x, t, left, right, gamma, x0=0.0):
    """Exact rho, v, p, e at positions x (any shape) and time t > 0.
    Returns a dict of arrays; vacuum points have rho = p = e = 0 and v = nan."""
    rl, ul, pl = _check_state("left", left, gamma)
    rr, ur, pr = _check_state("right", right, gamma)
    if not t > 0.0:
        raise ValueError(f"t = {t}: must be > 0")
    x = np.asarray(x, dtype=np.float64)
    s = ((x - x0) / t).ravel()
    rho, v, p = _sample_many(s, rl, ul, pl, rr, ur, pr, float(gamma))
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(rho > 0.0, p / ((gamma - 1.0) * rho), 0.0)
    return {k: q.reshape(x.shape) for k, q in (("rho", rho), ("v", v), ("p", p), ("e", e))}


def max_signal_speed(left, right, gamma):
    """Fastest wave-front speed |s| of the solution: the bound on how far information
    travels from x0, used to choose domains that the waves do not leave."""
    rl, ul, pl = _check_state("left", left, gamma)
    rr, ur, pr = _check_state("right", right, gamma)
    speeds = []
    for rho, u, p, sign in ((rl, ul, pl, -1.0), (rr, ur, pr, 1.0)):
        if rho > 0.0:
            a = math.sqrt(gamma * p / rho)
            speeds.append(abs(u + sign * a))
    star = star_state(left, right, gamma)
    if star.vacuum:  # the fronts bounding the vacuum move at v +- 2 a / (gamma - 1)
        for rho, u, p, sign in ((rl, ul, pl, 1.0), (rr, ur, pr, -1.0)):
            if rho > 0.0:
                speeds.append(abs(u + sign * 2.0 * math.sqrt(gamma * p / rho) / (gamma - 1.0)))
    else:
        for rho, p_k, sign in ((rl, pl, -1.0), (rr, pr, 1.0)):
            if star.p > p_k:  # a shock moves faster than the sound speed ahead of it
                a = math.sqrt(gamma * p_k / rho)
                u = ul if sign < 0 else ur
                m = math.sqrt((gamma + 1.0) / (2.0 * gamma) * star.p / p_k + (gamma - 1.0) / (2.0 * gamma))
                speeds.append(abs(u + sign * a * m))
    return max(speeds)
