"""Per-particle bodies of the SPH step (density + EOS, forces, the two halves of
kick-drift-kick, the step's close), built from a scene's terms and compiled for both
backends.

Each body is a plain numba function of (lo, hi, s) that does the work of particles lo
to hi - 1 on the state record s (sph.state). The CPU backend calls it on each thread's
share of the particles, the CUDA backend on one particle a thread (lo, lo + 1), or the
pair sums from a team of threads that shares them (`make_density_solver`): the physics
is one source. A range, because a call passes every array of the record, some 200
words: once a particle, that was a third of the CPU loop's time. A factory closes over
exactly the terms a scene asked for, so an unused term is neither compiled nor branched
on at run time. `s.par` holds the scene's physics parameters (sph.pairs.PAR), read at
run time, so scenes that differ only in them share one compiled set of bodies."""
import math

import numba

from sph import strength
from sph import terms as T
from sph.boundaries import make_boundary, modes_of, wrap_mask
from sph.lagrangian import make_total_lagrangian
from sph.neighbours import make_search
from sph.pairs import (ALPHA, ALPHA_MIN, CFL, CFL_FORCE, ETA, G, GAMMA, HEAT_CAPACITY, JC_B, JC_C, JC_M, JC_N, SHEAR,
                       STRESS_EPS, SWITCH_SIGMA, T_MELT, T_ROOM, YIELD, make_eos, make_pairs)
from sph.state import (DONE, DT, DT_FAIL, DT_FLOOR, DT_MIN, FROZEN, HELD, NO_FAIL, STEPS, TENSOR, T as TIME, T_END, XX,
                       XY, YY)

# adaptive h: Newton iterations at most, and the relative change in h that ends them
H_ITERATIONS = 30
H_TOLERANCE = 1e-10

# IEEE arithmetic, as in the CUDA kernels: a division by zero whose result a branch
# discards must not raise. Only compiled code calls a body, except the simulator's
# kernels (Python): without the wrappers that convert a Python call's record, a scene
# compiles in a fifth less time.
WRAPPERS = {} if numba.config.ENABLE_CUDASIM else {"no_cpython_wrapper": True, "no_cfunc_wrapper": True}
body = numba.njit(error_model="numpy", _nrt=False, **WRAPPERS)


