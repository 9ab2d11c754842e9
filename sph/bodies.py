"""Per-particle bodies of the SPH lifecycle (cell index -> density + EOS -> forces ->
integrate), built from a scene's terms and compiled for both backends.

Each body is a plain numba function of (i, arrays...) that does the work of particle i.
The CPU backend calls it from a `prange` loop, the CUDA backend from a one-thread-per-
particle kernel: the physics is one source. A factory closes over exactly the terms a
scene asked for, so an unused term is neither compiled nor branched on at run time.

Layout: positions and velocities are (dim, N); scalars are (N,). Particles are sorted
by cell before each density pass, so a cell's particles are contiguous. `grid_f` holds
[lo_0.., inv_cell_0.., period_0, wall_lo, wall_hi, open]; `grid_i` holds [ncell_0.., stride_0..].
`ctl` holds the time-loop control values named below, on the device; `par` the scene's
physics parameters (PAR), read at run time, so scenes that differ only in them share
one compiled set of bodies.
"""
import math

import numba

from sph import physics
from sph.kernels import SUPPORT, make_kernel

# ctl slots
T, DT, T_END, DONE, DT_MIN, STEPS, DT_FLOOR = range(7)
CTL_SIZE = 7
# fail slots: [code, step]; code = pid * 8 + field number (1-based in FIELDS), NO_FAIL
# when none; an atomic min keeps the lowest particle id, so the report is deterministic
FIELDS = ("rho", "e", "x", "v", "dt")
NO_FAIL = 2**62
DT_FAIL = FIELDS.index("dt") + 1
# arrays carried through the sort by cell; the rest are recomputed after it
PERMUTED = ("pid", "pos", "vel", "acc_old", "m", "h", "rho", "e", "p", "c", "de_old", "drho_old", "kind",
            "alpha", "dalpha_old")
# the whole engine state, in the order the backends pass it
STATE = ("pid", "pos", "vel", "acc", "acc_old", "m", "h", "rho", "e", "p", "c", "de", "de_old",
         "drho", "drho_old", "kind", "keys", "cell_start", "cell_count", "dt_i", "grid_f", "grid_i",
         "ctl", "fail", "alpha", "dalpha", "dalpha_old", "omega", "par")
# par slots: the scene's parameters of the same names
PAR = ("gamma", "alpha", "beta", "eps", "cfl", "cfl_force", "alpha_u", "delta", "alpha_min", "switch_sigma",
       "eta")
GAMMA, ALPHA, BETA, EPS, CFL, CFL_FORCE, ALPHA_U, DELTA, ALPHA_MIN, SWITCH_SIGMA, ETA = range(len(PAR))
FROZEN = 1
# adaptive h: Newton iterations at most, and the relative change in h that ends them
H_ITERATIONS = 30
H_TOLERANCE = 1e-10
# open: free ends with buffers; a buffer particle that drifts into the domain becomes
# fluid (inflow), a fluid particle that leaves it becomes buffer (outflow). That is the
# only difference from free ends, so it is read at run time (grid_f's last slot) and
# the two compile as one mode
BOUNDARY_MODES = {"free": 0, "periodic": 1, "walls": 2, "open": 0}


# IEEE arithmetic, as in the CUDA kernels: a division by zero whose result a branch
# discards must not raise. (The prange loops compiled the bodies this way already; an
# explicit model lets the CPU backend compile each body once, for a uint64 index.)
body = numba.njit(error_model="numpy")


