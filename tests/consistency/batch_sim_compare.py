"""Batched scenes against the same scenes run alone through engine.run, on the CUDA
backend under numba's simulator (NUMBA_ENABLE_CUDASIM=1 set before numba is imported)
(the one-block loop, which the batch kernel runs for each case) and on the CPU: largest
relative differences per field and the step counts, as JSON. Used by
test_batch_simulator. The three cases differ in size, so in cells and steps, and in
viscosity: each reads its own parameters."""
import json

import numpy as np

from sph import batch, cuda, engine
from studies import scenes
import sim_fixes

SIZES = (70, 100, 140)
ALPHAS = (1.0, 0.8, 1.2)


def main():
    built = []
    for n, alpha in zip(SIZES, ALPHAS):
        problem, method = scenes.method_for("sod", {"n": n, "alpha": alpha})
        built.append(scenes.build(problem, method))
    for s in built:  # a handful of steps keeps the simulator quick
        s.t_end = 0.02
    together = batch.run_batch(built, check_every=4)
    out = {}
    cuda.SMALL_SCENE_LOOP = "block"  # what the batch kernel runs for each case (the grid loop: sim_compare)
    for n, s, got in zip(SIZES, built, together):
        alone = engine.run(s, backend="cuda", check_every=4)
        cpu = engine.run(s, backend="cpu", check_every=4)
        out[n] = {"steps": [cpu["steps"], alone["steps"], got["steps"]], "batch_size": got["batch_size"],
                  "blocks_per_case": got["batch_blocks_per_case"]}
        for label, ref in (("batch_vs_alone", alone), ("cuda_vs_cpu", cpu)):
            other = got if label == "batch_vs_alone" else alone
            out[n][label] = max(float(np.max(np.abs(ref["state"][k] - other["state"][k])
                                             / np.maximum(np.abs(ref["state"][k]), 1e-300)))
                                for k in ("pos", "vel", "rho", "e"))
    print(json.dumps(out))


if __name__ == "__main__":
    sim_fixes.install()
    main()
