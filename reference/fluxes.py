"""Interface fluxes for the 1D Euler equations, as scalar numba functions.

Conserved variables U = (rho, rho v, E) with E = p / (gamma - 1) + rho v^2 / 2.
Each flux takes primitive left/right states and returns the three flux components.
"""
import math

import numba

from reference.riemann import sample_point


@numba.njit(cache=True)
def physical_flux(rho, v, p, g):
    energy = p / (g - 1.0) + 0.5 * rho * v * v
    return rho * v, rho * v * v + p, v * (energy + p)


@numba.njit  # not cached: numba's cache would keep riemann.py's code as it was (it checks this file only)
def exact_flux(rl, ul, pl, rr, ur, pr, g):
    """Godunov flux: the exact Riemann solution sampled on the interface (x / t = 0)."""
    rho, u, p = sample_point(0.0, rl, ul, pl, rr, ur, pr, g)
    if rho <= 0.0:
        return 0.0, 0.0, 0.0
    return physical_flux(rho, u, p, g)


@numba.njit(cache=True)
def hllc_flux(rl, ul, pl, rr, ur, pr, g):
    """HLLC flux (Toro 10.4) with Davis/Einfeldt-type direct wave-speed bounds."""
    al = math.sqrt(g * pl / rl)
    ar = math.sqrt(g * pr / rr)
    sl = min(ul - al, ur - ar)
    sr = max(ul + al, ur + ar)
    if sl >= 0.0:
        return physical_flux(rl, ul, pl, g)
    if sr <= 0.0:
        return physical_flux(rr, ur, pr, g)
    s_star = (pr - pl + rl * ul * (sl - ul) - rr * ur * (sr - ur)) / (rl * (sl - ul) - rr * (sr - ur))
    if s_star >= 0.0:
        rk, uk, pk, sk = rl, ul, pl, sl
    else:
        rk, uk, pk, sk = rr, ur, pr, sr
    f0, f1, f2 = physical_flux(rk, uk, pk, g)
    ek = pk / (g - 1.0) + 0.5 * rk * uk * uk
    c = rk * (sk - uk) / (sk - s_star)
    u0 = c
    u1 = c * s_star
    u2 = c * (ek / rk + (s_star - uk) * (s_star + pk / (rk * (sk - uk))))
    return f0 + sk * (u0 - rk), f1 + sk * (u1 - rk * uk), f2 + sk * (u2 - ek)


FLUXES = {"exact": exact_flux, "hllc": hllc_flux}
