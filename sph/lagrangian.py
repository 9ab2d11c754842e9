"""Total-Lagrangian SPH for an elastic solid (term total-lagrangian; Bonet & Lok 1999,
Vidal, Bonet & Huerta 2007): every sum runs over the pairs and kernel gradients of the
particles' reference positions s.ref, so that a bending solid keeps its neighbours and
a correction computed on the undeformed lattice.

The density pass takes each particle's deformation gradient F_i = A_i M_i^-1 from
A_i = sum_j V_j (x_i - x_j) (x) grad_i W_ij and the moment matrix M_i = sum_j V_j
(X_i - X_j) (x) grad_i W_ij (V_j = m_j / rho0, grad_i W_ij = f_ij (X_i - X_j)), which is
exact for a linear displacement at every particle, a free surface's included. From F
come Saint Venant-Kirchhoff's first Piola-Kirchhoff stress P_i (sph.strength) and the
tensor s.Q_i = P_i M_i^-1 the forces take: a_i = -(1 / rho0) sum_j V_j f_ij (Q_i + Q_j)
(X_i - X_j), the variation of the discrete strain energy, so that momentum and energy
are conserved pair by pair (Q_i + Q_j is the pair's, antisymmetric in the gradient).
There is no artificial viscosity, stress or hourglass control: with F exact for linear
fields the lattice has no zero-energy mode a plate's swing excites.

With quadratic-fit (2D) the pair weights are instead those of a kernel-weighted
least-squares fit of the displacement on X_j - X_i and its quadratic monomials
p_ij = (e_x, e_y, e_x^2, e_x e_y, e_y^2), e = (X_j - X_i) / h: F_i = sum_j V_j W_ij
(x_j - x_i) (x) B_i p_ij, exact for quadratic fields (a bending's), B_i the first two rows
of the fit's inverse moment matrix M_i^-1 over h, M_i = sum_j V_j W_ij p_ij p_ij^T, fixed
by the reference lattice and computed once on the host (`fit_rows`). s.Q then holds
C_i = P_i B_i (2 x 5) and a_i = (1 / rho0) sum_j V_j W_ij (C_i p_ij - C_j p_ji), again the
strain energy's variation."""
import math

import numba

import numpy as np

from sph import strength
from sph.kernels import SUPPORT, make_kernel
from sph.pairs import C0, RHO0, SHEAR

# the quadratic fit's monomials in 2D, and s.Q's and s.fit's rows with it (2 x 5)
MONOMIALS = 5
FIT_ROWS = 2 * MONOMIALS


def stress_rows(dim, quadratic):
    """Rows of s.Q: P M^-1 (dim x dim), or with the quadratic fit P B (2 x 5)."""
    return FIT_ROWS if quadratic else dim * dim


