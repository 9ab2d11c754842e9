"""Finite-volume solver for the 1D Euler equations: first-order Godunov and
MUSCL-Hancock (Toro ch. 14), numba-compiled.

MUSCL-Hancock here reconstructs primitive variables with a limited slope, evolves the
face values by half a step with the physical flux, and takes the interface flux from the
exact Riemann solver or HLLC. Godunov is the same scheme with zero slopes. A cell whose
evolved face values would lose positivity falls back to zero slope for that step.
"""
import math
import time

import numba
import numpy as np

from reference.fluxes import FLUXES, physical_flux

NG = 2  # ghost cells per side
BOUNDARIES = {"transmissive": 0, "reflective": 1, "periodic": 2}
# The first steps use a reduced CFL: the wave speeds of the initial data can underestimate
# the first shock's speed (Toro 6.3.2).
START_STEPS = 5
START_CFL_FACTOR = 0.2


@numba.njit(cache=True)
def _minmod(a, b):
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) < abs(b) else b


@numba.njit(cache=True)
def _van_leer(a, b):
    if a * b <= 0.0:
        return 0.0
    return 2.0 * a * b / (a + b)


@numba.njit(cache=True)
def _mc(a, b):
    if a * b <= 0.0:
        return 0.0
    m = min(2.0 * abs(a), 2.0 * abs(b), 0.5 * abs(a + b))
    return m if a > 0.0 else -m


@numba.njit(cache=True)
def _zero_slope(a, b):
    return 0.0


LIMITERS = {"minmod": _minmod, "vanleer": _van_leer, "mc": _mc}
SCHEMES = ("godunov", "muscl")


@numba.njit(cache=True)
def _fill_ghosts(w, n, lo, hi):
    for k in range(NG):
        for q in range(3):
            if lo == 2:
                w[q, NG - 1 - k] = w[q, NG + n - 1 - k]
            else:
                w[q, NG - 1 - k] = w[q, NG + k]
            if hi == 2:
                w[q, NG + n + k] = w[q, NG + k]
            else:
                w[q, NG + n + k] = w[q, NG + n - 1 - k]
        if lo == 1:
            w[1, NG - 1 - k] = -w[1, NG - 1 - k]
        if hi == 1:
            w[1, NG + n + k] = -w[1, NG + n + k]


def pieces(scheme, flux, limiter):
    """The checked (interface flux, slope limiter) of a scheme: Godunov's slope is zero."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme = {scheme!r}: must be one of {', '.join(SCHEMES)}")
    if flux not in FLUXES:
        raise ValueError(f"flux = {flux!r}: must be one of {', '.join(FLUXES)}")
    if limiter not in LIMITERS:
        raise ValueError(f"limiter = {limiter!r}: must be one of {', '.join(LIMITERS)}")
    return FLUXES[flux], LIMITERS[limiter] if scheme == "muscl" else _zero_slope


def make_bodies(scheme, flux="hllc", limiter="mc"):
    """The per-index pieces of one step, as numba functions shared by the CPU loop below
    and the CUDA backend (`reference.finite_volume_cuda`): the signal speed of cell i,
    the half-step-evolved face values of cell k (k = 0 is the ghost left of the first
    cell), the flux through face f, and the conservative update of cell k."""
    riemann, slope = pieces(scheme, flux, limiter)

    @numba.njit
    def signal(i, w, g):
        return abs(w[1, i]) + math.sqrt(g * w[2, i] / w[0, i])

    @numba.njit
    def faces(k, w, face, half, g):
        i = k + NG - 1
        dr = slope(w[0, i] - w[0, i - 1], w[0, i + 1] - w[0, i])
        du = slope(w[1, i] - w[1, i - 1], w[1, i + 1] - w[1, i])
        dp = slope(w[2, i] - w[2, i - 1], w[2, i + 1] - w[2, i])
        rl, ul, pl = w[0, i] - 0.5 * dr, w[1, i] - 0.5 * du, w[2, i] - 0.5 * dp
        rr, ur, pr = w[0, i] + 0.5 * dr, w[1, i] + 0.5 * du, w[2, i] + 0.5 * dp
        ok = rl > 0.0 and rr > 0.0 and pl > 0.0 and pr > 0.0
        if ok:
            fl0, fl1, fl2 = physical_flux(rl, ul, pl, g)
            fr0, fr1, fr2 = physical_flux(rr, ur, pr, g)
            d0, d1, d2 = half * (fl0 - fr0), half * (fl1 - fr1), half * (fl2 - fr2)
            for side in range(2):
                r, u, p = (rl, ul, pl) if side == 0 else (rr, ur, pr)
                r_new = r + d0
                m_new = r * u + d1
                en_new = p / (g - 1.0) + 0.5 * r * u * u + d2
                if r_new <= 0.0:
                    ok = False
                    break
                p_new = (g - 1.0) * (en_new - 0.5 * m_new * m_new / r_new)
                ok = ok and p_new > 0.0
                face[0, side, k] = r_new
                face[1, side, k] = m_new / r_new
                face[2, side, k] = p_new
        if not ok:
            for side in range(2):
                for q in range(3):
                    face[q, side, k] = w[q, i]

    @numba.njit
    def interface(f, face, flux_at, g):
        flux_at[0, f], flux_at[1, f], flux_at[2, f] = riemann(
            face[0, 1, f], face[1, 1, f], face[2, 1, f],
            face[0, 0, f + 1], face[1, 0, f + 1], face[2, 0, f + 1], g)

    @numba.njit
    def update(k, w, flux_at, lam, g):
        """Returns True when the cell's density or pressure went non-positive."""
        i = k + NG
        r, u, p = w[0, i], w[1, i], w[2, i]
        u0 = r - lam * (flux_at[0, k + 1] - flux_at[0, k])
        u1 = r * u - lam * (flux_at[1, k + 1] - flux_at[1, k])
        u2 = p / (g - 1.0) + 0.5 * r * u * u - lam * (flux_at[2, k + 1] - flux_at[2, k])
        w[0, i] = u0
        w[1, i] = u1 / u0
        w[2, i] = (g - 1.0) * (u2 - 0.5 * u1 * u1 / u0)
        return not (w[0, i] > 0.0 and w[2, i] > 0.0)

    return {"signal": signal, "faces": faces, "interface": interface, "update": update}


