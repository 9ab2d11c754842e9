"""Compile every kernel of a few scene variants to PTX for sm_90 (no GPU: sph.ptx supplies
the compute capability) and print {variant: {kernel: PTX}} as JSON. Used by test_ptx,
which checks the PTX; a separate process, so that its minutes of compiles on the 2-core
CI machine run beside the rest of the suite like the simulator scripts (it needs the
simulator off)."""
import json
import sys

from sph.ptx import LOOP_KERNELS, PHASE_KERNELS, kernels_ptx
from studies import scenes

# a variant is a compile of 20-60 s on 2 cores, so two carry every mode between them:
# float32 storage, continuity density and a 2D scene free along x (where open ends
# compile) and periodic along y in one; summation density, walls, every optional term
# and float64 in the other. The batch loop (about 40% of a variant's compile) runs
# block_loop, which every variant compiles in the one-block kernel, on slices of the
# concatenated cases: what it adds does not depend on the terms, so one variant compiles it.
VARIANTS = {
    "continuity-2d-free-periodic-float32": ("sod-2d", {"n": 80, "precision": "float32"}, "continuity", [], False),
    "summation-walls-every-term-float64": (
        "sod", {"n": 100, "boundary": "walls"}, "summation",
        ["adaptive-h", "pressure-energy", "viscosity-switch", "artificial-conductivity"], True),
}


def compile_variant(problem, overrides, density, extra, batch_loop):
    prob, method = scenes.method_for(problem, overrides)
    method["terms"] = method["terms"] + extra
    scene = scenes.build(prob, scenes.with_density(method, density))
    names = list(PHASE_KERNELS + LOOP_KERNELS[:2]) + (["k_batch_loop"] if batch_loop else [])
    return kernels_ptx(scene, names)


if __name__ == "__main__":
    print(json.dumps({name: compile_variant(*VARIANTS[name]) for name in sys.argv[1:] or VARIANTS}))