def make_total_lagrangian(dim, kernel, search, quadratic=False):
    """strain_sums(i, s) -> (A, M), force_sums(i, lane, lanes, s) -> (a0, a1, a2), and
    strain_store(i, A, M, s), which sets s.Q, s.rho and s.p of particle i."""
    if quadratic:
        return make_quadratic(kernel, search)
    _, dwdr = make_kernel(kernel, dim)
    levels, level_of, segments, search_from, segment = (search.levels, search.level_of, search.segments,
                                                        search.search_from, search.segment)

    def make_sums(forces):
        """The pair loop over i's reference neighbours; with `forces` the accelerations,
        else the strain's sums (a team of `lanes` threads: every lanes-th candidate)."""
        @numba.njit(inline="always")
        def sums(i, lane, lanes, s):
            m, h, ref, pos = s.m, s.h, s.ref, s.pos
            inv_rho0 = 1.0 / s.par[RHO0]
            hi = h[i]
            a00, a01, a02, a10, a11, a12, a20, a21, a22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
            mxx, myy, mzz, mxy, mxz, myz = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
            q00, q01, q02, q10, q11, q12, q20, q21, q22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
            if forces:
                q00 = s.Q[0, i]
                if dim > 1:
                    q01, q10, q11 = s.Q[1, i], s.Q[dim, i], s.Q[dim + 1, i]
                if dim > 2:
                    q02, q12, q20, q21, q22 = s.Q[2, i], s.Q[5, i], s.Q[6, i], s.Q[7, i], s.Q[8, i]
            ac0, ac1, ac2 = 0.0, 0.0, 0.0
            seen = 0
            li = level_of(i, s)
            for level in range(levels(s)):
                at = search_from(i, li, level, s)
                for o in range(segments(i, li, level, s)):
                    start, count = segment(at, level, o, s)
                    j = start + (lane - seen) % lanes
                    seen += count
                    while j < start + count:
                        u = numba.uint64(j)
                        j += lanes
                        if u == numba.uint64(i):
                            continue
                        d0 = ref[0, i] - ref[0, u]
                        d1 = ref[1, i] - ref[1, u] if dim > 1 else 0.0
                        d2 = ref[2, i] - ref[2, u] if dim > 2 else 0.0
                        r2 = d0 * d0 + d1 * d1 + d2 * d2
                        hij = 0.5 * (hi + h[u])
                        if r2 >= (SUPPORT * hij) ** 2 or r2 == 0.0:
                            continue
                        r = abs(d0) if dim == 1 else math.sqrt(r2)
                        f = m[u] * inv_rho0 * dwdr(r, 1.0 / hij) / r  # V_j grad_i W_ij = f (X_i - X_j)
                        if forces:
                            f *= inv_rho0
                            if dim == 1:
                                ac0 -= f * (q00 + s.Q[0, u]) * d0
                            elif dim == 2:
                                ac0 -= f * ((q00 + s.Q[0, u]) * d0 + (q01 + s.Q[1, u]) * d1)
                                ac1 -= f * ((q10 + s.Q[2, u]) * d0 + (q11 + s.Q[3, u]) * d1)
                            else:
                                ac0 -= f * ((q00 + s.Q[0, u]) * d0 + (q01 + s.Q[1, u]) * d1 + (q02 + s.Q[2, u]) * d2)
                                ac1 -= f * ((q10 + s.Q[3, u]) * d0 + (q11 + s.Q[4, u]) * d1 + (q12 + s.Q[5, u]) * d2)
                                ac2 -= f * ((q20 + s.Q[6, u]) * d0 + (q21 + s.Q[7, u]) * d1 + (q22 + s.Q[8, u]) * d2)
                        else:
                            x0 = f * (pos[0, i] - pos[0, u])
                            x1 = f * (pos[1, i] - pos[1, u]) if dim > 1 else 0.0
                            x2 = f * (pos[2, i] - pos[2, u]) if dim > 2 else 0.0
                            a00 += x0 * d0
                            mxx += f * d0 * d0
                            if dim > 1:
                                a01 += x0 * d1
                                a10 += x1 * d0
                                a11 += x1 * d1
                                myy += f * d1 * d1
                                mxy += f * d0 * d1
                            if dim > 2:
                                a02 += x0 * d2
                                a12 += x1 * d2
                                a20 += x2 * d0
                                a21 += x2 * d1
                                a22 += x2 * d2
                                mzz += f * d2 * d2
                                mxz += f * d0 * d2
                                myz += f * d1 * d2
            if forces:
                return ac0, ac1, ac2
            return (a00, a01, a02, a10, a11, a12, a20, a21, a22), (mxx, myy, mzz, mxy, mxz, myz)

        return sums

    strain_pairs, force_sums = make_sums(False), make_sums(True)

    @numba.njit(inline="always")
    def strain_sums(i, s):
        return strain_pairs(i, 0, 1, s)

    @numba.njit(inline="always")
    def strain_store(i, a, moment, s):
        """F = A M^-1 (the axes a scene lacks unstretched), Saint Venant-Kirchhoff's P with
        the 3D Lame constants (plane strain in 2D), Q = P M^-1, rho = rho0 / det F, and
        the mean stress's pressure, -tr(P F^T) / (3 det F)."""
        lam, shear = lame(s.par)
        inverse, _ = strength.symmetric_inverse(moment, dim)
        f = strength.times_symmetric(a, inverse)
        f = (f[0], f[1], f[2], f[3], f[4] if dim > 1 else 1.0, f[5], f[6], f[7], f[8] if dim > 2 else 1.0)
        pk, det = strength.saint_venant_kirchhoff(f, lam, shear)
        q = strength.times_symmetric(pk, inverse)
        for row in range(dim):
            for col in range(dim):
                s.Q[row * dim + col, i] = q[3 * row + col]
        density_and_pressure(i, pk, f, det, s)

    return strain_sums, force_sums, strain_store


