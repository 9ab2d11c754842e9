"""MUSCL-Hancock and Godunov on the GPU: the bodies of `reference.finite_volume` (the
same numerics, one source) as one-thread-per-cell kernels, with the time step reduced
on the device and the host looking at the clock only every `check_every` steps."""
import math
import time

import numpy as np

if not hasattr(np, "row_stack"):  # numba-cuda 0.30 registers an overload for it on the first
    np.row_stack = np.vstack      # kernel compile; numpy 2.5 (the GPU machine's) removed it
from numba import config, cuda  # noqa: E402

from reference.finite_volume import NG, _fill_ghosts, check_inputs, make_bodies, step_size

THREADS = 128
T, DT, T_END, SMAX, STEPS, DONE, BAD = range(7)  # ctl slots (BAD: -1 or the first bad cell)
NO_BAD = 2**62


def _device(fn):
    """Under the simulator the bodies run as CPU numba functions on the wrapped arrays."""
    if not config.ENABLE_CUDASIM:
        return fn

    def call(*args):
        return fn(*(getattr(a, "_ary", a) for a in args))

    return call


def _build(scheme, flux, limiter):
    b = make_bodies(scheme, flux, limiter)
    signal, faces, interface = _device(b["signal"]), _device(b["faces"]), _device(b["interface"])
    update = _device(b["update"])
    ghosts, size = _device(_fill_ghosts), _device(step_size)

    @cuda.jit
    def k_ghosts(w, n, lo, hi, ctl):
        if cuda.grid(1) == 0 and ctl[DONE] == 0.0:
            ghosts(w, n, lo, hi)

    @cuda.jit
    def k_signal(w, g, ctl):
        best = cuda.shared.array(THREADS, dtype=np.float64)
        k = cuda.grid(1)
        t = cuda.threadIdx.x
        n = w.shape[1] - 2 * NG
        best[t] = signal(k + NG, w, g) if k < n and ctl[DONE] == 0.0 else 0.0
        cuda.syncthreads()
        width = THREADS // 2
        while width > 0:
            if t < width:
                best[t] = max(best[t], best[t + width])
            cuda.syncthreads()
            width //= 2
        if t == 0:
            cuda.atomic.max(ctl, SMAX, best[0])

    @cuda.jit
    def k_dt(cfl, dx, ctl):
        if cuda.grid(1) == 0 and ctl[DONE] == 0.0:
            ctl[DT] = size(ctl[SMAX], int(ctl[STEPS]), cfl, dx, ctl[T_END] - ctl[T])

    @cuda.jit
    def k_faces(w, face, dx, g, ctl):
        k = cuda.grid(1)
        if k < face.shape[2] and ctl[DONE] == 0.0:
            faces(k, w, face, 0.5 * ctl[DT] / dx, g)

    @cuda.jit
    def k_interface(face, flux_at, g, ctl):
        f = cuda.grid(1)
        if f < flux_at.shape[1] and ctl[DONE] == 0.0:
            interface(f, face, flux_at, g)

    @cuda.jit
    def k_update(w, flux_at, dx, g, ctl, bad):
        k = cuda.grid(1)
        if k < flux_at.shape[1] - 1 and ctl[DONE] == 0.0:
            if update(k, w, flux_at, ctl[DT] / dx, g):
                cuda.atomic.min(bad, 0, k)

    @cuda.jit
    def k_finish(ctl, bad):
        if cuda.grid(1) == 0 and ctl[DONE] == 0.0:
            ctl[T] += ctl[DT]
            ctl[STEPS] += 1.0
            ctl[SMAX] = 0.0
            if bad[0] != NO_BAD:
                ctl[BAD] = bad[0]
                ctl[DONE] = 1.0
            elif ctl[T] >= ctl[T_END]:
                ctl[DONE] = 1.0

    return k_ghosts, k_signal, k_dt, k_faces, k_interface, k_update, k_finish


_KERNELS = {}


def solve(w0, dx, t_end, gamma, scheme="muscl", flux="hllc", limiter="mc", cfl=0.9,
          boundary=("transmissive", "transmissive"), check_every=64):
    """As `finite_volume.solve`, on the GPU. Returns dict(w, steps, t, wall_s, compile_s)."""
    lo, hi = check_inputs(w0, cfl, boundary)
    key = (scheme, flux, limiter)
    compile_s = 0.0
    if key not in _KERNELS:
        start = time.perf_counter()
        _KERNELS[key] = _build(*key)
        _run(_KERNELS[key], np.ascontiguousarray(w0[:, :4] if w0.shape[1] >= 4 else w0), dx, 1e-30, cfl,
             gamma, lo, hi, 1)
        compile_s = time.perf_counter() - start
    start = time.perf_counter()
    w, steps, t, bad = _run(_KERNELS[key], np.ascontiguousarray(w0, dtype=np.float64), dx, t_end, cfl,
                            gamma, lo, hi, check_every)
    wall = time.perf_counter() - start
    if bad >= 0:
        raise FloatingPointError(
            f"{scheme}: non-positive density or pressure in cell {bad} at step {steps}, t = {t:.6g}")
    return {"w": w, "steps": steps, "t": t, "wall_s": wall, "compile_s": compile_s}



def _run(kernels, w0, dx, t_end, cfl, g, lo, hi, check_every):
    k_ghosts, k_signal, k_dt, k_faces, k_interface, k_update, k_finish = kernels
    n = w0.shape[1]
    host = np.empty((3, n + 2 * NG))
    host[:, NG:NG + n] = w0
    w = cuda.to_device(host)
    face = cuda.device_array((3, 2, n + 2))
    flux_at = cuda.device_array((3, n + 1))
    ctl_host = np.zeros(7)
    ctl_host[T_END], ctl_host[BAD] = t_end, -1.0
    ctl = cuda.to_device(ctl_host)
    bad = cuda.to_device(np.array([NO_BAD], dtype=np.int64))
    cells, faces_, fluxes = (math.ceil(m / THREADS) for m in (n, n + 2, n + 1))
    while True:
        for _ in range(check_every):
            k_ghosts[1, 1](w, n, lo, hi, ctl)
            k_signal[cells, THREADS](w, g, ctl)
            k_dt[1, 1](cfl, dx, ctl)
            k_faces[faces_, THREADS](w, face, dx, g, ctl)
            k_interface[fluxes, THREADS](face, flux_at, g, ctl)
            k_update[cells, THREADS](w, flux_at, dx, g, ctl, bad)
            k_finish[1, 1](ctl, bad)
        c = ctl.copy_to_host()
        if c[DONE] != 0.0:
            break
    out = w.copy_to_host()[:, NG:NG + n]
    return out, int(c[STEPS]), float(c[T]), int(c[BAD])
