"""The 2D/3D split solver on the GPU: the sweeps of `reference.split_sweep` (the CPU
loop's numerics, one source), a thread a cell, the step size reduced on the device. A
step is 2 + axes + 1 launches (the signal speed's maximum, the step size, one sweep an
axis, the step's close); the host looks at the clock every `check_every` steps. The
sweeps alternate between two arrays; the close records which holds the newest state,
since the launches after the last step find the run done and leave both alone."""
import math
import time

import numpy as np

from reference import finite_volume_cuda as fv1
from numba import cuda  # noqa: E402  (after finite_volume_cuda's numpy shim)
from reference.finite_volume import step_size
from reference.finite_volume_nd import UNLIMITED, check_inputs, sweep_order
from reference.split_sweep import make_sweep

THREADS = fv1.THREADS
T, DT, T_END, SMAX, STEPS, DONE, BAD = range(7)
NEWEST, MAX_STEPS = 7, 8  # ctl slots past the 1D solver's: the array with the newest state, the step limit
NO_BAD = fv1.NO_BAD


def _build(scheme, flux, limiter):
    signal, sweep = (fv1._device(f) for f in make_sweep(scheme, flux, limiter))
    size = fv1._device(step_size)

    @cuda.jit
    def k_signal(w, g, ctl):
        best = cuda.shared.array(THREADS, dtype=np.float64)
        c = cuda.grid(1)
        t = cuda.threadIdx.x
        best[t] = signal(c, w, g) if c < w.shape[1] and ctl[DONE] == 0.0 else 0.0
        fv1._tree_max(best, t)
        if t == 0:
            cuda.atomic.max(ctl, SMAX, best[0])

    @cuda.jit
    def k_dt(cfl, dx, ctl):
        if cuda.grid(1) == 0 and ctl[DONE] == 0.0:
            ctl[DT] = size(ctl[SMAX], int(ctl[STEPS]), cfl, dx, ctl[T_END] - ctl[T])

    @cuda.jit
    def k_sweep(w, out, axis, nx, ny, nz, lo, hi, dx, g, ctl, bad):
        c = cuda.grid(1)
        if c < w.shape[1] and ctl[DONE] == 0.0:
            if sweep(c, w, out, axis, nx, ny, nz, lo, hi, ctl[DT] / dx, g):
                cuda.atomic.min(bad, 0, c)

    @cuda.jit
    def k_finish(ctl, bad, newest):
        if cuda.grid(1) == 0 and ctl[DONE] == 0.0:
            ctl[T] += ctl[DT]
            ctl[STEPS] += 1.0
            ctl[SMAX] = 0.0
            ctl[NEWEST] = newest
            if bad[0] != NO_BAD:
                ctl[BAD] = bad[0]
                ctl[DONE] = 1.0
            elif ctl[T] >= ctl[T_END] or ctl[STEPS] >= ctl[MAX_STEPS]:
                ctl[DONE] = 1.0

    return k_signal, k_dt, k_sweep, k_finish


_KERNELS = {}


def solve(w0, shape, dx, t_end, gamma, scheme="muscl", flux="hllc", limiter="mc", cfl=0.9, boundary=None,
          max_steps=None, steps0=0, check_every=32):
    """As `finite_volume_nd.solve`, on the GPU. Returns dict(w, steps, t, wall_s,
    compile_s): wall_s times the time loop, the copies to and from the card outside it."""
    boundary = boundary or (("transmissive", "transmissive"),) * len(shape)
    dims, codes = check_inputs(w0, shape, cfl, boundary)
    limit = UNLIMITED if max_steps is None else int(max_steps)
    key = (scheme, flux, limiter)
    compile_s = 0.0
    if key not in _KERNELS:
        start = time.perf_counter()
        _KERNELS[key] = _build(*key)
        _run(_KERNELS[key], np.ascontiguousarray(w0[:, :4]), (2, 2, 1), dx, 1e-30, cfl, gamma, codes, 1, 0, 1)
        compile_s = time.perf_counter() - start
    w, steps, t, bad, wall = _run(_KERNELS[key], np.ascontiguousarray(w0, dtype=np.float64), dims, dx, t_end, cfl,
                                  gamma, codes, limit, int(steps0), check_every)
    if bad >= 0:
        raise FloatingPointError(
            f"{scheme}: non-positive density or pressure in cell {bad} at step {steps}, t = {t:.6g}")
    return {"w": w, "steps": steps - int(steps0), "t": t, "wall_s": wall, "compile_s": compile_s}


def _run(kernels, w0, dims, dx, t_end, cfl, g, codes, max_steps, steps0, check_every):
    k_signal, k_dt, k_sweep, k_finish = kernels
    nx, ny, nz = dims
    axes = 2 if nz == 1 else 3
    arrays = (cuda.to_device(w0), cuda.device_array_like(w0))
    ctl_host = np.zeros(9)
    ctl_host[T_END], ctl_host[BAD] = t_end, -1.0
    ctl_host[STEPS], ctl_host[MAX_STEPS] = float(steps0), float(steps0 + max_steps)
    ctl = cuda.to_device(ctl_host)
    bad = cuda.to_device(np.array([NO_BAD], dtype=np.int64))
    blocks = math.ceil(w0.shape[1] / THREADS)
    launched = steps0  # the device's step count while it runs: each launch of a done run does nothing
    current = 0
    cuda.synchronize()
    start = time.perf_counter()
    while True:
        for _ in range(check_every):
            k_signal[blocks, THREADS](arrays[current], g, ctl)
            k_dt[1, 1](cfl, dx, ctl)
            for axis in sweep_order(launched, axes):
                k_sweep[blocks, THREADS](arrays[current], arrays[1 - current], axis, nx, ny, nz,
                                         codes[axis, 0], codes[axis, 1], dx, g, ctl, bad)
                current = 1 - current
            k_finish[1, 1](ctl, bad, current)
            launched += 1
        c = ctl.copy_to_host()
        if c[DONE] != 0.0:
            break
    wall = time.perf_counter() - start
    out = arrays[int(c[NEWEST])].copy_to_host()
    return out, int(c[STEPS]), float(c[T]), int(c[BAD]), wall
