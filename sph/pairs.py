"""The pair loops: one particle's sums over its neighbours (wall images included) for the
density pass and for the forces, with the terms a scene asked for.

Both loops visit the candidates of sph.neighbours in a fixed order, every lanes-th one
from number `lane` on: a team of threads shares one particle's candidates (lanes = 1:
all of them, in order), and the team's partial sums combine in a fixed tree, so a result
never depends on scheduling.

With fixed h and summation density a particle's neighbours in the density pass are
those of the forces (the same pair length at the same positions), so a thread that has
a particle to itself (lanes = 1) lists them as it goes, in the order it visits them, in
the particle's column of `s.nbr` (row 0 the count, then each neighbour as j * mirrors +
its image's mirror code), and the forces pass reads that list instead of the cells: in
3D some 80 pairs where the cells hold some 300 candidates. The same pairs in the same
order give the same sums bit for bit; a particle with more neighbours than the list
holds (a shock's compressed shell at fixed h) visits the cells as before."""
import math

import numba

from sph import strength
from sph import terms as T
from sph.kernels import SUPPORT, make_kernel
from sph.state import XX, XY, XZ, YY, YZ, ZZ

# par slots: the scene's parameters of the same names, read at run time
PAR = ("gamma", "alpha", "beta", "eps", "cfl", "cfl_force", "alpha_u", "delta", "alpha_min", "switch_sigma",
       "eta", "rho0", "c0", "g", "shear", "yield_stress", "jc_b", "jc_n", "stress_eps", "stress_n", "dp",
       "jc_c", "jc_m", "t_melt", "t_room", "heat_capacity")
(GAMMA, ALPHA, BETA, EPS, CFL, CFL_FORCE, ALPHA_U, DELTA, ALPHA_MIN, SWITCH_SIGMA, ETA, RHO0, C0, G, SHEAR,
 YIELD, JC_B, JC_N, STRESS_EPS, STRESS_N, DP, JC_C, JC_M, T_MELT, T_ROOM, HEAT_CAPACITY) = range(len(PAR))


def make_eos(terms):
    """eos(rho, e, par) -> (p, c): a solid's (stiff-eos), Tait's liquid (tait-eos; with
    no-tension its pressure floored at zero) or the gamma-law gas."""
    if "stiff-eos" in terms and "elastic" in terms:
        @numba.njit(inline="always")
        def eos(rho, e, par):
            return strength.stiff(rho, par[RHO0], par[C0], par[SHEAR])
    elif "stiff-eos" in terms:  # no shear stiffness: the bulk sound speed
        @numba.njit(inline="always")
        def eos(rho, e, par):
            return strength.stiff(rho, par[RHO0], par[C0], 0.0)
    elif "tait-eos" in terms and "no-tension" in terms:
        @numba.njit(inline="always")
        def eos(rho, e, par):
            p, c = T.tait(rho, par[RHO0], par[C0], par[GAMMA])
            return max(p, 0.0), c
    elif "tait-eos" in terms:
        @numba.njit(inline="always")
        def eos(rho, e, par):
            return T.tait(rho, par[RHO0], par[C0], par[GAMMA])
    else:
        @numba.njit(inline="always")
        def eos(rho, e, par):
            p = T.pressure(rho, e, par[GAMMA])
            return p, T.sound_speed(rho, p, par[GAMMA])
    return eos


# rows of s.nbr by dimension (the count, then the list): some twice a uniform lattice's
# neighbours at h = 1.3 dp, 21 in 2D and 74 in 3D; in 1D a particle's cells hold
# little more than its neighbours and it keeps none
LIST_ROWS = {1: 0, 2: 1 + 48, 3: 1 + 160}


def lists_pairs(terms):
    """Whether the density pass can list the forces' pairs: fixed h (adaptive h solves
    h_i in the pass, and the forces reach max(h_i, h_j)) and summation density (with the
    continuity equation the pass does not run; a total-Lagrangian one takes other sums)."""
    return "adaptive-h" not in terms and "summation-density" in terms