@numba.njit(inline="always")
def density_and_pressure(i, pk, f, det, s):
    """rho = rho0 / det F and the mean stress's pressure, -tr(P F^T) / (3 det F)."""
    s.rho[i] = s.par[RHO0] / det
    work = 0.0
    for k in range(9):
        work += pk[k] * f[k]
    s.p[i] = -work / (3.0 * det)


@numba.njit(inline="always")
def lame(par):
    """Lame's lambda and G of a solid with bulk modulus rho0 c0^2 and shear modulus G."""
    shear = par[SHEAR]
    return par[RHO0] * par[C0] * par[C0] - 2.0 * shear / 3.0, shear


def make_quadratic(kernel, search):
    """make_total_lagrangian's functions with the quadratic fit (2D)."""
    w, _ = make_kernel(kernel, 2)
    levels, level_of, segments, search_from, segment = (search.levels, search.level_of, search.segments,
                                                        search.search_from, search.segment)

    def make_sums(forces):
        @numba.njit(inline="always")
        def sums(i, lane, lanes, s):
            m, h, ref, pos, q = s.m, s.h, s.ref, s.pos, s.Q
            inv_rho0 = 1.0 / s.par[RHO0]
            hi = h[i]
            # forces: C_i's rows; the strain: sum_j V_j W_ij (x_j - x_i) p_ij, a row a component
            c00, c01, c02, c03, c04 = (q[0, i], q[1, i], q[2, i], q[3, i], q[4, i]) if forces else (0.0,) * 5
            c10, c11, c12, c13, c14 = (q[5, i], q[6, i], q[7, i], q[8, i], q[9, i]) if forces else (0.0,) * 5
            a00, a01, a02, a03, a04 = 0.0, 0.0, 0.0, 0.0, 0.0
            a10, a11, a12, a13, a14 = 0.0, 0.0, 0.0, 0.0, 0.0
            ac0, ac1 = 0.0, 0.0
            seen = 0
            li = level_of(i, s)
            for level in range(levels(s)):
                at = search_from(i, li, level, s)
                for o in range(segments(i, li, level, s)):
                    start, count = segment(at, level, o, s)
                    j = start + (lane - seen) % lanes
                    seen += count
                    while j < start + count:
                        u = numba.uint64(j)
                        j += lanes
                        if u == numba.uint64(i):
                            continue
                        d0, d1 = ref[0, u] - ref[0, i], ref[1, u] - ref[1, i]  # X_j - X_i
                        r2 = d0 * d0 + d1 * d1
                        hij = 0.5 * (hi + h[u])
                        if r2 >= (SUPPORT * hij) ** 2 or r2 == 0.0:
                            continue
                        x = 1.0 / hij
                        vw = m[u] * inv_rho0 * w(math.sqrt(r2), x)
                        e0, e1 = d0 * x, d1 * x
                        quad0, quad1, quad2 = e0 * e0, e0 * e1, e1 * e1
                        if forces:
                            # C_i p_ij - C_j p_ji: the linear monomials change sign, the quadratic ones not
                            ac0 += vw * ((c00 + q[0, u]) * e0 + (c01 + q[1, u]) * e1 + (c02 - q[2, u]) * quad0
                                         + (c03 - q[3, u]) * quad1 + (c04 - q[4, u]) * quad2)
                            ac1 += vw * ((c10 + q[5, u]) * e0 + (c11 + q[6, u]) * e1 + (c12 - q[7, u]) * quad0
                                         + (c13 - q[8, u]) * quad1 + (c14 - q[9, u]) * quad2)
                        else:
                            x0, x1 = vw * (pos[0, u] - pos[0, i]), vw * (pos[1, u] - pos[1, i])
                            a00 += x0 * e0
                            a01 += x0 * e1
                            a02 += x0 * quad0
                            a03 += x0 * quad1
                            a04 += x0 * quad2
                            a10 += x1 * e0
                            a11 += x1 * e1
                            a12 += x1 * quad0
                            a13 += x1 * quad1
                            a14 += x1 * quad2
            if forces:
                return ac0 * inv_rho0, ac1 * inv_rho0, 0.0
            return (a00, a01, a02, a03, a04), (a10, a11, a12, a13, a14)

        return sums

    strain_pairs, force_sums = make_sums(False), make_sums(True)

    @numba.njit(inline="always")
    def strain_sums(i, s):
        return strain_pairs(i, 0, 1, s)

    @numba.njit(inline="always")
    def strain_store(i, a0, a1, s):
        """F = A B^T from the rows A of the sums and B = s.fit's, Saint Venant-Kirchhoff's
        P (plane strain), C = P B into s.Q, and rho and p."""
        b = s.fit
        f00 = a0[0] * b[0, i] + a0[1] * b[1, i] + a0[2] * b[2, i] + a0[3] * b[3, i] + a0[4] * b[4, i]
        f01 = a0[0] * b[5, i] + a0[1] * b[6, i] + a0[2] * b[7, i] + a0[3] * b[8, i] + a0[4] * b[9, i]
        f10 = a1[0] * b[0, i] + a1[1] * b[1, i] + a1[2] * b[2, i] + a1[3] * b[3, i] + a1[4] * b[4, i]
        f11 = a1[0] * b[5, i] + a1[1] * b[6, i] + a1[2] * b[7, i] + a1[3] * b[8, i] + a1[4] * b[9, i]
        f = (f00, f01, 0.0, f10, f11, 0.0, 0.0, 0.0, 1.0)
        lam, shear = lame(s.par)
        pk, det = strength.saint_venant_kirchhoff(f, lam, shear)
        for k in range(MONOMIALS):
            s.Q[k, i] = pk[0] * b[k, i] + pk[1] * b[MONOMIALS + k, i]
            s.Q[MONOMIALS + k, i] = pk[3] * b[k, i] + pk[4] * b[MONOMIALS + k, i]
        density_and_pressure(i, pk, f, det, s)

    return strain_sums, force_sums, strain_store


