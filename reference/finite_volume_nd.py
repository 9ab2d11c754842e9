"""Finite-volume solver for the Euler equations in 2D and 3D: MUSCL-Hancock or Godunov
by dimensional splitting (the sweeps of `reference.split_sweep`), numba-parallel over
cells.

Every step sweeps each axis with the same dt: x, y (, z) on even steps and the reverse
on odd ones, so that two steps make Strang's symmetric product where their dt agree
(they differ by the change of the CFL limit over a step): second order on smooth flow.
The step is the CFL number times dx over the largest |v_axis| + c of any cell and axis,
which keeps every sweep within its own 1D limit.
"""
import time

import numba
import numpy as np

from reference.finite_volume import BOUNDARIES, step_size
from reference.split_sweep import VARS, make_sweep

DIMS = (2, 3)
UNLIMITED = 2**62  # max_steps: run to t_end


def sweep_order(steps, axes):
    """The axes of step number `steps`, in sweep order."""
    return tuple(range(axes)) if steps % 2 == 0 else tuple(range(axes - 1, -1, -1))


def make_solver(scheme, flux="hllc", limiter="mc"):
    """Compile the time loop for one scheme, flux and limiter."""
    signal, sweep = make_sweep(scheme, flux, limiter)

    @numba.njit(parallel=True)
    def run(w0, nx, ny, nz, dx, t_end, cfl, g, bc, max_steps, steps0):
        """Advance primitive cell values w0 (5, nx ny nz) to t_end or max_steps steps,
        counting steps from steps0. Returns (w, steps, t, bad) with bad = -1 or the index
        of a cell whose density or pressure went non-positive."""
        count = nx * ny * nz
        a = w0.copy()
        b = w0.copy()
        speeds = np.empty(count)
        bad = np.zeros(count, dtype=np.int8)
        axes = 2 if nz == 1 else 3
        t = 0.0
        steps = steps0
        while t < t_end and steps - steps0 < max_steps:
            for c in numba.prange(count):
                speeds[c] = signal(c, a, g)
            dt = step_size(speeds.max(), steps, cfl, dx, t_end - t)
            lam = dt / dx
            for s in range(axes):
                axis = s if steps % 2 == 0 else axes - 1 - s
                lo, hi = bc[axis, 0], bc[axis, 1]
                for c in numba.prange(count):
                    bad[c] = sweep(c, a, b, axis, nx, ny, nz, lo, hi, lam, g)
                a, b = b, a
                if bad.max() != 0:
                    return a, steps, t, np.argmax(bad)
            t += dt
            steps += 1
        return a, steps, t, -1

    return run


_SOLVERS = {}


def check_inputs(w0, shape, cfl, boundary):
    """Validate a solve's cells, mesh shape, CFL number and per-axis boundaries; the
    boundary codes, shape (3, 2)."""
    shape = tuple(int(n) for n in shape)
    if len(shape) not in DIMS or any(n < 2 for n in shape):
        raise ValueError(f"cells = {list(shape)}: need 2 or 3 axes of at least 2 cells")
    if w0.shape != (VARS, int(np.prod(shape))):
        raise ValueError(f"w0 has shape {w0.shape}: need ({VARS}, {int(np.prod(shape))}) for cells {list(shape)}")
    if not 0.0 < cfl <= 1.0:
        raise ValueError(f"cfl = {cfl}: must be in (0, 1]")
    if len(boundary) != len(shape):
        raise ValueError(f"boundary = {boundary!r}: need a (lo, hi) pair for each of the {len(shape)} axes")
    codes = np.zeros((3, 2), dtype=np.int64)
    for axis, pair in enumerate(boundary):
        for side, name in enumerate(pair):
            if name not in BOUNDARIES:
                raise ValueError(f"boundary[{axis}] = {name!r}: must be one of {', '.join(BOUNDARIES)}")
            codes[axis, side] = BOUNDARIES[name]
        if (codes[axis, 0] == 2) != (codes[axis, 1] == 2):
            raise ValueError(f"boundary[{axis}] = {list(pair)}: periodic on both sides or neither")
    return shape + (1,) * (3 - len(shape)), codes


def solve(w0, shape, dx, t_end, gamma, scheme="muscl", flux="hllc", limiter="mc", cfl=0.9, boundary=None,
          max_steps=None, steps0=0):
    """Run the split solver on primitive cell values w0 = (rho, vx, vy, vz, p), shape
    (5, N), on a mesh of `shape` = (nx, ny[, nz]) cells of width dx, x fastest;
    boundary: a (lo, hi) pair of names per axis (default: transmissive). Stops at t_end
    or after max_steps steps. steps0: the steps a run continued here has taken (its
    start's reduced CFL and its sweeps' order go on from there). Returns dict(w, steps,
    t, wall_s, compile_s): steps this call took; wall_s times the time loop alone."""
    boundary = boundary or (("transmissive", "transmissive"),) * len(shape)
    (nx, ny, nz), codes = check_inputs(w0, shape, cfl, boundary)
    limit = UNLIMITED if max_steps is None else int(max_steps)
    key = (scheme, flux, limiter)
    compile_s = 0.0
    if key not in _SOLVERS:
        _SOLVERS[key] = make_solver(*key)
        start = time.perf_counter()
        _SOLVERS[key](np.ascontiguousarray(w0[:, :4]), 2, 2, 1, dx, 1e-30, cfl, gamma, codes, 1, 0)
        compile_s = time.perf_counter() - start
    start = time.perf_counter()
    w, steps, t, bad = _SOLVERS[key](np.ascontiguousarray(w0, dtype=np.float64), nx, ny, nz, dx, t_end, cfl, gamma,
                                     codes, limit, int(steps0))
    wall = time.perf_counter() - start
    if bad >= 0:
        raise FloatingPointError(
            f"{scheme}: non-positive density or pressure in cell {bad} at step {steps}, t = {t:.6g}")
    return {"w": w, "steps": steps - int(steps0), "t": t, "wall_s": wall, "compile_s": compile_s}