@numba.njit(inline="always")
def solve_moment(m, b, dim):
    """x with M x = b for the symmetric moment matrix M (xx, yy, zz, xy, xz, yz), by
    Cramer's rule; zero where M is singular to round-off (neighbours that do not span
    the dimension: a particle alone, or its neighbours in a line)."""
    mxx, myy, mzz, mxy, mxz, myz = m
    b0, b1, b2 = b
    if dim == 1:
        return (b0 / mxx if mxx > 0.0 else 0.0), 0.0, 0.0
    if dim == 2:
        det = mxx * myy - mxy * mxy
        if not abs(det) > 1e-12 * (mxx + myy) ** 2:
            return 0.0, 0.0, 0.0
        return (myy * b0 - mxy * b1) / det, (mxx * b1 - mxy * b0) / det, 0.0
    c00 = myy * mzz - myz * myz
    c01 = mxz * myz - mxy * mzz
    c02 = mxy * myz - mxz * myy
    det = mxx * c00 + mxy * c01 + mxz * c02
    if not abs(det) > 1e-12 * (mxx + myy + mzz) ** 3:
        return 0.0, 0.0, 0.0
    c11 = mxx * mzz - mxz * mxz
    c12 = mxy * mxz - mxx * myz
    c22 = mxx * myy - mxy * mxy
    return ((c00 * b0 + c01 * b1 + c02 * b2) / det, (c01 * b0 + c11 * b1 + c12 * b2) / det,
            (c02 * b0 + c12 * b1 + c22 * b2) / det)


