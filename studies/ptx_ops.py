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
    """{kernel: PTX for sm_90} of a scene's kernels; the time loops (k_block_loop,
    k_grid_loop) with the launch bounds the engine gives them."""
    import numba.cuda.dispatcher as dispatcher
    import numpy as np
    from numba import cuda, typeof
    from sph import cuda as sph_cuda
    from sph import engine
    from studies import scenes
    scene = scenes.build(*scenes.method_for(scene_name, overrides or {"n": 100}))
    host = engine.initial_state(scene)
    built = sph_cuda._build(engine.compiled_bodies(scene))
    by_name = dict(zip(sph_cuda.KERNEL_ARGS, built))
    by_name["k_block_loop"], by_name["k_grid_loop"] = built[-3], built[-2]
    loop_types = ((typeof(1),) + tuple(typeof(host[k]) for k in sph_cuda.STATE)
                  + (typeof(host["keys"]), typeof(host["cell_start"]))
                  + tuple(typeof(host[k]) for k in sph_cuda.PERMUTED))
    stamps = typeof(np.zeros((0, sph_cuda.GRID_MARKS, 1), dtype=np.int64))
    out = {}
    # compile_ptx asks the current device for its compute capability; there may be none
    current = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: types.SimpleNamespace(compute_capability=(9, 0))
    try:
        for name in kernels:
            if name == "k_block_loop":
                args, bounds = loop_types, {"launch_bounds": (sph_cuda.SCAN_THREADS,)}
            elif name == "k_grid_loop":
                args, bounds = loop_types + (stamps,), {"launch_bounds": (sph_cuda.SCAN_THREADS,)}
            else:
                args, bounds = tuple(typeof(host[k]) for k in sph_cuda.KERNEL_ARGS[name]), {}
            out[name], _ = cuda.compile_ptx(by_name[name].py_func, args, cc=(9, 0), **bounds)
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
