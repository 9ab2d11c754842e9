"""The costly instructions in the PTX of the pair-loop kernels, counted without a GPU:
calls, FP64 divisions, reciprocals and square roots, global loads, and the line count,
for k_density and k_forces of a scene compiled for sm_90.

    PYTHONPATH=. python3 -m studies.ptx_ops [SCENE] [key=value ...]
"""
import collections
import re
import sys
import types


def counts(scene_name="sod", overrides=None):
    import numba.cuda.dispatcher as dispatcher
    from numba import cuda, typeof
    from sph import cuda as sph_cuda
    from sph import engine
    from studies import scenes
    scene = scenes.build(*scenes.method_for(scene_name, overrides or {"n": 100}))
    host = engine.initial_state(scene)
    built = dict(zip(sph_cuda.KERNEL_ARGS, sph_cuda._build(engine.compiled_bodies(scene))))
    out = {}
    # compile_ptx asks the current device for its compute capability; there may be none
    current = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: types.SimpleNamespace(compute_capability=(9, 0))
    try:
        for name in ("k_density", "k_forces"):
            types_ = tuple(typeof(host[k]) for k in sph_cuda.KERNEL_ARGS[name])
            ptx, _ = cuda.compile_ptx(built[name].py_func, types_, cc=(9, 0))
            ops = collections.Counter(m.group(1) for m in re.finditer(r"^\s+([a-z][\w.]*)", ptx, re.M))
            out[name] = {"lines": len(ptx.splitlines()),
                         **{op: n for op, n in sorted(ops.items())
                            if op.startswith(("call", "div", "rcp", "sqrt", "ld.global"))}}
    finally:
        dispatcher.get_current_device = current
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
