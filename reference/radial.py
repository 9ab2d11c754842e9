"""The Euler equations with cylindrical (dim = 2) or spherical (dim = 3) symmetry on a
1D mesh in the radius: MUSCL-Hancock (reference.finite_volume's reconstruction, predictor
and interface fluxes) in the finite-volume form on shells. With a = dim - 1, face areas
r^a and shell volumes (r_+^(a+1) - r_-^(a+1)) / (a + 1) (per unit angle):

    V_i dU_i/dt = -(A F)_{i+1/2} + (A F)_{i-1/2} + (0, p_i (A_{i+1/2} - A_{i-1/2}), 0),

which keeps mass and energy to round-off and a uniform pressure at rest exactly (the
pressure's share of the momentum flux and its source cancel). The predictor's half step
adds the geometric source of the primitive equations, d rho/dt = -a rho u / r and
dp/dt = -a gamma p u / r, at the cell's centre. The centre r = 0 is a wall (a mirror),
the outer end transmissive."""
import math
import time

import numba
import numpy as np

from reference.finite_volume import NG, _fill_ghosts, make_bodies, step_size

DIMS = (2, 3)
_SOLVERS = {}


def shells(radius, cells, dim):
    """(face radii, cell centres, shell volumes per unit angle) of `cells` equal shells
    out to `radius`."""
    a = dim - 1
    edges = np.linspace(0.0, radius, cells + 1)
    return edges, 0.5 * (edges[1:] + edges[:-1]), (edges[1:] ** (a + 1) - edges[:-1] ** (a + 1)) / (a + 1)


def make_solver(flux, limiter, dim):
    b = make_bodies("muscl", flux, limiter)
    signal, faces, interface = b["signal"], b["faces"], b["interface"]
    a = float(dim - 1)

    @numba.njit
    def run(w0, radius, t_end, cfl, g):
        """Advance primitive cell values w0 (3, n) to t_end; (w, steps, t, bad) as
        finite_volume's time loop."""
        n = w0.shape[1]
        dr = radius / n
        area = np.empty(n + 1)
        for f in range(n + 1):
            area[f] = (f * dr) ** a
        volume = np.empty(n)
        for k in range(n):
            volume[k] = (((k + 1) * dr) ** (a + 1.0) - (k * dr) ** (a + 1.0)) / (a + 1.0)
        w = np.empty((3, n + 2 * NG))
        for q in range(3):
            for k in range(n):
                w[q, NG + k] = w0[q, k]
        face = np.empty((3, 2, n + 2))
        flux_at = np.empty((3, n + 1))
        t = 0.0
        steps = 0
        while t < t_end:
            _fill_ghosts(w, n, 1, 0)
            # the step by each shell's volume over its outer area (a third of dr for the
            # innermost sphere), through which a step's flux must not empty it
            rate = 0.0
            for k in range(n):
                rate = max(rate, signal(k + NG, w, g) * area[k + 1] / volume[k])
            dt = step_size(rate, steps, cfl, 1.0, t_end - t)
            for k in range(n + 2):
                faces(k, w, face, 0.5 * dt / dr, g)
                # the geometric source over the half step, at the centre of cell k - 1
                # (the ghost left of the first cell at -dr / 2: the first cell's mirror)
                r = (k - 0.5) * dr
                for side in range(2):
                    rho, u, p = face[0, side, k], face[1, side, k], face[2, side, k]
                    shrink = 0.5 * dt * a * u / r
                    if rho * (1.0 - shrink) > 0.0 and p * (1.0 - g * shrink) > 0.0:
                        face[0, side, k] = rho * (1.0 - shrink)
                        face[2, side, k] = p * (1.0 - g * shrink)
            for f in range(n + 1):
                interface(f, face, flux_at, g)
            bad = -1
            for k in range(n):
                i = k + NG
                rho, u, p = w[0, i], w[1, i], w[2, i]
                p_half = 0.5 * (face[2, 0, k + 1] + face[2, 1, k + 1])
                lam = dt / volume[k]
                u0 = rho - lam * (area[k + 1] * flux_at[0, k + 1] - area[k] * flux_at[0, k])
                u1 = rho * u - lam * (area[k + 1] * flux_at[1, k + 1] - area[k] * flux_at[1, k]
                                      - p_half * (area[k + 1] - area[k]))
                u2 = p / (g - 1.0) + 0.5 * rho * u * u - lam * (area[k + 1] * flux_at[2, k + 1]
                                                                 - area[k] * flux_at[2, k])
                w[0, i] = u0
                w[1, i] = u1 / u0
                w[2, i] = (g - 1.0) * (u2 - 0.5 * u1 * u1 / u0)
                if not (w[0, i] > 0.0 and w[2, i] > 0.0) and bad < 0:
                    bad = k
            t += dt
            steps += 1
            if bad >= 0:
                return w[:, NG:NG + n].copy(), steps, t, bad
        return w[:, NG:NG + n].copy(), steps, t, -1

    return run


def solve(w0, radius, t_end, gamma, dim, flux="hllc", limiter="mc", cfl=0.8):
    """Run the radial solver on primitive cell values w0 = (rho, v, p), shape (3, n), on
    equal shells out to `radius`; dict(w, steps, t, wall_s, compile_s) as finite_volume."""
    if dim not in DIMS:
        raise ValueError(f"dim = {dim!r}: the radial solver is cylindrical (2) or spherical (3)")
    if w0.ndim != 2 or w0.shape[0] != 3 or w0.shape[1] < 4:
        raise ValueError(f"cells = {w0.shape[-1]}: need at least 4 cells of (rho, v, p)")
    if not 0.0 < cfl <= 1.0:
        raise ValueError(f"cfl = {cfl}: must be in (0, 1]")
    key = (flux, limiter, dim)
    compile_s = 0.0
    if key not in _SOLVERS:
        _SOLVERS[key] = make_solver(*key)
        start = time.perf_counter()
        _SOLVERS[key](np.ascontiguousarray(w0[:, :4]), radius, 1e-30, cfl, gamma)
        compile_s = time.perf_counter() - start
    start = time.perf_counter()
    w, steps, t, bad = _SOLVERS[key](np.ascontiguousarray(w0, dtype=np.float64), radius, t_end, cfl, gamma)
    wall = time.perf_counter() - start
    if bad >= 0:
        raise FloatingPointError(f"radial: non-positive density or pressure in cell {bad} at step {steps}, "
                                 f"t = {t:.6g}")
    return {"w": w, "steps": steps, "t": t, "wall_s": wall, "compile_s": compile_s}


def totals(w, radius, dim, gamma):
    """Mass and total energy of a radial state, over the whole angle (2 pi or 4 pi)."""
    _, _, volume = shells(radius, w.shape[1], dim)
    angle = 2.0 * math.pi if dim == 2 else 4.0 * math.pi
    rho, u, p = w
    return (angle * float(np.sum(rho * volume)),
            angle * float(np.sum((p / (gamma - 1.0) + 0.5 * rho * u * u) * volume)))