def make_bodies(dim, kernel, terms, boundaries, reach):
    """Compile the bodies for one scene specification (`boundaries`: each axis's mode
    name), on a grid of `reach` cells to a kernel support; returns a dict of functions and
    of what the loops need to know."""
    continuity = "continuity-density" in terms
    switch = "viscosity-switch" in terms
    adaptive = "adaptive-h" in terms
    pressure_energy = "pressure-energy" in terms
    energy = "energy" in terms
    gravity = "gravity" in terms
    elastic = "elastic" in terms
    plastic = "von-mises" in terms
    johnson_cook = "johnson-cook" in terms
    art = "artificial-stress" in terms
    corrected = "kernel-correction" in terms
    total = "total-lagrangian" in terms
    eos = make_eos(terms)
    modes = modes_of(boundaries)
    search = make_search(dim, reach, wrap_mask(modes), levelled=adaptive)
    edges = make_boundary(dim, modes)
    renormalised = "renormalised-diffusion" in terms
    density_sums, gradient_sums, force_sums = make_pairs(dim, kernel, terms, search, edges)
    if total:  # the density pass takes the strain, the forces its stress (sph.lagrangian)
        strain_sums, stress_forces, strain_store = make_total_lagrangian(dim, kernel, search,
                                                                         "quadratic-fit" in terms)

        @numba.njit(inline="always")
        def force_sums(i, lane, lanes, s):
            a0, a1, a2 = stress_forces(i, lane, lanes, s)
            return (a0, a1, a2, 0.0, 0.0, 0.0, 2.0 * s.c[i], (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    h_cap, after_drift, cell_of = search.h_cap, edges.after_drift, search.cell_of

    @numba.njit(inline="always")
    def h_next(i, hi, rs, drs, s, cap):
        """One Newton step on rho(h) = m_i (eta / h)^dim from h = hi, given the sums at hi;
        returns the next h and whether hi already solves it to the tolerance."""
        target = s.m[i] * (s.par[ETA] / hi) ** dim
        step = (rs - target) / (drs + dim * target / hi)
        new = min(max(hi - step, 0.5 * hi), 2.0 * hi, cap)
        return new, abs(new - hi) <= H_TOLERANCE * hi

    @numba.njit(inline="always")
    def density_store(i, hi, rs, drs, ys, dys, s):
        """Particle i's density, h, grad-h factor and EOS from its sums at h = hi."""
        g = s.par[GAMMA]
        if adaptive:
            s.h[i] = hi
            om = 1.0 + hi / (dim * rs) * drs
            s.omega[i] = hi * dys / (dim * rs * om) if pressure_energy else om
        s.rho[i] = rs
        if pressure_energy:
            s.p[i] = (g - 1.0) * ys
            s.c[i] = T.sound_speed(rs, s.p[i], g)
        else:
            s.p[i], s.c[i] = eos(rs, s.e[i], s.par)

    def make_density_solver(jit, sums, any_busy):
        """The density pass for one particle, its sums taken by `sums(busy, i, hi, lane,
        t, buf, s)` (a thread's own, or its team's: then every lane calls it, `any_busy`
        tells the team whether a lane still iterates, and lane 0 stores).

        Summation density, then the EOS. Fixed h: rho_i = sum_j m_j W(r_ij, h_ij) with
        the pair length h_ij = (h_i + h_j) / 2 the forces use (with a gather length h_i
        instead, a jump in h unbalances the pressure at the contact). Adaptive h: h_i and
        rho_i solved together, rho_i = sum_j m_j W(r_ij, h_i) = m_i (eta / h_i)^dim, by
        Newton from the last step's h_i (capped so 2 h_i fits the search), and the grad-h
        factor omega_i = 1 + h_i / (dim rho_i) sum_j m_j dW/dh. Pressure-energy: p_i is
        the smoothed (gamma - 1) sum_j m_j e_j W, and with adaptive h omega_i holds instead
        the grad-h coefficient A_i = h_i dP_i/dh_i / ((gamma - 1) dim rho_i omega_i), the
        one the forces need (Hopkins 2013: f_ij = 1 - A_i / e_j)."""
        @jit
        def solve(i, active, lane, t, buf, s):
            hi = s.h[i] if active else 1.0
            rs, drs, ys, dys = sums(active, i, hi, lane, t, buf, s)
            if adaptive:
                cap = h_cap(i, s)
                busy = active
                for _ in range(H_ITERATIONS):
                    if busy:
                        new, converged = h_next(i, hi, rs, drs, s, cap)
                        if converged:  # keep the h the sums were taken at: one gather fewer
                            busy = False
                        else:
                            hi = new
                    if not any_busy(busy):
                        break
                    s0, s1, s2, s3 = sums(busy, i, hi, lane, t, buf, s)
                    if busy:
                        rs, drs, ys, dys = s0, s1, s2, s3
            if active and lane == 0:
                density_store(i, hi, rs, drs, ys, dys, s)

        return solve

    @numba.njit(inline="always")
    def own_sums(busy, i, hi, lane, t, buf, s):
        return density_sums(i, hi, 0, 1, s)

    @numba.njit(inline="always")
    def alone(busy):
        return busy

    solve_alone = make_density_solver(numba.njit(inline="always"), own_sums, alone)

    @body
    def density(lo, hi, s):
        if s.ctl[DONE] != 0.0:
            return
        for k in range(lo, hi):
            i = numba.uint64(k)
            if s.kind[i] != FROZEN:
                if total:
                    a, moment = strain_sums(i, s)
                    strain_store(i, a, moment, s)
                elif renormalised:  # with continuity density the pass takes only the gradient
                    g0, g1, g2 = gradient_sums(i, s)
                    s.grad_rho[0, i] = g0
                    if dim > 1:
                        s.grad_rho[1, i] = g1
                    if dim > 2:
                        s.grad_rho[2, i] = g2
                else:
                    solve_alone(i, True, 0, 0, 0, s)

    @numba.njit(inline="always")
    def velocity_gradient(i, grad, moment, s):
        """dv_a/dx_b (index 3 a + b) from the pair sums: -(1 / rho_i) sum_j m_j
        (v_i - v_j)_a dW/dx_b, or with kernel-correction the sums over V_j times the
        inverse moment matrix (Bonet & Lok 1999; Randles & Libersky 1996), exact for a
        linear velocity also where the kernel is cut off (a free surface). The two minus
        signs, of v_j - v_i and of x_j - x_i, cancel. A moment matrix too far from
        the identity to invert safely (a particle nearly alone) keeps the plain sums."""
        if corrected:
            inverse, det = strength.symmetric_inverse(moment, dim)
            if abs(det) > 0.05:
                if dim == 1:
                    return (grad[0] / moment[0], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
                return strength.times_symmetric(grad, inverse)
            k = -1.0
        else:
            k = -1.0 / s.rho[i]
        return (grad[0] * k, grad[1] * k, grad[2] * k, grad[3] * k, grad[4] * k, grad[5] * k, grad[6] * k,
                grad[7] * k, grad[8] * k)

    @numba.njit(inline="always")
    def stress_store(i, g, s):
        """A solid's dS/dt from its velocity gradient g."""
        rate = strength.stress_rate(g, (s.S[0, i], s.S[1, i], s.S[2, i], s.S[3, i], s.S[4, i], s.S[5, i]),
                                    s.par[SHEAR])
        for c in range(TENSOR):
            s.dS[c, i] = rate[c]

    @numba.njit(inline="always")
    def stress_close(i, s):
        """After S moved (both halves of a step): back to the yield surface (von-mises),
        the plastic strain taking each return's increment, so that a step's two add up to
        the stress it removed; with johnson-cook the yield scaled by the strain rate of
        the last forces and the temperature so far, which the return's work then raises;
        then the artificial stress of the new total stress."""
        par = s.par
        if plastic:
            y = strength.yield_stress(s.eps_p[0, i], par[YIELD], par[JC_B], par[JC_N])
            if johnson_cook:
                t_star = s.heat[0, i] / (par[T_MELT] - par[T_ROOM]) if par[T_MELT] > 0.0 else 0.0
                y *= strength.rate_and_heat_factor(s.rate[0, i], t_star, par[JC_C], par[JC_M])
            factor, deps = strength.radial_return(
                (s.S[0, i], s.S[1, i], s.S[2, i], s.S[3, i], s.S[4, i], s.S[5, i]), y, par[SHEAR])
            if factor < 1.0:
                for c in range(TENSOR):
                    s.S[c, i] *= factor
                s.eps_p[0, i] += deps
                if johnson_cook and par[T_MELT] > 0.0:
                    s.heat[0, i] += strength.plastic_heating(y, deps, s.rho[i], par[HEAT_CAPACITY])
        if art:
            p = s.p[i]
            rxx, ryy, rxy = strength.artificial_stress(s.S[XX, i] - p, s.S[YY, i] - p if dim > 1 else 0.0,
                                                       s.S[XY, i], s.rho[i], s.par[STRESS_EPS])
            s.R[XX, i], s.R[YY, i], s.R[XY, i] = rxx, ryy, rxy

    @numba.njit(inline="always")
    def force_store(i, a0, a1, a2, dei, drhoi, divi, vsig, grad, moment, s):
        """Particle i's rates (gravity pulls along the last axis; a solid's stress rate)
        and step limit from its pair sums."""
        par = s.par
        if elastic:
            g = velocity_gradient(i, grad, moment, s)
            stress_store(i, g, s)
            if johnson_cook:
                s.rate[0, i] = strength.equivalent_rate(g)
            if corrected:  # the plain continuity sum is short where the kernel is cut off
                divi = -s.rho[i] * (g[0] + g[4] + g[8])
        if gravity:
            if dim == 2:
                a1 -= par[G]
            else:
                a2 -= par[G]
        hi, rhoi, ci = s.h[i], s.rho[i], s.c[i]
        ai = s.alpha[i] if switch else par[ALPHA]
        alpha = par[ALPHA]
        s.acc[0, i] = a0
        if dim > 1:
            s.acc[1, i] = a1
        if dim > 2:
            s.acc[2, i] = a2
        if energy:
            s.de[i] = dei
        if continuity:
            s.drho[i] = divi + drhoi
        if switch:
            source = max(divi / rhoi, 0.0) * (alpha - ai)
            s.dalpha[i] = source - (ai - par[ALPHA_MIN]) * par[SWITCH_SIGMA] * ci / hi
        amag = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        limit = par[CFL] * hi / vsig
        if amag > 0.0:
            limit = min(limit, par[CFL_FORCE] * math.sqrt(hi / amag))
        s.dt_i[i] = limit

    @body
    def forces(lo, hi, s):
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
        if s.ctl[DONE] != 0.0:
            return
        for k in range(lo, hi):
            i = numba.uint64(k)
            if s.kind[i] != FROZEN:
                a0, a1, a2, dei, drhoi, divi, vsig, grad, moment = force_sums(i, 0, 1, s)
                force_store(i, a0, a1, a2, dei, drhoi, divi, vsig, grad, moment, s)

    @body
    def advance(lo, hi, s):
        """First half of kick-drift-kick: drift with the half-kicked velocity and predict
        v, e (and rho) at the end of the step; keep the old rates for the correction.
        Frozen particles keep their state and drift with their own velocity, so a buffer
        end carries the undisturbed inflow or outflow along with the fluid; held ones (a
        solid's clamp) keep their place and velocity, their density and stress moving
        with the rates their neighbours give them."""
        if s.ctl[DONE] != 0.0:
            return
        dt = s.ctl[DT]
        pos, vel, e, rho = s.pos, s.vel, s.e, s.rho
        for k in range(lo, hi):
            i = numba.uint64(k)
            if s.kind[i] == FROZEN:
                for d in range(dim):
                    pos[d, i] += vel[d, i] * dt
                after_drift(i, s)
                continue
            if s.kind[i] != HELD:
                for d in range(dim):
                    a = s.acc[d, i]
                    pos[d, i] += (vel[d, i] + 0.5 * dt * a) * dt
                    vel[d, i] += a * dt
                    s.acc_old[d, i] = a
                after_drift(i, s)
            if energy:
                e[i] += s.de[i] * dt
                s.de_old[i] = s.de[i]
            if switch:
                s.alpha[i] += s.dalpha[i] * dt
                s.dalpha_old[i] = s.dalpha[i]
            if continuity:
                rho[i] += s.drho[i] * dt
                s.drho_old[i] = s.drho[i]
                s.p[i], s.c[i] = eos(rho[i], e[i], s.par)
            if elastic:
                for c in range(TENSOR):
                    s.S[c, i] += s.dS[c, i] * dt
                    s.dS_old[c, i] = s.dS[c, i]
                stress_close(i, s)

    @body
    def correct(lo, hi, s):
        """Second kick: replace the predicted half of the step by the new rates, then
        check the particle's state; its failure code goes to s.code (0: none), which the
        loops reduce to the lowest (deterministic)."""
        if s.ctl[DONE] != 0.0:
            return
        half = 0.5 * s.ctl[DT]
        pos, vel, rho, e = s.pos, s.vel, s.rho, s.e
        for k in range(lo, hi):
            i = numba.uint64(k)
            s.code[i] = 0
            if s.kind[i] == FROZEN:
                continue
            code = 0
            for d in range(dim):
                if s.kind[i] != HELD:
                    vel[d, i] += (s.acc[d, i] - s.acc_old[d, i]) * half
                if not math.isfinite(vel[d, i]):
                    code = 4
                if not math.isfinite(pos[d, i]):
                    code = 3
            if energy:
                e[i] += (s.de[i] - s.de_old[i]) * half
            if switch:  # clipped: one explicit step at a strong shock can overshoot alpha
                s.alpha[i] = min(max(s.alpha[i] + (s.dalpha[i] - s.dalpha_old[i]) * half, s.par[ALPHA_MIN]),
                                 s.par[ALPHA])
            if energy and not (e[i] > 0.0 and math.isfinite(e[i])):
                code = 2
            if continuity:
                rho[i] += (s.drho[i] - s.drho_old[i]) * half
                s.p[i], s.c[i] = eos(rho[i], e[i], s.par)
            if elastic:
                for c in range(TENSOR):
                    s.S[c, i] += (s.dS[c, i] - s.dS_old[c, i]) * half
                stress_close(i, s)
            if not (rho[i] > 0.0 and math.isfinite(rho[i])):
                code = 1
            if code != 0:
                s.code[i] = s.pid[i] * 8 + code

    @body
    def keys(lo, hi, s):
        """Each particle's cell."""
        for k in range(lo, hi):
            i = numba.uint64(k)
            s.keys[i] = cell_of(i, s)

    @body
    def finish(ctl, fail):
        """Close the step just taken and choose the next: t += dt, dt = min over
        particles, clipped to t_end; a collapsing step is a failure."""
        if ctl[DONE] != 0.0:
            return
        if ctl[DT] > 0.0:
            ctl[TIME] += ctl[DT]
            ctl[STEPS] += 1.0
        if fail[0] != NO_FAIL:
            fail[1] = int(ctl[STEPS])
            ctl[DONE] = 1.0
            return
        remaining = ctl[T_END] - ctl[TIME]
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
    return {"spec": (dim, kernel, tuple(sorted(terms)), modes, reach),
            "cell_of": cell_of, "keys": keys, "density": density, "forces": forces, "advance": advance,
            "correct": correct, "finish": finish, "density_pass": not continuity or renormalised,
            "one_thread_density": total or renormalised, "adaptive": adaptive,
            "dim": dim, "pressure_energy": pressure_energy, "diffusion": "density-diffusion" in terms,
            "elastic": elastic, "corrected": corrected,
            "divergence": continuity or switch, "density_sums": density_sums,
            "make_density_solver": make_density_solver, "force_sums": force_sums, "force_store": force_store}
