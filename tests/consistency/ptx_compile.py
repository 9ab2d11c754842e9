"""Compile every kernel of a few scene variants to PTX for sm_90 (no GPU: sph.ptx supplies
the compute capability) and print {variant: {kernel: PTX}} as JSON. Used by test_ptx,
which checks the PTX; a separate process, so that its 80-90 s of compiles on the 2-core
CI machine run beside the rest of the suite like the simulator scripts (it needs the
simulator off)."""
import json
import sys

from sph.ptx import LOOP_KERNELS, PHASE_KERNELS, kernels_ptx
from studies import scenes

# every optional term in one variant, float32 storage in another: a variant is a
# compile of 20-45 s on 2 cores. The batch loop (about 40% of a variant's compile) runs
# block_loop, which every variant compiles in the one-block kernel, on slices of the
# concatenated cases: what it adds does not depend on the terms, so one variant compiles it.
VARIANTS = {
    "summation-buffer-float64": ("summation", "buffer", [], "float64", False),
    "continuity-periodic-float32": ("continuity", "periodic", [], "float32", False),
    "summation-walls-every-term-float64": (
        "summation", "walls", ["adaptive-h", "pressure-energy", "viscosity-switch", "artificial-conductivity"],
        "float64", True),
}


def compile_variant(density, boundary, extra, precision, batch_loop):
    problem = "density-wave" if boundary == "periodic" else "sod"
    prob, method = scenes.method_for(problem, {"n": 100, "boundary": boundary, "precision": precision})
    method["terms"] = method["terms"] + extra
    scene = scenes.build(prob, scenes.with_density(method, density))
    names = list(PHASE_KERNELS + LOOP_KERNELS[:2]) + (["k_batch_loop"] if batch_loop else [])
    return kernels_ptx(scene, names)


if __name__ == "__main__":
    print(json.dumps({name: compile_variant(*VARIANTS[name]) for name in sys.argv[1:] or VARIANTS}))
