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
fields the lattice has no zero-energy mode a plate's swing excites."""
import math

import numba

from sph import strength
from sph.kernels import SUPPORT, make_kernel
from sph.pairs import C0, RHO0, SHEAR


def make_total_lagrangian(dim, kernel, search):
    """strain_sums(i, s) -> (A, M), force_sums(i, lane, lanes, s) -> (a0, a1, a2), and
    strain_store(i, A, M, s), which sets s.Q, s.rho and s.p of particle i."""
    _, dwdr = make_kernel(kernel, dim)
    levels, level_of, segments, segment = search.levels, search.level_of, search.segments, search.segment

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
                for o in range(segments(i, li, level, s)):
                    start, count = segment(i, li, level, o, s)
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
        par = s.par
        shear = par[SHEAR]
        lam = par[RHO0] * par[C0] * par[C0] - 2.0 * shear / 3.0
        inverse, _ = strength.symmetric_inverse(moment, dim)
        f = strength.times_symmetric(a, inverse)
        f = (f[0], f[1], f[2], f[3], f[4] if dim > 1 else 1.0, f[5], f[6], f[7], f[8] if dim > 2 else 1.0)
        pk, det = strength.saint_venant_kirchhoff(f, lam, shear)
        q = strength.times_symmetric(pk, inverse)
        for row in range(dim):
            for col in range(dim):
                s.Q[row * dim + col, i] = q[3 * row + col]
        s.rho[i] = par[RHO0] / det
        work = 0.0
        for k in range(9):
            work += pk[k] * f[k]
        s.p[i] = -work / (3.0 * det)

    return strain_sums, force_sums, strain_store
