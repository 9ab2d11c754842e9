"""A solid's formulas, particle by particle: the stiff equation of state, the deviatoric
stress rate with the Jaumann rotation (Gray, Monaghan & Swift 2001), von Mises' yield with
Johnson & Cook's strain hardening and (term johnson-cook) their strain-rate and thermal
factors, and Monaghan's (2000) artificial stress; plain numba functions, compiled for
both backends.

Tensors are 6-tuples of a symmetric 3 x 3 tensor's components (sph.state: XX, YY, ZZ, XY,
XZ, YZ); a velocity gradient is a 9-tuple, G[3 a + b] = dv_a / dx_b. In 1D and 2D the
axes a scene lacks have no gradient, and the stress is that of uniaxial or plane strain:
ZZ (and YY in 1D) still follow from the in-plane strain rate."""
import math

import numba

# Johnson & Cook's reference strain rate (1/s): the rate of the quasi-static tests that
# A, B and n come from
RATE0 = 1.0
# the fraction of plastic work that heats the solid (Taylor & Quinney 1934's ~0.9, the
# value adiabatic Johnson & Cook computations take)
TAYLOR_QUINNEY = 0.9


@numba.njit(inline="always")
def stiff(rho, rho0, c0, shear):
    """Pressure and signal speed of a solid: p = c0^2 (rho - rho0), the linear equation of
    state with bulk modulus K = rho0 c0^2, tension where rho < rho0; the speed is the
    longitudinal wave's, sqrt(c0^2 + 4 G / (3 rho)), the fastest an elastic solid carries
    (with shear = 0 the bulk sound speed)."""
    return c0 * c0 * (rho - rho0), math.sqrt(c0 * c0 + 4.0 * shear / (3.0 * rho))


@numba.njit(inline="always")
def strain_rate_deviator(g):
    """(xx, yy, zz, xy, xz, yz) of eps' = eps - tr(eps) I / 3, eps = (G + G^T) / 2."""
    gxx, gxy, gxz, gyx, gyy, gyz, gzx, gzy, gzz = g
    third = (gxx + gyy + gzz) / 3.0
    return gxx - third, gyy - third, gzz - third, 0.5 * (gxy + gyx), 0.5 * (gxz + gzx), 0.5 * (gyz + gzy)


@numba.njit(inline="always")
def stress_rate(g, s, shear):
    """dS/dt = 2 G (eps' ) + Omega S - S Omega: Hooke's law for the deviatoric strain rate
    eps' = eps - tr(eps) I / 3, eps = (G + G^T) / 2, and the Jaumann terms with the spin
    Omega = (G - G^T) / 2, which turn S with the material (a rigid rotation leaves its
    invariants alone)."""
    xx, yy, zz, xy, xz, yz = s
    gxx, gxy, gxz, gyx, gyy, gyz, gzx, gzy, gzz = g
    dxx, dyy, dzz, exy, exz, eyz = strain_rate_deviator(g)
    wxy, wxz, wyz = 0.5 * (gxy - gyx), 0.5 * (gxz - gzx), 0.5 * (gyz - gzy)  # Omega_ab; Omega_ba = -Omega_ab
    two_g = 2.0 * shear
    # (Omega S - S Omega)_ab, written out with Omega's antisymmetry
    rxx = 2.0 * (wxy * xy + wxz * xz)
    ryy = 2.0 * (-wxy * xy + wyz * yz)
    rzz = -2.0 * (wxz * xz + wyz * yz)
    rxy = wxy * (yy - xx) + wxz * yz + wyz * xz
    rxz = wxz * (zz - xx) + wxy * yz - wyz * xy
    ryz = wyz * (zz - yy) - wxy * xz - wxz * xy
    return (two_g * dxx + rxx, two_g * dyy + ryy, two_g * dzz + rzz,
            two_g * exy + rxy, two_g * exz + rxz, two_g * eyz + ryz)


@numba.njit(inline="always")
def von_mises(s):
    """The equivalent stress sqrt(3 J2), J2 = S : S / 2."""
    xx, yy, zz, xy, xz, yz = s
    return math.sqrt(1.5 * (xx * xx + yy * yy + zz * zz + 2.0 * (xy * xy + xz * xz + yz * yz)))


@numba.njit(inline="always")
def yield_stress(eps_p, y0, b, n):
    """Johnson & Cook's strain hardening, Y = A + B eps_p^n (A = y0; b = 0: perfectly
    plastic); their strain-rate and thermal factors are rate_and_heat_factor's."""
    if b == 0.0 or eps_p <= 0.0:
        return y0
    return y0 + b * eps_p ** n


@numba.njit(inline="always")
def rate_and_heat_factor(rate, t_star, c, m):
    """Johnson & Cook's (1983) factors on the yield stress, (1 + C ln(rate / RATE0)) (1 -
    T*^m): rate the equivalent strain rate (no hardening below RATE0, where the log would
    soften), T* = (T - T_room) / (T_melt - T_room) the homologous temperature, clamped to
    [0, 1] (a solid at its melting point holds no stress)."""
    factor = 1.0 + c * math.log(rate / RATE0) if rate > RATE0 else 1.0
    if t_star > 0.0:
        factor *= 1.0 - min(t_star, 1.0) ** m
    return factor


