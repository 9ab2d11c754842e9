"""The costly instructions in the PTX of the pair-loop kernels, counted without a GPU:
calls, FP64 divisions, reciprocals and square roots, global loads, and the line count,
for k_density and k_forces of a scene compiled for sm_90.

    PYTHONPATH=. python3 -m studies.ptx_ops [SCENE] [key=value ...]
"""
import collections
import re
import sys
import types


def scene_ptx(scene_name="sod", overrides=None, kernels=("k_density", "k_forces")):
    """{kernel: PTX for sm_90} of a catalog scene's kernels (see kernels_ptx)."""
    from studies import scenes
    return kernels_ptx(scenes.build(*scenes.method_for(scene_name, overrides or {"n": 100})), kernels)


def kernels_ptx(scene, kernels):
    """{kernel: PTX for sm_90} of a built scene's kernels, by name (sph.cuda.KERNEL_ARGS,
    k_block_loop, k_grid_loop, k_batch_loop), typed from its initial state; the time
    loops with the launch bounds the engine gives them, the batch loop over two cases."""
    import numba.cuda.dispatcher as dispatcher
    import numpy as np
    from numba import cuda, typeof
    from sph import batch
    from sph import cuda as sph_cuda
    from sph import engine
    host = engine.initial_state(scene)
    built = sph_cuda._build(engine.compiled_bodies(scene))
    # the loops take steps, the state, order and cursor, the spares
    loop_types = ((typeof(1),) + tuple(typeof(host[k]) for k in sph_cuda.STATE)
                  + (typeof(host["keys"]), typeof(host["cell_start"]))
                  + tuple(typeof(host[k]) for k in sph_cuda.PERMUTED))
    stacked = {k: np.stack([host[k]] * 2) for k in batch.PER_CASE}
    bounded = {"launch_bounds": (sph_cuda.SCAN_THREADS,)}
    signatures = {
        "k_block_loop": (loop_types, bounded),
        "k_grid_loop": (loop_types + (typeof(np.zeros((0, sph_cuda.GRID_MARKS, 1), dtype=np.int64)),), bounded),
        # the batch loop: offsets first and the per-case arrays stacked
        "k_batch_loop": ((typeof(1), typeof(host["keys"]), typeof(host["keys"]))
                         + tuple(typeof(stacked.get(k, host[k])) for k in sph_cuda.STATE)
                         + loop_types[1 + len(sph_cuda.STATE):], bounded),
    }
    out = {}
    # compile_ptx asks the current device for its compute capability; there may be none
    current = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: types.SimpleNamespace(compute_capability=(9, 0))
    try:
        for name in kernels:
            args, bounds = signatures.get(name) or (tuple(typeof(host[k]) for k in sph_cuda.KERNEL_ARGS[name]), {})
            out[name], _ = cuda.compile_ptx(built[name].py_func, args, cc=(9, 0), **bounds)
    finally:
        dispatcher.get_current_device = current
    return out


def counts(scene_name="sod", overrides=None):
    out = {}
    for name, ptx in scene_ptx(scene_name, overrides).items():
        ops = collections.Counter(m.group(1) for m in re.finditer(r"^\s+([a-z][\w.]*)", ptx, re.M))
        out[name] = {"lines": len(ptx.splitlines()),
                     **{op: n for op, n in sorted(ops.items())
                        if op.startswith(("call", "div", "rcp", "sqrt", "ld.global"))}}
    return out


if __name__ == "__main__":
    from studies.errors import InputError
    from studies.scenes import parse_set
    args = sys.argv[1:]
    name = args.pop(0) if args and "=" not in args[0] else "sod"
    try:
        result = counts(name, parse_set(args) if args else None)
    except InputError as err:
        print(f"ptx_ops: {err}", file=sys.stderr)
        sys.exit(2)
    for kernel, ops in result.items():
        print(kernel, "  ".join(f"{k} {v}" for k, v in ops.items()))