@numba.njit(cache=True)
def step_size(smax, steps, cfl, dx, remaining):
    c = cfl * START_CFL_FACTOR if steps < START_STEPS else cfl
    return min(c * dx / smax, remaining)


def make_solver(scheme, flux="hllc", limiter="mc"):
    """Compile the time loop for one scheme, flux and limiter."""
    b = make_bodies(scheme, flux, limiter)
    signal, faces, interface, update = b["signal"], b["faces"], b["interface"], b["update"]

    @numba.njit
    def run(w0, dx, t_end, cfl, g, lo, hi):
        """Advance primitive cell values w0 (3, n) to t_end. Returns (w, steps, t, bad)
        with bad = -1 or the index of a cell whose density or pressure went non-positive."""
        n = w0.shape[1]
        w = np.empty((3, n + 2 * NG))
        for q in range(3):  # a loop: numba compiles a slice assignment's shape check in ~4 s
            for k in range(n):
                w[q, NG + k] = w0[q, k]
        face = np.empty((3, 2, n + 2))  # per cell (with one ghost each side): left, right face
        flux_at = np.empty((3, n + 1))
        t = 0.0
        steps = 0
        while t < t_end:
            _fill_ghosts(w, n, lo, hi)
            smax = 0.0
            for i in range(NG, NG + n):
                smax = max(smax, signal(i, w, g))
            dt = step_size(smax, steps, cfl, dx, t_end - t)
            half = 0.5 * dt / dx
            for k in range(n + 2):
                faces(k, w, face, half, g)
            for f in range(n + 1):
                interface(f, face, flux_at, g)
            lam = dt / dx
            bad = -1
            for k in range(n):
                if update(k, w, flux_at, lam, g) and bad < 0:
                    bad = k
            t += dt
            steps += 1
            if bad >= 0:
                return w[:, NG:NG + n].copy(), steps, t, bad
        return w[:, NG:NG + n].copy(), steps, t, -1

    return run


_SOLVERS = {}


def check_inputs(w0, cfl, boundary):
    """Validate a solve's cells and CFL number; the boundary codes (lo, hi)."""
    if w0.ndim != 2 or w0.shape[0] != 3 or w0.shape[1] < 2:
        raise ValueError(f"cells = {w0.shape[-1]}: need at least 2 cells of (rho, v, p)")
    if not 0.0 < cfl <= 1.0:
        raise ValueError(f"cfl = {cfl}: must be in (0, 1]")
    return tuple(BOUNDARIES[b] for b in boundary)


def solve(w0, dx, t_end, gamma, scheme="muscl", flux="hllc", limiter="mc", cfl=0.9,
          boundary=("transmissive", "transmissive")):
    """Run the finite-volume solver on primitive cell values w0 = (rho, v, p), shape (3, n).

    Returns dict(w, steps, t, wall_s, compile_s): wall_s times the time loop alone."""
    lo, hi = check_inputs(w0, cfl, boundary)
    key = (scheme, flux, limiter)
    compile_s = 0.0
    if key not in _SOLVERS:
        _SOLVERS[key] = make_solver(*key)
        start = time.perf_counter()
        _SOLVERS[key](np.ascontiguousarray(w0[:, :4] if w0.shape[1] >= 4 else w0), dx, 1e-30, cfl, gamma, lo, hi)
        compile_s = time.perf_counter() - start
    start = time.perf_counter()
    w, steps, t, bad = _SOLVERS[key](np.ascontiguousarray(w0, dtype=np.float64), dx, t_end, cfl, gamma, lo, hi)
    wall = time.perf_counter() - start
    if bad >= 0:
        raise FloatingPointError(
            f"{scheme}: non-positive density or pressure in cell {bad} at step {steps}, t = {t:.6g}")
    return {"w": w, "steps": steps, "t": t, "wall_s": wall, "compile_s": compile_s}