@numba.njit(inline="always")
def equivalent_rate(g):
    """The equivalent strain rate sqrt(2/3 eps' : eps') of a velocity gradient (9-tuple),
    eps' the deviator of its symmetric part: dv_x/dx = r alone gives 2 r / 3, simple shear
    at k gives k / sqrt(3)."""
    dxx, dyy, dzz, exy, exz, eyz = strain_rate_deviator(g)
    return math.sqrt(2.0 / 3.0 * (dxx * dxx + dyy * dyy + dzz * dzz + 2.0 * (exy * exy + exz * exz + eyz * eyz)))


@numba.njit(inline="always")
def plastic_heating(y, deps, rho, heat_capacity):
    """The temperature rise of a plastic strain increment deps at yield stress y: the
    TAYLOR_QUINNEY share of the work y deps per unit volume, adiabatic (a Taylor bar's
    40-80 us leave no time for conduction)."""
    return TAYLOR_QUINNEY * y * deps / (rho * heat_capacity)


@numba.njit(inline="always")
def radial_return(s, y, shear):
    """(factor, plastic strain increment): the stress S scaled by factor lies on or inside
    the yield surface sqrt(3 J2) = y (Wilkins' radial return), and the equivalent plastic
    strain the step added, (sqrt(3 J2) - y) / (3 G)."""
    q = von_mises(s)
    if q <= y:
        return 1.0, 0.0
    return y / q, (q - y) / (3.0 * shear)


@numba.njit(inline="always")
def artificial_stress(sxx, syy, sxy, rho, eps):
    """Monaghan's (2000) artificial stress for the in-plane total stress (sxx, syy, sxy;
    tension positive) of a particle of density rho: in the principal frame each tensile
    component s_k gets R_k = -eps s_k / rho^2 (compressive ones none), turned back.
    Returns (Rxx, Ryy, Rxy)."""
    mean = 0.5 * (sxx + syy)
    half = 0.5 * (sxx - syy)
    radius = math.sqrt(half * half + sxy * sxy)
    s1, s2 = mean + radius, mean - radius
    theta = 0.5 * math.atan2(sxy, half)  # the axis of s1
    c, sn = math.cos(theta), math.sin(theta)
    scale = -eps / (rho * rho)
    r1 = scale * s1 if s1 > 0.0 else 0.0
    r2 = scale * s2 if s2 > 0.0 else 0.0
    return r1 * c * c + r2 * sn * sn, r1 * sn * sn + r2 * c * c, (r1 - r2) * c * sn


@numba.njit(inline="always")
def symmetric_inverse(m, dim):
    """(inverse, det) of a symmetric tensor (6-tuple) over its first `dim` axes, the
    inverse's other components zero: a kernel-gradient correction's moment matrix."""
    xx, yy, zz, xy, xz, yz = m
    if dim == 1:
        return (1.0 / xx, 0.0, 0.0, 0.0, 0.0, 0.0), xx
    if dim == 2:
        det = xx * yy - xy * xy
        return (yy / det, xx / det, 0.0, -xy / det, 0.0, 0.0), det
    det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz)
    return ((yy * zz - yz * yz) / det, (xx * zz - xz * xz) / det, (xx * yy - xy * xy) / det,
            (xz * yz - xy * zz) / det, (xy * yz - xz * yy) / det, (xy * xz - xx * yz) / det), det


@numba.njit(inline="always")
def times_symmetric(g, m):
    """The 3 x 3 product g m of a full tensor (9-tuple, g[3 a + b]) and a symmetric one
    (6-tuple)."""
    xx, yy, zz, xy, xz, yz = m
    return (g[0] * xx + g[1] * xy + g[2] * xz, g[0] * xy + g[1] * yy + g[2] * yz,
            g[0] * xz + g[1] * yz + g[2] * zz, g[3] * xx + g[4] * xy + g[5] * xz,
            g[3] * xy + g[4] * yy + g[5] * yz, g[3] * xz + g[4] * yz + g[5] * zz,
            g[6] * xx + g[7] * xy + g[8] * xz, g[6] * xy + g[7] * yy + g[8] * yz,
            g[6] * xz + g[7] * yz + g[8] * zz)


@numba.njit(inline="always")
def saint_venant_kirchhoff(f, lam, mu):
    """(P, J): the first Piola-Kirchhoff stress P = F S (9-tuple) of a deformation
    gradient F (9-tuple; a 2D scene's F_zz = 1, plane strain) under Saint Venant-
    Kirchhoff's law, S = lam tr(E) I + 2 mu E with Green-Lagrange's E = (F^T F - I) / 2,
    and J = det F. The law holds for large rotations and small strains (a swinging plate's)."""
    f0, f1, f2, f3, f4, f5, f6, f7, f8 = f
    # C = F^T F, C_ab = sum_k F_ka F_kb
    cxx = f0 * f0 + f3 * f3 + f6 * f6
    cyy = f1 * f1 + f4 * f4 + f7 * f7
    czz = f2 * f2 + f5 * f5 + f8 * f8
    cxy = f0 * f1 + f3 * f4 + f6 * f7
    cxz = f0 * f2 + f3 * f5 + f6 * f8
    cyz = f1 * f2 + f4 * f5 + f7 * f8
    exx, eyy, ezz = 0.5 * (cxx - 1.0), 0.5 * (cyy - 1.0), 0.5 * (czz - 1.0)
    bulk = lam * (exx + eyy + ezz)
    s = (bulk + 2.0 * mu * exx, bulk + 2.0 * mu * eyy, bulk + 2.0 * mu * ezz, mu * cxy, mu * cxz, mu * cyz)
    det = f0 * (f4 * f8 - f5 * f7) - f1 * (f3 * f8 - f5 * f6) + f2 * (f3 * f7 - f4 * f6)
    return times_symmetric(f, s), det
