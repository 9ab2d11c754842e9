"""The 2D batch sweep's speed-up alone, for a short card call: `bench-batch --dim 2`'s
cases one after another and batched (three batches), without the host CPU's run and
its compile, printed as it goes. Run from the repo root: python3 probes/batch_speed.py [CASES [N]]."""
import sys
import time

import numpy as np

from sph import batch, engine
from studies.bench import batch as sweep


def main(count=32, n=None):
    start = time.time()
    built = [scene for _, scene in sweep.cases(2, count, n)]
    engine.run(built[0], backend="cuda")
    batch.run_batch(built[:2])
    print(f"compiled in {time.time() - start:.1f} s", flush=True)
    alone = [engine.run(s, backend="cuda") for s in built]
    sequential = sum(a["wall_s"] for a in alone)
    print(f"{count} cases of {built[0].n} particles, {min(a['steps'] for a in alone)}-"
          f"{max(a['steps'] for a in alone)} steps: one after another {sequential:.4f} s "
          f"(loop {alone[0]['loop']})", flush=True)
    for _ in range(3):
        together = batch.run_batch(built)
        wall = together[0]["batch_wall_s"]
        print(f"batched {wall:.4f} s, {together[0]['batch_blocks_per_case']} blocks a case: "
              f"{sequential / wall:.2f}x", flush=True)
    diff = max(float(np.max(np.abs(a["state"]["rho"] - b["state"]["rho"])) / np.max(a["state"]["rho"]))
               for a, b in zip(alone, together))
    print(f"largest batched difference from a lone run: {diff:.1e} of the run's largest density", flush=True)


if __name__ == "__main__":
    main(*[int(a) for a in sys.argv[1:3]])
