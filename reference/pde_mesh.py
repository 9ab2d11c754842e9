"""An independent mesh reference for smooth flows, built on py-pde.

The 1D Euler equations in conservative form, dU/dt = -dF(U)/dx (in 2D, in a periodic
box, dU/dt = -dF/dx - dG/dy: `solve_2d`), on a py-pde
`CartesianGrid`, with py-pde's compiled gradient operator (second-order central
differences, its own ghost cells: periodic, or zero-gradient for "transmissive") and
py-pde's fourth-order Runge-Kutta stepper. It shares no code with `finite_volume`, so
agreement between the two on a smooth problem is evidence for both.

Where it serves and where it cannot: central differences have no dissipation and no
limiter. On smooth periodic flow (an advected density wave) the scheme converges at
second order and matches MUSCL-Hancock to the discretisation error. At a shock it
produces Gibbs oscillations that grow until the pressure turns negative: on the Sod
tube the run stops with a named failure well before t = 0.2, at every resolution
tried (`tests/verification/test_pde_mesh.py` asserts both behaviours). Use it for
smooth problems only.

This is the one module that imports py-pde; the import is deferred to the call.
"""
import time

import numpy as np


def _rate_1d(grad, g):
    import numba

    @numba.njit
    def rate(data, t):
        """dU/dt = -dF/dx for U = (rho, rho v, E)."""
        rho, mom, en = data[0], data[1], data[2]
        v = mom / rho
        p = (g - 1.0) * (en - 0.5 * mom * v)
        out = np.empty_like(data)
        out[0] = -grad(mom)[0]
        out[1] = -grad(mom * v + p)[0]
        out[2] = -grad(v * (en + p))[0]
        return out

    return rate


def _rate_2d(grad, g):
    import numba

    @numba.njit
    def rate(data, t):
        """dU/dt = -dF/dx - dG/dy for U = (rho, rho vx, rho vy, E)."""
        rho, mx, my, en = data[0], data[1], data[2], data[3]
        vx, vy = mx / rho, my / rho
        p = (g - 1.0) * (en - 0.5 * (mx * vx + my * vy))
        out = np.empty_like(data)
        out[0] = -grad(mx)[0] - grad(my)[1]
        out[1] = -grad(mx * vx + p)[0] - grad(mx * vy)[1]
        out[2] = -grad(my * vx)[0] - grad(my * vy + p)[1]
        out[3] = -grad(vx * (en + p))[0] - grad(vy * (en + p))[1]
        return out

    return rate


def _advance(eq, state, t_end, dt_max):
    """RK4 on `state` in place to t_end in equal steps of at most dt_max: (steps, t,
    wall_s of the stepping, compile_s of the stepper)."""
    import pde
    steps = int(np.ceil(t_end / dt_max))
    start = time.perf_counter()
    stepper = pde.solvers.RungeKuttaSolver(eq, backend="numba").make_stepper(state, dt=t_end / steps)
    compile_s = time.perf_counter() - start
    start = time.perf_counter()
    t_last = stepper(state, 0.0, t_end)
    return steps, t_last, time.perf_counter() - start, compile_s


def _make_euler_pde(gamma, bc, make_rate):
    """The Euler equations as a py-pde PDE whose compiled rate `make_rate(grad, gamma)`
    builds from py-pde's gradient operator."""
    import pde

    class Euler(pde.PDEBase):
        explicit_time_dependence = False

        def evolution_rate(self, state, t=0.0):
            rate = state.copy()
            rate.data[:] = self._rate_function(state)(state.data, t)
            return rate

        def _rate_function(self, state):
            return make_rate(state.grid.make_operator("gradient", bc=bc, backend="numba"), gamma)

        def make_evolution_rate(self, state, backend):
            return self._rate_function(state)

    return Euler()


def solve_2d(w0, domain, t_end, gamma, cfl=0.4):
    """The 2D Euler equations in a periodic box domain^2 on py-pde: primitive cell values
    w0 = (rho, vx, vy, p), shape (4, nx, nx), indexed [x, y]. Returns dict(w, steps, t,
    wall_s, compile_s), w in the same layout."""
    import pde

    n = w0.shape[1]
    if w0.shape != (4, n, n) or n < 2:
        raise ValueError(f"w0 has shape {w0.shape}: need (4, n, n) with n >= 2")
    grid = pde.CartesianGrid([list(domain)] * 2, [n, n], periodic=True)
    rho, vx, vy, p = w0
    conserved = (rho, rho * vx, rho * vy, p / (gamma - 1.0) + 0.5 * rho * (vx * vx + vy * vy))
    state = pde.FieldCollection([pde.ScalarField(grid, q) for q in conserved])
    eq = _make_euler_pde(gamma, "periodic", _rate_2d)
    dx = (domain[1] - domain[0]) / n
    smax = float(np.max(np.maximum(np.abs(vx), np.abs(vy)) + np.sqrt(gamma * p / rho)))
    steps, t_last, wall, compile_s = _advance(eq, state, t_end, cfl * dx / smax)
    rho, mx, my, en = state.data
    vx, vy = mx / rho, my / rho
    w = np.array([rho, vx, vy, (gamma - 1.0) * (en - 0.5 * (mx * vx + my * vy))])
    if not np.all(np.isfinite(w)) or np.any(w[0] <= 0.0) or np.any(w[3] <= 0.0):
        raise FloatingPointError(f"pde: non-positive or non-finite state by t = {t_end:.6g} (2D, {n}^2 cells)")
    return {"w": w, "steps": steps, "t": float(t_last), "wall_s": wall, "compile_s": compile_s}


def solve(w0, domain, t_end, gamma, cfl=0.4, boundary="periodic"):
    """Advance primitive cell values w0 = (rho, v, p), shape (3, n), on `domain` to t_end.

    Returns dict(w, steps, t, wall_s, compile_s) like `finite_volume.solve`."""
    import pde

    n = w0.shape[1]
    if n < 2:
        raise ValueError(f"cells = {n}: need at least 2")
    periodic = boundary == "periodic"
    if boundary not in ("periodic", "transmissive"):
        raise ValueError(f"boundary = {boundary!r}: the py-pde solver supports periodic and transmissive")
    grid = pde.CartesianGrid([list(domain)], [n], periodic=periodic)
    bc = "periodic" if periodic else {"derivative": 0}
    rho, v, p = w0
    fields = [pde.ScalarField(grid, q) for q in (rho, rho * v, p / (gamma - 1.0) + 0.5 * rho * v * v)]
    state = pde.FieldCollection(fields)
    eq = _make_euler_pde(gamma, bc, _rate_1d)
    dx = (domain[1] - domain[0]) / n
    smax = float(np.max(np.abs(v) + np.sqrt(gamma * p / rho)))
    steps, t_last, wall, compile_s = _advance(eq, state, t_end, cfl * dx / smax)
    final = state
    rho, mom, en = final.data
    v = mom / rho
    w = np.array([rho, v, (gamma - 1.0) * (en - 0.5 * mom * v)])
    if not np.all(np.isfinite(w)) or np.any(w[0] <= 0.0) or np.any(w[2] <= 0.0):
        bad = int(np.argmax(~np.isfinite(w).all(axis=0) | (w[0] <= 0.0) | (w[2] <= 0.0)))
        raise FloatingPointError(f"pde: non-positive or non-finite state in cell {bad} by t = {t_end:.6g}")
    return {"w": w, "steps": steps, "t": float(t_last), "wall_s": wall, "compile_s": compile_s}