def make_bodies(dim, kernel, terms, boundary, reach):
    """Compile the bodies for one scene specification, on a grid of `reach` cells to a
    kernel support; returns a dict of functions."""
    w, dwdr = make_kernel(kernel, dim)
    continuity = "continuity-density" in terms
    conductivity = "artificial-conductivity" in terms
    diffusion = "density-diffusion" in terms
    switch = "viscosity-switch" in terms
    divergence = continuity or switch
    adaptive = "adaptive-h" in terms
    pressure_energy = "pressure-energy" in terms
    visc = physics.monaghan_viscosity if "monaghan-viscosity" in terms else physics.no_viscosity
    mode = BOUNDARY_MODES[boundary]
    periodic = mode == 1
    walls = mode == 2
    side = 2 * reach + 1  # cells a neighbour search visits along each axis
    # in 1D those cells hold one run of slots (the particles are sorted by cell), in two
    # or three pieces where a periodic search wraps; otherwise one cell a segment
    segments = (3 if periodic else 1) if dim == 1 else side**dim

    @numba.njit(inline="always")
    def coord(x, k, grid_f, grid_i):
        c = int(math.floor((x - grid_f[k]) * grid_f[dim + k]))
        return min(max(c, 0), grid_i[k] - 1)

    @body
    def cell_of(i, pos, grid_f, grid_i):
        lin = 0
        for k in range(dim):
            lin += coord(pos[k, i], k, grid_f, grid_i) * grid_i[dim + k]
        return lin

    @numba.njit(inline="always")
    def neighbour_cell(i, o, pos, grid_f, grid_i):
        """Linear index of the o-th of the side^dim cells around particle i, or -1."""
        lin = 0
        for k in range(dim):
            step = 1
            for _ in range(k):
                step *= side
            ck = coord(pos[k, i], k, grid_f, grid_i) + (o // step) % side - reach
            n = grid_i[k]
            if periodic and k == 0:
                ck = (ck + n) % n
            elif ck < 0 or ck >= n:
                return -1
            lin += ck * grid_i[dim + k]
        return lin

    @numba.njit(inline="always")
    def cell_run(first, last, cell_start, cell_count):
        """(start, count) of the slots of cells first..last, or (0, 0) for none."""
        if first > last:
            return 0, 0
        start = cell_start[first]
        return start, cell_start[last] + cell_count[last] - start

    @numba.njit(inline="always")
    def segment(i, o, pos, grid_f, grid_i, cell_start, cell_count):
        """(start, count) of the o-th run of candidate slots for particle i, in the order
        of the cells: in 1D the cells within `reach` of i's (with periodic wrap: the
        wrapped-round cells below, those in the box, the wrapped-round cells above),
        otherwise the o-th cell around i's."""
        if dim > 1:
            cell = neighbour_cell(i, o, pos, grid_f, grid_i)
            if cell < 0:
                return 0, 0
            return cell_start[cell], cell_count[cell]
        n = grid_i[0]
        c = coord(pos[0, i], 0, grid_f, grid_i)
        lo, hi = c - reach, c + reach
        if o == 1 or not periodic:
            return cell_run(max(lo, 0), min(hi, n - 1), cell_start, cell_count)
        if o == 0:
            return cell_run(lo + n, n - 1, cell_start, cell_count)
        return cell_run(0, hi - n, cell_start, cell_count)

    @numba.njit(inline="always")
    def separation(i, j, pos, grid_f, mirror):
        """x_i - x_j along each axis (as a 3-tuple; unused axes 0), with the periodic
        minimum image, or with j's mirror image across wall `mirror` (1 lo, 2 hi)."""
        r0 = pos[0, i] - pos[0, j]
        if periodic:
            period = grid_f[2 * dim]
            r0 -= period * math.floor(r0 / period + 0.5)
        if mirror == 1:
            r0 = pos[0, i] - (2.0 * grid_f[2 * dim + 1] - pos[0, j])
        elif mirror == 2:
            r0 = pos[0, i] - (2.0 * grid_f[2 * dim + 2] - pos[0, j])
        r1 = pos[1, i] - pos[1, j] if dim > 1 else 0.0
        r2 = pos[2, i] - pos[2, j] if dim > 2 else 0.0
        return r0, r1, r2

    @numba.njit(inline="always")
    def images(i, pos, h, grid_f):
        """How many wall images to visit for particle i: 1 (none) or more."""
        if not walls:
            return 1
        reach = SUPPORT * h[i]
        n = 1
        if pos[0, i] - grid_f[2 * dim + 1] < reach:
            n = 2
        if grid_f[2 * dim + 2] - pos[0, i] < reach:
            n = 3
        return n

    @numba.njit(inline="always")
    def image_kind(i, pos, h, grid_f, img):
        """Mirror code of image number img for particle i (0: the particle itself)."""
        if img == 0:
            return 0
        reach = SUPPORT * h[i]
        if img == 1 and pos[0, i] - grid_f[2 * dim + 1] < reach:
            return 1
        if img == 2 and grid_f[2 * dim + 2] - pos[0, i] < reach:
            return 2
        return -1

    @numba.njit(inline="always")
    def density_sums(i, hi, lane, lanes, pos, m, h, e, cell_start, cell_count, grid_f, grid_i):
        """sum_j m_j W(r_ij, l) over the neighbours (wall images included), with l the
        pair length (h_i + h_j) / 2 for fixed h, and particle i's own trial length hi for
        adaptive h, where sum_j m_j dW/dh comes too (0 otherwise); with pressure-energy,
        sum_j m_j e_j W and (adaptive h) sum_j m_j e_j dW/dh too (0 otherwise). Over
        every lanes-th candidate from number `lane` on: a team of threads shares one
        particle's candidates (lanes = 1: all of them, in order)."""
        rs = 0.0
        drs = 0.0
        ys = 0.0
        dys = 0.0
        xi = 1.0 / hi
        seen = 0
        for img in range(images(i, pos, h, grid_f) if walls else 1):
            mirror = image_kind(i, pos, h, grid_f, img) if walls else 0
            if mirror < 0:
                continue
            for o in range(segments):
                start, count = segment(i, o, pos, grid_f, grid_i, cell_start, cell_count)
                j = start + (lane - seen) % lanes
                seen += count
                # not range(): with a run-time step it keeps a signed trip count beside j
                while j < start + count:
                    u = numba.uint64(j)  # numba fixes up negative indices at every access with a signed one
                    j += lanes
                    r0, r1, r2 = separation(i, u, pos, grid_f, mirror)
                    d2 = r0 * r0 + r1 * r1 + r2 * r2
                    length = hi if adaptive else 0.5 * (hi + h[u])
                    if d2 < (SUPPORT * length) ** 2:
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
        return rs, drs, ys, dys

    @numba.njit(inline="always")
    def h_cap(grid_f):
        """The largest h whose support fits `reach` cells: the search visits that many each way."""
        cap = reach / (SUPPORT * grid_f[dim])
        for k in range(1, dim):
            cap = min(cap, reach / (SUPPORT * grid_f[dim + k]))
        return cap

    @numba.njit(inline="always")
    def h_next(i, hi, rs, drs, m, cap, par):
        """One Newton step on rho(h) = m_i (eta / h)^dim from h = hi, given the sums at hi;
        returns the next h and whether hi already solves it to the tolerance."""
        target = m[i] * (par[ETA] / hi) ** dim
        step = (rs - target) / (drs + dim * target / hi)
        new = min(max(hi - step, 0.5 * hi), 2.0 * hi, cap)
        return new, abs(new - hi) <= H_TOLERANCE * hi

    @numba.njit(inline="always")
    def density_store(i, hi, rs, drs, ys, dys, h, rho, e, p, c, omega, par):
        """Particle i's density, h, grad-h factor and EOS from its sums at h = hi."""
        g = par[GAMMA]
        if adaptive:
            h[i] = hi
            om = 1.0 + hi / (dim * rs) * drs
            omega[i] = hi * dys / (dim * rs * om) if pressure_energy else om
        rho[i] = rs
        p[i] = (g - 1.0) * ys if pressure_energy else physics.pressure(rs, e[i], g)
        c[i] = physics.sound_speed(rs, p[i], g)

    @body
    def density(i, pos, m, h, rho, e, p, c, kind, cell_start, cell_count, grid_f, grid_i, ctl, omega, par):
        """Summation density, then the EOS. Fixed h: rho_i = sum_j m_j W(r_ij, h_ij) with
        the pair length h_ij = (h_i + h_j) / 2 the forces use (with a gather length h_i
        instead, a jump in h unbalances the pressure at the contact). Adaptive h: h_i and
        rho_i solved together, rho_i = sum_j m_j W(r_ij, h_i) = m_i (eta / h_i)^dim, by
        Newton from the last step's h_i (capped so 2 h_i fits the search), and the grad-h
        factor omega_i = 1 + h_i / (dim rho_i) sum_j m_j dW/dh. Pressure-energy: p_i is
        the smoothed (gamma - 1) sum_j m_j e_j W, and with adaptive h omega_i holds instead
        the grad-h coefficient A_i = h_i dP_i/dh_i / ((gamma - 1) dim rho_i omega_i), the
        one the forces need (Hopkins 2013: f_ij = 1 - A_i / e_j)."""
        if ctl[DONE] != 0.0 or kind[i] == FROZEN:
            return
        hi = h[i]
        rs, drs, ys, dys = density_sums(i, hi, 0, 1, pos, m, h, e, cell_start, cell_count, grid_f, grid_i)
        if adaptive:
            cap = h_cap(grid_f)
            for _ in range(H_ITERATIONS):
                new, converged = h_next(i, hi, rs, drs, m, cap, par)
                if converged:  # keep the h the sums were taken at: one gather fewer
                    break
                hi = new
                rs, drs, ys, dys = density_sums(i, hi, 0, 1, pos, m, h, e, cell_start, cell_count, grid_f,
                                                grid_i)
        density_store(i, hi, rs, drs, ys, dys, h, rho, e, p, c, omega, par)

    @numba.njit(inline="always")
    def force_sums(i, lane, lanes, pos, vel, m, h, rho, e, p, c, cell_start, cell_count, grid_f, grid_i,
                   alpha_p, omega, par):
        """Particle i's pair sums for `forces` over every lanes-th candidate from number
        `lane` on (as in density_sums): acceleration, de/dt, the diffusion part of drho/dt,
        sum m_j v_ij . grad W_ij, and the largest signal speed."""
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
        ai = alpha_p[i] if switch else alpha
        vsig = 2.0 * ci
        seen = 0
        for img in range(images(i, pos, h, grid_f) if walls else 1):
            mirror = image_kind(i, pos, h, grid_f, img) if walls else 0
            if mirror < 0:
                continue
            for o in range(segments):
                start, count = segment(i, o, pos, grid_f, grid_i, cell_start, cell_count)
                j = start + (lane - seen) % lanes
                seen += count
                # not range(): with a run-time step it keeps a signed trip count beside j
                while j < start + count:
                    u = numba.uint64(j)  # numba fixes up negative indices at every access with a signed one
                    itself = j == i and mirror == 0
                    j += lanes
                    if itself:
                        continue
                    r0, r1, r2 = separation(i, u, pos, grid_f, mirror)
                    d2 = r0 * r0 + r1 * r1 + r2 * r2
                    hij = 0.5 * (hi + h[u])
                    reach = max(hi, h[u]) if adaptive else hij
                    if d2 >= (SUPPORT * reach) ** 2 or d2 == 0.0:
                        continue
                    r = abs(r0) if dim == 1 else math.sqrt(d2)
                    # 1 / r, 1 / h_j (adaptive) or 1 / h_ij, and 1 / rho_j from one FP64 reciprocal
                    rhoj = rho[u]
                    hr = h[u] if adaptive else hij
                    rh = r * hr
                    inv = 1.0 / (rh * rhoj)
                    inv_rh = rhoj * inv
                    inv_r = hr * inv_rh
                    inv_rhoj = rh * inv
                    if adaptive:
                        fi = dwdr(r, xi) * inv_r
                        fj = dwdr(r, r * inv_rh) * inv_r
                        f = 0.5 * (fi + fj)
                    else:
                        f = dwdr(r, r * inv_rh) * inv_r  # grad_i W = f * (x_i - x_j)
                    vj0 = -vel[0, u] if mirror != 0 else vel[0, u]
                    v0 = vel[0, i] - vj0
                    v1 = vel[1, i] - vel[1, u] if dim > 1 else 0.0
                    v2 = vel[2, i] - vel[2, u] if dim > 2 else 0.0
                    vr = v0 * r0 + v1 * r1 + v2 * r2
                    if switch:  # beta scales with alpha, as Morris & Monaghan take it
                        aij = 0.5 * (ai + alpha_p[u])
                        pij = visc(vr, d2, ci, c[u], rhoi, rhoj, hij, aij, beta * aij / alpha, eps)
                    else:
                        pij = visc(vr, d2, ci, c[u], rhoi, rhoj, hij, alpha, beta, eps)
                    if adaptive and pressure_energy:
                        pe = gm2 * ei * e[u]
                        gi = pe * (1.0 - omega[i] / e[u]) * inv_pi * fi
                        coef = m[u] * (gi + pe * (1.0 - omega[u] / ei) / p[u] * fj + pij * f)
                        dei += m[u] * (gi + 0.5 * pij * f) * vr
                    elif adaptive:
                        grj = p[u] * inv_rhoj * inv_rhoj / omega[u]
                        coef = m[u] * (gri * fi + grj * fj + pij * f)
                        dei += m[u] * (gri * fi + 0.5 * pij * f) * vr
                    elif pressure_energy:
                        pe = gm2 * ei * e[u]
                        coef = m[u] * (pe * (inv_pi + 1.0 / p[u]) + pij) * f
                        dei += m[u] * (pe * inv_pi + 0.5 * pij) * f * vr
                    else:
                        coef = m[u] * (pri + p[u] * inv_rhoj * inv_rhoj + pij) * f
                        dei += 0.5 * coef * vr
                    a0 -= coef * r0
                    if dim > 1:  # r1 = 0 is no zero to the compiler: 0 * inf is NaN
                        a1 -= coef * r1
                    if dim > 2:
                        a2 -= coef * r2
                    if conductivity:
                        dei += m[u] * physics.price_conductivity(ei, e[u], pi, p[u], rhoi, rhoj,
                                                                 alpha_u) * f * r
                    if divergence:
                        divi += m[u] * f * vr
                    if diffusion:
                        drhoi += delta * hij * (ci + c[u]) * m[u] * inv_rhoj * (rhoi - rhoj) * f
                    s = physics.signal_velocity(ci, c[u], vr * inv_r)
                    vsig = s if s > vsig else vsig  # max() orders NaNs too, some eight instructions
        return a0, a1, a2, dei, drhoi, divi, vsig

    @numba.njit(inline="always")
    def force_store(i, a0, a1, a2, dei, drhoi, divi, vsig, h, rho, c, acc, de, drho, dt_i, alpha_p, dalpha,
                    par):
        """Particle i's rates and step limit from its pair sums."""
        hi, rhoi, ci = h[i], rho[i], c[i]
        ai = alpha_p[i] if switch else par[ALPHA]
        alpha = par[ALPHA]
        acc[0, i] = a0
        if dim > 1:
            acc[1, i] = a1
        if dim > 2:
            acc[2, i] = a2
        de[i] = dei
        if continuity:
            drho[i] = divi + drhoi
        if switch:
            source = max(divi / rhoi, 0.0) * (alpha - ai)
            dalpha[i] = source - (ai - par[ALPHA_MIN]) * par[SWITCH_SIGMA] * ci / hi
        amag = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        limit = par[CFL] * hi / vsig
        if amag > 0.0:
            limit = min(limit, par[CFL_FORCE] * math.sqrt(hi / amag))
        dt_i[i] = limit

    @body
    def forces(i, pos, vel, m, h, rho, e, p, c, kind, acc, de, drho, dt_i,
               cell_start, cell_count, grid_f, grid_i, ctl, alpha_p, dalpha, omega, par):
        """Momentum and energy equations in Monaghan's symmetric form; where the scene
        asks for them the continuity equation, density diffusion (Molteni & Colagrossi
        2009, with the pair's h and mean sound speed), artificial conductivity and the
        viscosity switch's rate (Morris & Monaghan 1997); the particle's step limit. With
        adaptive h, the pressure terms take each particle's own kernel and grad-h factor
        (Springel & Hernquist 2002; Price 2012) and the energy equation its
        P_i / (omega_i rho_i^2) form; dissipation uses the mean of the two gradients.
        With pressure-energy (Hopkins 2013; Saitoh & Makino 2013) the pressure
        terms are (gamma - 1)^2 e_i e_j (1 / P_i + 1 / P_j) and, in the energy equation,
        (gamma - 1)^2 e_i e_j / P_i, with P the smoothed pressure of the density pass;
        with adaptive h each side takes its own kernel and its factor f_ij = 1 - A_i / e_j."""
        if ctl[DONE] != 0.0 or kind[i] == FROZEN:
            return
        a0, a1, a2, dei, drhoi, divi, vsig = force_sums(i, 0, 1, pos, vel, m, h, rho, e, p, c, cell_start,
                                                        cell_count, grid_f, grid_i, alpha_p, omega, par)
        force_store(i, a0, a1, a2, dei, drhoi, divi, vsig, h, rho, c, acc, de, drho, dt_i, alpha_p, dalpha, par)

    @body
    def advance(i, pos, vel, acc, acc_old, rho, e, p, c, de, de_old, drho, drho_old, kind, grid_f, ctl,
                alpha_p, dalpha, dalpha_old, par):
        """First half of kick-drift-kick: drift with the half-kicked velocity and predict
        v, e (and rho) at the end of the step; keep the old rates for the correction.
        Frozen particles keep their state and drift with their own velocity, so a buffer
        end carries the undisturbed inflow or outflow along with the fluid."""
        if ctl[DONE] != 0.0:
            return
        dt = ctl[DT]
        lo, hi = grid_f[2 * dim + 1], grid_f[2 * dim + 2]
        open_ends = grid_f[2 * dim + 3] != 0.0
        if kind[i] == FROZEN:
            for k in range(dim):
                pos[k, i] += vel[k, i] * dt
            if open_ends and lo <= pos[0, i] <= hi:
                kind[i] = 0
            return
        for k in range(dim):
            a = acc[k, i]
            pos[k, i] += (vel[k, i] + 0.5 * dt * a) * dt
            vel[k, i] += a * dt
            acc_old[k, i] = a
        if periodic:  # back into the box, which the cell search assumes
            pos[0, i] = lo + (pos[0, i] - lo) % grid_f[2 * dim]
        if open_ends and not lo <= pos[0, i] <= hi:
            kind[i] = FROZEN
        e[i] += de[i] * dt
        de_old[i] = de[i]
        if switch:
            alpha_p[i] += dalpha[i] * dt
            dalpha_old[i] = dalpha[i]
        if continuity:
            rho[i] += drho[i] * dt
            drho_old[i] = drho[i]
            p[i] = physics.pressure(rho[i], e[i], par[GAMMA])
            c[i] = physics.sound_speed(rho[i], p[i], par[GAMMA])

    @body
    def correct(i, pid, pos, vel, acc, acc_old, rho, e, p, c, de, de_old, drho, drho_old, kind, ctl,
                alpha_p, dalpha, dalpha_old, par):
        """Second kick: replace the predicted half of the step by the new rates, then
        check the particle's state. Records the lowest failing id (deterministic)."""
        if ctl[DONE] != 0.0 or kind[i] == FROZEN:
            return 0
        half = 0.5 * ctl[DT]
        code = 0
        for k in range(dim):
            vel[k, i] += (acc[k, i] - acc_old[k, i]) * half
            if not math.isfinite(vel[k, i]):
                code = 4
            if not math.isfinite(pos[k, i]):
                code = 3
        e[i] += (de[i] - de_old[i]) * half
        if switch:  # clipped: one explicit step at a strong shock can overshoot alpha
            alpha_p[i] = min(max(alpha_p[i] + (dalpha[i] - dalpha_old[i]) * half, par[ALPHA_MIN]), par[ALPHA])
        if not (e[i] > 0.0 and math.isfinite(e[i])):
            code = 2
        if continuity:
            rho[i] += (drho[i] - drho_old[i]) * half
            p[i] = physics.pressure(rho[i], e[i], par[GAMMA])
            c[i] = physics.sound_speed(rho[i], p[i], par[GAMMA])
        if not (rho[i] > 0.0 and math.isfinite(rho[i])):
            code = 1
        if code == 0:
            return 0
        return pid[i] * 8 + code

    @body
    def finish(ctl, fail):
        """Close the step just taken and choose the next: t += dt, dt = min over
        particles, clipped to t_end; a collapsing step is a failure."""
        if ctl[DONE] != 0.0:
            return
        if ctl[DT] > 0.0:
            ctl[T] += ctl[DT]
            ctl[STEPS] += 1.0
        if fail[0] != NO_FAIL:
            fail[1] = int(ctl[STEPS])
            ctl[DONE] = 1.0
            return
        remaining = ctl[T_END] - ctl[T]
        if remaining <= 1e-12 * ctl[T_END]:
            ctl[DONE] = 1.0
            ctl[DT] = 0.0
            return
        dt = min(ctl[DT_MIN], remaining)
        if dt < ctl[DT_FLOOR] and dt < remaining:
            fail[0] = DT_FAIL
            fail[1] = int(ctl[STEPS])
            ctl[DONE] = 1.0
            dt = 0.0
        ctl[DT] = dt

    # what the code depends on (the mode: free and open ends compile alike), the disk cache's key
    return {"spec": (dim, kernel, tuple(sorted(terms)), mode, reach),
            "cell_of": cell_of, "density": density, "forces": forces, "advance": advance,
            "correct": correct, "finish": finish, "continuity": continuity, "adaptive": adaptive,
            "dim": dim, "pressure_energy": pressure_energy, "diffusion": diffusion, "divergence": divergence,
            "density_sums": density_sums, "h_cap": h_cap, "h_next": h_next, "density_store": density_store,
            "force_sums": force_sums, "force_store": force_store}