def make_pairs(dim, kernel, terms, search, boundary):
    """density_sums(i, hi, lane, lanes, s), gradient_sums(i, s) and force_sums(i, lane,
    lanes, s)."""
    w, dwdr = make_kernel(kernel, dim)
    conductivity = "artificial-conductivity" in terms
    diffusion = "density-diffusion" in terms
    renormalised = "renormalised-diffusion" in terms
    switch = "viscosity-switch" in terms
    divergence = "continuity-density" in terms or switch
    adaptive = "adaptive-h" in terms
    pressure_energy = "pressure-energy" in terms
    liquid = "tait-eos" in terms
    # a liquid under gravity: wall images and density diffusion see the hydrostatic state
    hydrostatic = liquid and "gravity" in terms
    elastic = "elastic" in terms
    art = "artificial-stress" in terms
    corrected = "kernel-correction" in terms
    top = dim - 1
    viscous = "monaghan-viscosity" in terms
    visc = T.monaghan_viscosity if viscous else T.no_viscosity
    levels, level_of, segments, search_from, segment = (search.levels, search.level_of, search.segments,
                                                        search.search_from, search.segment)
    images, image_kind, origin, separation, image_vel, flip = (
        boundary.images, boundary.image_kind, boundary.origin, boundary.separation, boundary.image_vel,
        boundary.image_flip)
    listable = lists_pairs(terms)
    mirrors = boundary.mirrors

    @numba.njit(inline="always")
    def density_sums(i, hi, lane, lanes, s):
        """sum_j m_j W(r_ij, l) over the neighbours, with l the pair length (h_i + h_j) / 2
        for fixed h, and particle i's own trial length hi for adaptive h, where
        sum_j m_j dW/dh comes too (0 otherwise); with pressure-energy, sum_j m_j e_j W and
        (adaptive h) sum_j m_j e_j dW/dh too (0 otherwise)."""
        m, h, e = s.m, s.h, s.e
        rs = 0.0
        drs = 0.0
        ys = 0.0
        dys = 0.0
        xi = 1.0 / hi
        listing = listable and lanes == 1 and s.nbr.shape[0] > 1
        listed = 0
        seen = 0
        li = level_of(i, s)
        xi_box = origin(i, s)
        for img in range(images(i, s)):
            mirror = image_kind(i, s, img)
            for level in range(levels(s)):
                at = search_from(i, li, level, s)
                for o in range(segments(i, li, level, s)):
                    start, count = segment(at, level, o, s)
                    j = start + (lane - seen) % lanes
                    seen += count
                    # not range(): with a run-time step it keeps a signed trip count beside j
                    while j < start + count:
                        u = numba.uint64(j)  # numba fixes up negative indices at every access with a signed one
                        j += lanes
                        r0, r1, r2 = separation(xi_box, u, s, mirror)
                        d2 = r0 * r0 + r1 * r1 + r2 * r2
                        hu = h[u]  # read once: the list's store below would have it read again
                        length = hi if adaptive else 0.5 * (hi + hu)
                        if d2 < (SUPPORT * length) ** 2:
                            if listing:
                                listed += 1
                                if listed < s.nbr.shape[0]:
                                    s.nbr[listed, i] = u * numba.uint64(mirrors) + numba.uint64(mirror)
                            r = abs(r0) if dim == 1 else math.sqrt(d2)  # equal in IEEE arithmetic
                            x = xi if adaptive else 1.0 / length
                            wij = w(r, x)
                            rs += m[u] * wij
                            if pressure_energy:
                                ys += m[u] * e[u] * wij
                            if adaptive:
                                dwdh = -(dim * wij + r * dwdr(r, x)) * x
                                drs += m[u] * dwdh
                                if pressure_energy:
                                    dys += m[u] * e[u] * dwdh
        if listing:
            s.nbr[0, i] = listed
        return rs, drs, ys, dys

    @numba.njit(inline="always")
    def image_state(u, rz, s, i):
        """Density, pressure and sound speed of a wall image of liquid particle u whose
        height is particle i's less rz: u's state carried hydrostatically there, the
        density by rho_u g dz / c_u^2 and the pressure by the pair's mean density times
        g dz, the rule density diffusion takes as hydrostatic, so that walls hold a liquid
        at rest under gravity (a plain mirror gives the image u's own pressure, and the
        liquid settles into the floor until compression makes up the missing weight)."""
        gdz = s.par[G] * (s.pos[top, u] - s.pos[top, i] + rz)
        rho = s.rho[u] * (1.0 + gdz / (s.c[u] * s.c[u]))
        return rho, s.p[u] + 0.5 * (s.rho[u] + rho) * gdz, s.c[u]

    @numba.njit(inline="always")
    def gradient_sums(i, s):
        """Particle i's renormalised density gradient (Antuono et al. 2010), the
        renormalised-diffusion term's: L_i sum_j (rho_j - rho_i) grad_i W_ij V_j with L_i
        the inverse of sum_j (x_j - x_i) x grad_i W_ij V_j, exact for a linear density
        field wherever i's neighbours span the dimension (at a free surface too, where the
        plain sum is short by the missing half of the kernel). Wall images take their
        hydrostatic density, as in the forces."""
        m, h, rho = s.m, s.h, s.rho
        rhoi, hi = rho[i], h[i]
        b0, b1, b2 = 0.0, 0.0, 0.0
        mxx, myy, mzz, mxy, mxz, myz = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        li = level_of(i, s)
        xi_box = origin(i, s)
        for img in range(images(i, s)):
            mirror = image_kind(i, s, img)
            for level in range(levels(s)):
                at = search_from(i, li, level, s)
                for o in range(segments(i, li, level, s)):
                    start, count = segment(at, level, o, s)
                    for j in range(start, start + count):
                        u = numba.uint64(j)
                        r0, r1, r2 = separation(xi_box, u, s, mirror)
                        d2 = r0 * r0 + r1 * r1 + r2 * r2
                        hij = 0.5 * (hi + h[u])
                        if d2 >= (SUPPORT * hij) ** 2 or d2 == 0.0:
                            continue
                        r = abs(r0) if dim == 1 else math.sqrt(d2)
                        if hydrostatic and mirror != 0:
                            rhoj = image_state(u, r1 if dim == 2 else r2, s, i)[0]
                        else:
                            rhoj = rho[u]
                        vf = m[u] / rhoj * dwdr(r, 1.0 / hij) / r  # V_j grad_i W = vf (x_i - x_j)
                        jump = (rhoj - rhoi) * vf
                        b0 += jump * r0
                        b1 += jump * r1
                        b2 += jump * r2
                        mxx -= vf * r0 * r0
                        myy -= vf * r1 * r1
                        mzz -= vf * r2 * r2
                        mxy -= vf * r0 * r1
                        mxz -= vf * r0 * r2
                        myz -= vf * r1 * r2
        return solve_moment((mxx, myy, mzz, mxy, mxz, myz), (b0, b1, b2), dim)

    @numba.njit(inline="always")
    def force_sums(i, lane, lanes, s):
        """Particle i's pair sums for the forces: acceleration, de/dt, the diffusion part
        of drho/dt, sum m_j v_ij . grad W_ij, the largest signal speed, and for a solid
        the sums sum_j w_j (v_i - v_j)_a dW_ij/dx_b (index 3 a + b) of its velocity
        gradient, w_j = m_j, and with kernel-correction w_j = V_j = m_j / rho_j and the
        moment matrix's sum_j V_j (x_i - x_j)_a dW_ij/dx_b (a tensor; zeros otherwise)."""
        vel, m, h, rho, e, p, c, omega, par = s.vel, s.m, s.h, s.rho, s.e, s.p, s.c, s.omega, s.par
        alpha, beta, eps, alpha_u, delta = par[ALPHA], par[BETA], par[EPS], par[ALPHA_U], par[DELTA]
        gm2 = (par[GAMMA] - 1.0) * (par[GAMMA] - 1.0)
        hi, rhoi, pi, ci, ei = h[i], rho[i], p[i], c[i], e[i]
        pri = pi / (rhoi * rhoi)
        # with pressure-energy omega holds A_i, zero where P is uniform, and gri is unused
        gri = pri / omega[i] if adaptive and not pressure_energy else pri
        inv_pi = 1.0 / pi
        xi = 1.0 / hi
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        dei = 0.0
        drhoi = 0.0
        divi = 0.0  # sum m_j v_ij . grad W_ij = -rho_i div v_i
        ai = s.alpha[i] if switch else alpha
        vsig = 2.0 * ci
        # a solid: S_i / rho_i^2 and the artificial stress R_i (already over rho_i^2)
        q = 1.0 / (rhoi * rhoi)
        sxx, syy, szz = (s.S[XX, i] * q, s.S[YY, i] * q, s.S[ZZ, i] * q) if elastic else (0.0, 0.0, 0.0)
        sxy, sxz, syz = (s.S[XY, i] * q, s.S[XZ, i] * q, s.S[YZ, i] * q) if elastic else (0.0, 0.0, 0.0)
        rxx, ryy, rxy = (s.R[XX, i], s.R[YY, i], s.R[XY, i]) if art else (0.0, 0.0, 0.0)
        # sum w_j (v_i - v_j)_a dW/dx_b, the velocity gradient's sums (w_j = m_j, or with
        # kernel-correction V_j = m_j / rho_j), and sum V_j r_a r_b f, the moment matrix's
        g00, g01, g02, g10, g11, g12, g20, g21, g22 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        mxx, myy, mzz, mxy, mxz, myz = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        seen = 0
        li = level_of(i, s)
        xi_box = origin(i, s)
        # the density pass's list of i's neighbours, if it made one and they all fit
        listed = listable and lanes == 1 and s.nbr.shape[0] > 1 and s.nbr[0, i] < s.nbr.shape[0]
        for img in range(1 if listed else images(i, s)):
            mirror = 0 if listed else image_kind(i, s, img)
            for level in range(1 if listed else levels(s)):
                for o in range(1 if listed else segments(i, li, level, s)):
                    if listed:
                        start, count = 1, numba.int64(s.nbr[0, i])
                    else:
                        # found again at each run: kept across the loop it holds registers in
                        # every forces pass, listed or not (ptxas, sm_90: 126 where 123, and
                        # capped at 80, 136 bytes of spill stores where 72)
                        start, count = segment(search_from(i, li, level, s), level, o, s)
                    j = start + (lane - seen) % lanes
                    seen += count
                    # not range(): with a run-time step it keeps a signed trip count beside j
                    while j < start + count:
                        if listed:
                            entry = numba.uint64(s.nbr[numba.uint64(j), i])
                            u = entry // numba.uint64(mirrors)
                            if mirrors > 1:
                                mirror = numba.int64(entry % numba.uint64(mirrors))
                        else:
                            u = numba.uint64(j)  # numba fixes up negative indices at every access with a signed one
                        itself = u == numba.uint64(i) and mirror == 0
                        j += lanes
                        if itself:
                            continue
                        r0, r1, r2 = separation(xi_box, u, s, mirror)
                        d2 = r0 * r0 + r1 * r1 + r2 * r2
                        hij = 0.5 * (hi + h[u])
                        reach = max(hi, h[u]) if adaptive else hij
                        if d2 >= (SUPPORT * reach) ** 2 or d2 == 0.0:
                            continue
                        r = abs(r0) if dim == 1 else math.sqrt(d2)
                        rz = r1 if dim == 2 else r2
                        if hydrostatic and mirror != 0:
                            rhoj, pj, cj = image_state(u, rz, s, i)
                        else:
                            rhoj, pj, cj = rho[u], p[u], c[u]
                        # 1 / r, 1 / h_j (adaptive) or 1 / h_ij and 1 / rho_j from one FP64
                        # reciprocal, with the viscosity's 1 / d (d = r^2 + eps h_ij^2) and
                        # 1 / rho_ij where a term takes them
                        hr = h[u] if adaptive else hij
                        rh = r * hr
                        rr = rh * rhoj
                        if viscous or conductivity:
                            rho_ij = 0.5 * (rhoi + rhoj)
                            d = d2 + eps * hij * hij if viscous else 1.0
                            rd = rho_ij * d
                            q = 1.0 / (rr * rd)
                            inv = rd * q
                            inv_rho_ij = rr * d * q
                            inv_d = rr * rho_ij * q
                        else:
                            inv = 1.0 / rr
                            inv_rho_ij, inv_d = 0.0, 0.0
                        inv_rh = rhoj * inv
                        inv_r = hr * inv_rh
                        inv_rhoj = rh * inv
                        if adaptive:
                            fi = dwdr(r, xi) * inv_r
                            fj = dwdr(r, r * inv_rh) * inv_r
                            f = 0.5 * (fi + fj)
                        else:
                            f = dwdr(r, r * inv_rh) * inv_r  # grad_i W = f * (x_i - x_j)
                        v0 = vel[0, i] - image_vel(u, 0, s, mirror)
                        v1 = vel[1, i] - image_vel(u, 1, s, mirror) if dim > 1 else 0.0
                        v2 = vel[2, i] - image_vel(u, 2, s, mirror) if dim > 2 else 0.0
                        vr = v0 * r0 + v1 * r1 + v2 * r2
                        if switch:  # beta scales with alpha, as Morris & Monaghan take it
                            aij = 0.5 * (ai + s.alpha[u])
                            pij = visc(vr, inv_d, inv_rho_ij, ci, cj, hij, aij, beta * aij / alpha)
                        else:
                            pij = visc(vr, inv_d, inv_rho_ij, ci, cj, hij, alpha, beta)
                        if adaptive and pressure_energy:
                            pe = gm2 * ei * e[u]
                            gi = pe * (1.0 - omega[i] / e[u]) * inv_pi * fi
                            coef = m[u] * (gi + pe * (1.0 - omega[u] / ei) / pj * fj + pij * f)
                            dei += m[u] * (gi + 0.5 * pij * f) * vr
                        elif adaptive:
                            grj = pj * inv_rhoj * inv_rhoj / omega[u]
                            coef = m[u] * (gri * fi + grj * fj + pij * f)
                            dei += m[u] * (gri * fi + 0.5 * pij * f) * vr
                        elif pressure_energy:
                            pe = gm2 * ei * e[u]
                            coef = m[u] * (pe * (inv_pi + 1.0 / pj) + pij) * f
                            dei += m[u] * (pe * inv_pi + 0.5 * pij) * f * vr
                        elif liquid and mirror != 0:  # a wall pushes a liquid and never pulls it in
                            coef = m[u] * (max(pri + pj * inv_rhoj * inv_rhoj, 0.0) + pij) * f
                        else:
                            coef = m[u] * (pri + pj * inv_rhoj * inv_rhoj + pij) * f
                            dei += 0.5 * coef * vr
                        a0 -= coef * r0
                        if dim > 1:  # r1 = 0 is no zero to the compiler: 0 * inf is NaN
                            a1 -= coef * r1
                        if dim > 2:
                            a2 -= coef * r2
                        if elastic:
                            # sigma_i / rho_i^2 + sigma_j / rho_j^2 beyond the pressure, a mirror
                            # image's tensor reflected across its walls
                            fx, fy, fz = flip(0, mirror), flip(1, mirror), flip(2, mirror)
                            qj = inv_rhoj * inv_rhoj
                            txx = sxx + s.S[XX, u] * qj
                            txy = sxy + fx * fy * s.S[XY, u] * qj
                            tyy = syy + s.S[YY, u] * qj
                            if art:  # Monaghan (2000): (R_i + R_j) (W_ij / W(dp))^n
                                x = r * inv_rh
                                wn = (w(r, x) / w(par[DP], x)) ** par[STRESS_N]
                                txx += wn * (rxx + s.R[XX, u])
                                txy += wn * (rxy + fx * fy * s.R[XY, u])
                                tyy += wn * (ryy + s.R[YY, u])
                            mf = m[u] * f
                            wf = mf * inv_rhoj if corrected else mf
                            if dim == 1:
                                a0 += mf * txx * r0
                                g00 += wf * v0 * r0
                                mxx += wf * r0 * r0
                            elif dim == 2:
                                a0 += mf * (txx * r0 + txy * r1)
                                a1 += mf * (txy * r0 + tyy * r1)
                                g00 += wf * v0 * r0
                                g01 += wf * v0 * r1
                                g10 += wf * v1 * r0
                                g11 += wf * v1 * r1
                                mxx += wf * r0 * r0
                                mxy += wf * r0 * r1
                                myy += wf * r1 * r1
                            else:
                                txz = sxz + fx * fz * s.S[XZ, u] * qj
                                tyz = syz + fy * fz * s.S[YZ, u] * qj
                                tzz = szz + s.S[ZZ, u] * qj
                                a0 += mf * (txx * r0 + txy * r1 + txz * r2)
                                a1 += mf * (txy * r0 + tyy * r1 + tyz * r2)
                                a2 += mf * (txz * r0 + tyz * r1 + tzz * r2)
                                g00 += wf * v0 * r0
                                g01 += wf * v0 * r1
                                g02 += wf * v0 * r2
                                g10 += wf * v1 * r0
                                g11 += wf * v1 * r1
                                g12 += wf * v1 * r2
                                g20 += wf * v2 * r0
                                g21 += wf * v2 * r1
                                g22 += wf * v2 * r2
                                mxx += wf * r0 * r0
                                myy += wf * r1 * r1
                                mzz += wf * r2 * r2
                                mxy += wf * r0 * r1
                                mxz += wf * r0 * r2
                                myz += wf * r1 * r2
                        if conductivity:
                            dei += m[u] * T.price_conductivity(ei, e[u], pi, pj, inv_rho_ij, alpha_u) * f * r
                        if divergence:
                            divi += m[u] * f * vr
                        if diffusion:
                            if renormalised:
                                # Antuono et al.'s psi_ij: the jump less the linear part the
                                # pair's mean gradient accounts for; an image takes i's gradient
                                gr0, gr1, gr2 = (s.grad_rho[0, i], s.grad_rho[1, i] if dim > 1 else 0.0,
                                                 s.grad_rho[2, i] if dim > 2 else 0.0)
                                if mirror == 0:
                                    gr0 = 0.5 * (gr0 + s.grad_rho[0, u])
                                    if dim > 1:
                                        gr1 = 0.5 * (gr1 + s.grad_rho[1, u])
                                    if dim > 2:
                                        gr2 = 0.5 * (gr2 + s.grad_rho[2, u])
                                jump = rhoi - rhoj - (gr0 * r0 + gr1 * r1 + gr2 * r2)
                            elif hydrostatic:
                                # only the departure from the hydrostatic state diffuses: its
                                # pressure jump, -rho g dz to second order, in density units
                                cij = 0.5 * (ci + cj)
                                jump = (pi - pj + 0.5 * (rhoi + rhoj) * par[G] * rz) / (cij * cij)
                            else:
                                jump = rhoi - rhoj
                            drhoi += delta * hij * (ci + cj) * m[u] * inv_rhoj * jump * f
                        sig = T.signal_velocity(ci, cj, vr * inv_r)
                        vsig = sig if sig > vsig else vsig  # max() orders NaNs too, some eight instructions
        return (a0, a1, a2, dei, drhoi, divi, vsig, (g00, g01, g02, g10, g11, g12, g20, g21, g22),
                (mxx, myy, mzz, mxy, mxz, myz))

    return density_sums, gradient_sums, force_sums
