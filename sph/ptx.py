"""A scene's CUDA kernels compiled to PTX for sm_90 without a GPU: what the tests check
compiles (the simulator runs kernels as Python and lets through what the compiler
would refuse), and what the probes count instructions in."""
import types

PHASE_KERNELS = ("k_keys", "k_density", "k_forces", "k_advance", "k_correct", "k_finish")
LOOP_KERNELS = ("k_block_loop", "k_grid_loop", "k_batch_loop")


def kernels_ptx(scene, kernels):
    """{kernel: PTX for sm_90} of a built scene's kernels, by name (PHASE_KERNELS,
    LOOP_KERNELS), typed from its initial state; the time loops with the launch bounds
    the engine gives them, the batch loop over two cases."""
    import numba.cuda.dispatcher as dispatcher
    import numpy as np
    from numba import cuda, typeof
    from sph import cuda_loops, engine, state
    host = engine.initial_state(scene)
    built = cuda_loops.build(engine.compiled_bodies(scene))
    s = state.record(host)
    stacked = state.record({k: np.stack([v] * 2) if k in state.PER_CASE else v for k, v in host.items()})
    work = cuda_loops.Work(host["keys"], host["cell_start"], s, np.zeros((0, cuda_loops.GRID_MARKS, 1), np.int64),
                           np.zeros((1, 3)), np.zeros((2, 2), np.int32))
    bounded = {"launch_bounds": (cuda_loops.SCAN_THREADS,)}
    signatures = {
        "k_block_loop": ((typeof(1), typeof(s), typeof(work)), bounded),
        "k_grid_loop": ((typeof(1), typeof(s), typeof(work)), bounded),
        # the batch loop: offsets first and the per-case fields stacked
        "k_batch_loop": ((typeof(1), typeof(host["keys"]), typeof(host["keys"]), typeof(stacked),
                          typeof(work._replace(spare=stacked))), bounded),
    }
    out = {}
    # compile_ptx asks the current device for its compute capability; there may be none
    current = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: types.SimpleNamespace(compute_capability=(9, 0))
    try:
        for name in kernels:
            args, bounds = signatures.get(name) or ((typeof(s),), {})
            out[name], _ = cuda.compile_ptx(built[name].py_func, args, cc=(9, 0), **bounds)
    finally:
        dispatcher.get_current_device = current
    return out