def fit_rows(pos, h, m, rho0, kernel):
    """B_i for every particle (FIT_ROWS x N, row-major 2 x 5): the first two rows of the
    inverse of M_i = sum_j V_j W_ij p_ij p_ij^T over h_ij, the reference lattice's, with the
    pairs and lengths the device's sums take (h_ij = (h_i + h_j) / 2, r < 2 h_ij)."""
    from scipy.spatial import cKDTree
    w, _ = make_kernel(kernel, 2)
    weight = np.vectorize(lambda r, x: w(r, x))
    pairs = cKDTree(pos.T).query_pairs(SUPPORT * float(np.max(h)), output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    d = pos[:, j] - pos[:, i]
    r = np.sqrt((d * d).sum(0))
    hij = 0.5 * (h[i] + h[j])
    near = r < SUPPORT * hij
    i, j, d, r, hij = i[near], j[near], d[:, near], r[near], hij[near]
    e = d / hij
    basis = np.array([e[0], e[1], e[0] ** 2, e[0] * e[1], e[1] ** 2])
    vw = m[j] / rho0 * weight(r, 1.0 / hij)
    moment = np.zeros((pos.shape[1], MONOMIALS, MONOMIALS))
    np.add.at(moment, i, vw[:, None, None] * np.einsum("ap,bp->pab", basis, basis))
    condition = np.linalg.cond(moment)
    if np.any(~(condition < 1e12)):
        k = int(np.argmax(~(condition < 1e12)))
        raise ValueError(f"quadratic-fit: particle {k} at {pos[:, k].tolist()} has too few neighbours for the "
                         "fit's five unknowns (a larger h, or a lattice without lone corners)")
    inverse = np.linalg.inv(moment)[:, :2, :] / h[:, None, None]
    return np.ascontiguousarray(inverse.reshape(-1, FIT_ROWS).T)
