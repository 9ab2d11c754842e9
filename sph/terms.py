"""The terms of SPH as pair and particle formulas: the gas's and a liquid's equations of
state, artificial viscosity (Monaghan 1992) and conductivity, the signal speed; plain
numba functions, compiled for both backends."""
import math

import numba


@numba.njit(inline="always")
def pressure(rho, e, gamma):
    return (gamma - 1.0) * rho * e


@numba.njit(inline="always")
def sound_speed(rho, p, gamma):
    return math.sqrt(gamma * p / rho)


@numba.njit(inline="always")
def tait(rho, rho0, c0, gamma):
    """Pressure and sound speed of a weakly compressible liquid (Cole's form of Tait's
    equation): p = B ((rho / rho0)^gamma - 1), B = rho0 c0^2 / gamma, so that c = c0 at
    rho0 and c^2 = dp/drho = c0^2 (rho / rho0)^(gamma - 1)."""
    ratio = rho / rho0
    power = ratio ** (gamma - 1.0)
    return rho0 * c0 * c0 / gamma * (power * ratio - 1.0), c0 * math.sqrt(power)


@numba.njit(inline="always")
def monaghan_viscosity(vr, inv_d, inv_rho_ij, ci, cj, h, alpha, beta):
    """Pi_ij of Monaghan (1992): non-zero only for approaching pairs (v_ij . r_ij < 0);
    mu = h vr / d with d = r^2 + eps h^2, which keeps mu finite at small separation (the
    pair loop brings 1 / d and 1 / rho_ij from the reciprocal it takes for the pair)."""
    if vr >= 0.0:
        return 0.0
    mu = h * vr * inv_d
    return (beta * mu - alpha * 0.5 * (ci + cj)) * mu * inv_rho_ij


@numba.njit(inline="always")
def no_viscosity(vr, inv_d, inv_rho_ij, ci, cj, h, alpha, beta):
    return 0.0


@numba.njit(inline="always")
def signal_velocity(ci, cj, w):
    """Monaghan (1997): c_i + c_j - 3 w_ij, with w_ij = v_ij . r_ij / |r_ij| (negative
    for an approaching pair)."""
    return ci + cj - 3.0 * min(w, 0.0)


@numba.njit(inline="always")
def price_conductivity(ei, ej, pi, pj, inv_rho_ij, alpha_u):
    """Price (2008) artificial conductivity: the pair's factor in
    de_i/dt += m_j * factor * dW/dr, that is alpha_u v_sig (e_i - e_j) / rho_ij with the
    signal speed sqrt(|p_i - p_j| / rho_ij), which vanishes where pressure is uniform
    (a contact in equilibrium keeps its jump in e only as long as p jumps with it);
    rho_ij = (rho_i + rho_j) / 2."""
    return alpha_u * math.sqrt(abs(pi - pj) * inv_rho_ij) * (ei - ej) * inv_rho_ij
