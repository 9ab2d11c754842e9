"""What the host spends launching one kernel on the step's state records, as numba-cuda
launches it (typing and flattening every array of the records at each call) and with the
arguments flattened once and the launch repeated (numba-cuda's own internals: a probe of
whether building that into the engine would pay, not engine code).

    PYTHONPATH=. python3 -m probes.launch_cost [N]

The 1D bench scene at N particles (1e5 unless given: small enough that the card's
work on a launch hides nothing of the host's), with the sort in place: its gather
takes two records and, the keys being in order, exits at once, so its launch is all host;
the density pass takes one record and does its work. Prints one JSON line:
microseconds a launch for each (median of 5 rounds of 200 launches), and whether the
density from the repeated launch equals the normal one bit for bit."""
import json
import statistics
import sys
import time

import numpy as np
from numba import cuda
from numba.cuda import dispatcher as D

from sph import cuda as sph_cuda, engine
from sph.cuda_sort import THREADS, _gather
from studies.bench import step as B

ROUNDS, LAUNCHES = 5, 200


def flattened_once(disp, griddim, blockdim, args):
    """A function that launches disp[griddim, blockdim](*args) again on the same arguments."""
    lc = disp[griddim, blockdim]
    lc(*args)  # compiles, and checks the arguments as the engine launches them
    kern = disp.overloads[tuple(disp.typeof_pyval(a) for a in args)]
    kernelargs, retr = [], []
    for t, v in zip(kern.argument_types, args):
        kern._prepare_args(t, v, lc.stream, retr, kernelargs)
    coop = {"is_cooperative": False} if D.CUDA_CORE_GE_1_0 else {"cooperative_launch": False}
    config = D.LaunchConfig(grid=lc.griddim, block=lc.blockdim, shmem_size=0, **coop)
    kernel = kern._codelibrary.get_cufunc().kernel
    return lambda: D.launch(lc.stream, config, kernel, *kernelargs)


def per_launch_us(go):
    rounds = []
    for _ in range(ROUNDS):
        cuda.synchronize()
        t0 = time.perf_counter()
        for _ in range(LAUNCHES):
            go()
        cuda.synchronize()
        rounds.append((time.perf_counter() - t0) / LAUNCHES * 1e6)
    return statistics.median(rounds), min(rounds), max(rounds)


def main():
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 100_000
    scene = B.scene_at(n, "float64", 1)
    be = sph_cuda.CudaBackend(engine.compiled_bodies(scene), scene.n)
    be.in_place = True
    be.load(B._host_state(scene))
    be.init()
    be.loop = "phases"
    be.run_steps(3)
    cuda.synchronize()
    b = sph_cuda._blocks(be.n)
    g_args = (be.order, be.moved, be.rec.ctl, sph_cuda.bare(be.rec), sph_cuda.bare(be.spare))
    d_args = (sph_cuda.bare(be.rec),)
    out = {"particles": scene.n, "device": be.device}
    for name, disp, args in (("gather", _gather, g_args), ("density", be.k_density, d_args)):
        again = flattened_once(disp, b, THREADS, args)
        out[name] = {"numba_us": per_launch_us(lambda: disp[b, THREADS](*args)),
                     "flattened_once_us": per_launch_us(again)}
    # each from rho = 0, so a repeated launch that did nothing would not pass
    disp, zero = be.k_density, np.zeros(be.n)
    again = flattened_once(disp, b, THREADS, d_args)
    be.rec.rho.copy_to_device(zero)
    disp[b, THREADS](*d_args)
    normal = be.rec.rho.copy_to_host()
    be.rec.rho.copy_to_device(zero)
    again()
    out["density_same"] = bool(np.array_equal(normal, be.rec.rho.copy_to_host()))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
