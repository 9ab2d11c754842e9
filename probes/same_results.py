"""Whether two source trees give the same results bit for bit: each scene named runs on
the CPU in this tree and its final state is written to (or, where the file is there,
compared with) a .npz per scene in FOLDER. Run it once in each tree, from that tree's
root (`python -m` puts the working directory first on sys.path, ahead of PYTHONPATH, so
run from another folder it would import that folder's sph/):

    cd BEFORE && PYTHONPATH=. python3 -m probes.same_results FOLDER SCENE[:key=value,...] ...
    cd AFTER && PYTHONPATH=. python3 -m probes.same_results FOLDER SCENE[:key=value,...] ...

The second run prints, per scene, the steps of both and the fields that differ (with
their largest |b - a|), or `identical`."""
import sys
from pathlib import Path

import numpy as np

from sph import engine
from studies import scenes

FIELDS = ("pos", "vel", "rho", "e", "p", "h", "S", "eps_p")


def parse(spec):
    name, _, rest = spec.partition(":")
    over = {}
    for pair in filter(None, rest.split(",")):
        key, value = pair.split("=", 1)
        over[key] = int(value) if key == "n" else float(value)
    return name, over


def main(folder, specs):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for spec in specs:
        name, over = parse(spec)
        problem, method = scenes.method_for(name, over)
        out = engine.run(scenes.build(problem, method, name), backend="cpu")
        state = {k: np.asarray(out["state"][k]) for k in FIELDS if k in out["state"]}
        state["steps"] = np.array(out["steps"])
        path = folder / (spec.replace(":", "_").replace(",", "_").replace("=", "") + ".npz")
        if not path.exists():
            np.savez(path, **state)
            print(f"{spec}: {out['steps']} steps, written")
            continue
        before = np.load(path)
        diffs = {k: float(np.max(np.abs(state[k] - before[k]))) for k in FIELDS
                 if k in state and state[k].size and not np.array_equal(state[k], before[k])}
        print(f"{spec}: steps {int(before['steps'])} and {out['steps']}:", diffs or "identical", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
