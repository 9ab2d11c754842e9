"""How far two CPU runs of a scene drift apart from one unit in the last place: the
second run's velocity of one free particle is raised by 2^-52 of itself, and the final
fields' largest difference over each field's largest value is printed, the measure
probes.gpu_check applies to CUDA against the CPU twin. Where a scene carries round-off
this far, a CUDA run that sums its pairs in another order cannot agree more closely.

    PYTHONPATH=. python3 -m probes.twin_sensitivity SCENE N"""

import numpy as np

from sph import engine
from studies import scenes
from studies.io.errors import InputError, script


def main(argv):
    if len(argv) != 2:
        raise InputError("usage: python -m probes.twin_sensitivity SCENE N")
    try:
        n = int(argv[1])
    except ValueError:
        raise InputError(f"N = {argv[1]!r}: must be an integer") from None
    problem, method = scenes.method_for(argv[0], {"n": n})
    a, b = scenes.build(problem, method), scenes.build(problem, method)
    still = np.zeros(b.n, bool) if b.held is None else b.held
    free = np.flatnonzero(~still)
    k = free[len(free) // 2]
    axis = b.dim - 1
    b.vel[axis, k] = b.vel[axis, k] * (1.0 + 2.0**-52) if b.vel[axis, k] != 0.0 else 1e-300
    ra, rb = engine.run(a, backend="cpu"), engine.run(b, backend="cpu")
    print(f"{argv[0]} n = {n}: {a.n} particles, {ra['steps']} and {rb['steps']} steps; one ulp in particle {k}'s "
          f"velocity along axis {axis}")
    for field in ("pos", "vel", "rho", "e", "S"):
        x, y = ra["state"][field], rb["state"][field]
        if x.size:
            print(f"  {field}: max |b - a| / max |a| = {float(np.max(np.abs(x - y)) / (np.max(np.abs(x)) or 1.0)):.2e}")


if __name__ == "__main__":
    script(main)
