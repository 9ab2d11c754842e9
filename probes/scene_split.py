"""A named scene's step on the card, phase by phase (launched per phase, CUDA events):
what the bench's Sedov box times, for the scenes whose kernels differ from it (a liquid's
or a solid's terms). Prints one JSON object: particles, the medians over `repeats` of
ms a step by phase, and the whole step's median, min and max.

    PYTHONPATH=. python3 -m probes.scene_split SCENE N [STEPS] [REPEATS]"""
import json
import statistics
import sys

from sph import engine
from sph.state import STEPS
from studies import scenes


def main(name, n, steps=10, repeats=5):
    from sph.cuda import CudaBackend
    problem, method = scenes.method_for(name, {"n": n})
    scene = scenes.build(problem, method, name)
    be = CudaBackend(engine.compiled_bodies(scene), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    be.loop = "phases"
    be.run_steps(2)
    be.synchronize()
    whole = [be.time_steps(steps) / steps for _ in range(repeats)]
    phases = {}
    for _ in range(repeats):
        for k, v in be.profile(steps).items():
            phases.setdefault(k, []).append(statistics.median(v))
    ctl, fail = be.control()
    return {"scene": name, "n": n, "particles": scene.n, "ms_per_step": statistics.median(whole),
            "ms_per_step_min": min(whole), "ms_per_step_max": max(whole),
            "phase_ms": {k: statistics.median(v) for k, v in phases.items()},
            "steps_run": int(ctl[STEPS]), "fail": int(fail[0]), "device": be.device}


if __name__ == "__main__":
    args = sys.argv[1:]
    print(json.dumps(main(args[0], int(args[1]), *(int(a) for a in args[2:]))))
