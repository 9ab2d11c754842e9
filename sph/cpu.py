"""CPU backend: the bodies in numba `prange` loops, the whole time loop compiled.

Parallel even for small scenes: on a 2-core machine the seed scene (800 particles, 306
steps) runs 1.4x faster on both threads than on one, alone; beside other busy processes
one thread is far faster, and `sph.threads` chooses between them as the loop runs. The
sort returns early when the cell keys already come out in order (most steps in 1D).

Compile time is most of a short run's cost (each test, each CLI call, each dask worker
compiles), so the sort's helpers avoid what numba compiles slowly: slice assignment
(`a[:] = b` compiles its shape-mismatch error path, ~1.2 s a use) and np.argsort's
mergesort (~3 s); a counting sort over the cells, stable like the mergesort, gives the
same order. `jit_cache` keeps a scene's compiled loops on disk for later processes.

The bodies take the particle index as uint64: a prange loop's index is unsigned inside
its parallel loop but signed when the caller is first typed, so without the cast every
body would compile twice per scene specification."""
from collections import namedtuple

import numba
import numpy as np

from sph import jit_cache
from sph.state import DONE, DT_MIN, FROZEN, PERMUTED, STEPS, make_move, record
from sph.step import ended, make_step_plan
from sph.threads import ThreadChoice

# what the CPU's phases work in beside the state: the sort's spare copy of the carried
# fields, and each particle's failure code of the correction
Work = namedtuple("Work", ("spare", "codes"))


_move = make_move(numba.njit(inline="always"))


@numba.njit
def _sort_by_keys(s, spare):
    """The cell lists from the keys, and the carried fields in key order. Independent of
    the scene's terms, so compiled once per process (per precision and dimension), not
    per scene."""
    keys, cell_start, cell_count = s.keys, s.cell_start, s.cell_count
    n = keys.size
    for cell in range(cell_count.size):
        cell_count[cell] = 0
    for i in range(n):
        cell_count[keys[i]] += 1
    total = 0
    for cell in range(cell_count.size):
        cell_start[cell] = total
        total += cell_count[cell]
    for i in range(n - 1):  # in 1D particles seldom change cells out of order: skip the identity
        if keys[i] > keys[i + 1]:
            break
    else:
        return
    order = np.empty(n, dtype=np.int64)  # a counting sort, stable as a mergesort
    slot = cell_start.copy()
    for i in range(n):
        order[slot[keys[i]]] = i
        slot[keys[i]] += 1
    for k in range(n):
        _move(k, order[k], s, spare)
    for k in range(n):
        _move(k, k, spare, s)


def phases(bodies):
    """The step's phases as the CPU runs them: each particle's body in a prange loop."""
    cell_of, density, forces, advance, correct, finish = (
        bodies[k] for k in ("cell_of", "density", "forces", "advance", "correct", "finish"))
    jit = numba.njit(inline="always")  # into the time loop, compiled parallel: one compile of its prange loops

    @jit
    def advance_all(step, s, w):
        for i in numba.prange(s.pid.size):
            advance(np.uint64(i), s)

    @jit
    def sort(step, s, w):
        """Stable sort by cell (ties keep the current order), as the CUDA counting sort."""
        if s.ctl[DONE] != 0.0:
            return
        keys = s.keys  # a prange loop loses stores made through a record's field (numba 0.68)
        for i in numba.prange(keys.size):
            keys[i] = cell_of(np.uint64(i), s)
        _sort_by_keys(s, w.spare)

    @jit
    def density_all(step, s, w):
        for i in numba.prange(s.pid.size):
            density(np.uint64(i), s)

    @jit
    def forces_all(step, s, w):
        n = s.pid.size
        for i in numba.prange(n):
            forces(np.uint64(i), s)
        dt_min = np.inf
        for i in range(n):
            if s.kind[i] != FROZEN:
                dt_min = min(dt_min, s.dt_i[i])
        s.ctl[DT_MIN] = dt_min

    @jit
    def correct_all(step, s, w):
        n = s.pid.size
        codes = w.codes
        for i in numba.prange(n):
            codes[i] = correct(np.uint64(i), s)
        for i in range(n):
            if codes[i] != 0:
                s.fail[0] = min(s.fail[0], codes[i])

    @jit
    def close(step, s, w):
        finish(s.ctl, s.fail)

    return {"advance": advance_all, "sort": sort, "density": density_all, "forces": forces_all,
            "correct": correct_all, "finish": close, "done": jit(ended)}


def build(bodies):
    """Compile (rates, time_loop) for one set of bodies (sph.step)."""
    rates, time_loop = make_step_plan(numba.njit(parallel=True, error_model="numpy"), phases(bodies), bodies["continuity"])
    for compiled in (rates, time_loop):
        jit_cache.install(compiled, bodies["spec"])
    return rates, time_loop


class CpuBackend:
    name = "cpu"
    loop = "cpu"

    def __init__(self, bodies, n, threads="adaptive"):
        self.policy = threads
        self.threads = ThreadChoice(threads)
        self.device = f"cpu ({numba.config.NUMBA_NUM_THREADS} threads)"
        if "cpu" not in bodies:  # compiled once per scene specification, reused by later runs
            bodies["cpu"] = build(bodies)
        self._rates, self._loop = bodies["cpu"]

    def load(self, host):
        self.s = {k: np.array(v, copy=True) for k, v in host.items()}
        self.record = record(self.s)
        spare = record({**self.s, **{k: np.empty_like(self.s[k]) for k in PERMUTED}})
        self.work = Work(spare, np.zeros(self.s["pid"].size, dtype=np.int64))
        self.threads = ThreadChoice(self.policy)  # a run's own speeds: not the compiling warm-up's

    def init(self):
        self._rates(0, self.record, self.work)
        self._loop(0, self.record, self.work)  # no step: the loop's closing finish alone

    def run_steps(self, steps):
        self.threads.run(lambda k: self._loop(k, self.record, self.work), steps, lambda: self.s["ctl"][STEPS])

    def control(self):
        return self.s["ctl"].copy(), self.s["fail"].copy()

    def set_control(self, ctl):
        self.s["ctl"][:] = ctl

    def checkpoint(self):
        return {k: v.copy() for k, v in self.s.items()}

    def fetch(self, names, source=None):
        source = source or self.s
        return {k: np.array(source[k], copy=True) for k in names}

    def synchronize(self):
        pass
