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

"""
from collections import namedtuple

import numba
import numpy as np

from sph import jit_cache
from sph.state import DONE, DT_MIN, FROZEN, PERMUTED, STEPS, make_move, record
from sph.step import ended, make_step_plan
from sph.threads import ThreadChoice

_move = make_move(numba.njit(inline="always"))


@numba.njit
def _sort_by_keys(s, w):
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
    order, slot = w.order, w.slot  # a counting sort, stable as a mergesort
    for cell in range(cell_count.size):
        slot[cell] = cell_start[cell]
    for i in range(n):
        order[slot[keys[i]]] = i
        slot[keys[i]] += 1
    for k in range(n):
        _move(k, order[k], s, w.spare)
    for k in range(n):
        _move(k, k, w.spare, s)


# what the phases work in beside the state: the sort's spare copy of the carried fields,
# the number of shares a phase cuts the particles into, one a thread, set before each
# call (jitted code that asks numba for the thread count cannot be cached on disk), and
# the sort's order and cell cursors (made here: the loops are compiled without numba's
# reference counting, which an allocation needs)
Work = namedtuple("Work", ("spare", "shares", "order", "slot"))


def make_work(host):
    """The Work for the state `host` (a dict of its arrays)."""
    return Work(record({**host, **{k: np.empty_like(host[k]) for k in PERMUTED}}), np.ones(1, dtype=np.int64),
                np.empty(host["keys"].size, dtype=np.int64), np.empty(host["cell_start"].size, dtype=np.int64))


def _shares(body):
    """A phase that runs body(lo, hi, s) on each share of the particles. (A prange loop
    loses stores made through a record's field, numba 0.68: the stores are the body's.)"""
    @numba.njit(inline="always")
    def phase(step, s, w):
        n = s.pid.size
        shares = w.shares[0]
        size = (n + shares - 1) // shares
        for k in numba.prange(shares):
            body(k * size, min(n, (k + 1) * size), s)
    return phase


def phases(bodies):
    """The step's phases as the CPU runs them: the bodies on each thread's share."""
    keys, density, forces, advance, correct, finish = (
        bodies[k] for k in ("keys", "density", "forces", "advance", "correct", "finish"))
    jit = numba.njit(inline="always")  # into the time loop, compiled parallel: one compile of its prange loops
    keys_all, forces_all, correct_all = _shares(keys), _shares(forces), _shares(correct)

    @jit
    def sort(step, s, w):
        """Stable sort by cell (ties keep the current order), as the CUDA counting sort."""
        if s.ctl[DONE] != 0.0:
            return
        keys_all(step, s, w)
        _sort_by_keys(s, w)

    @jit
    def forces_and_limit(step, s, w):
        forces_all(step, s, w)
        dt_min = np.inf
        for i in range(s.pid.size):
            if s.kind[i] != FROZEN:
                dt_min = min(dt_min, s.dt_i[i])
        s.ctl[DT_MIN] = dt_min

    @jit
    def correct_and_check(step, s, w):
        correct_all(step, s, w)
        for i in range(s.pid.size):
            if s.code[i] != 0:
                s.fail[0] = min(s.fail[0], s.code[i])

    @jit
    def close(step, s, w):
        finish(s.ctl, s.fail)

    return {"advance": _shares(advance), "sort": sort, "density": _shares(density), "forces": forces_and_limit,
            "correct": correct_and_check, "finish": close, "done": jit(ended)}


# numba pops the options from the dict it is given: a copy each build
PRANGE_ONLY = {"prange": True, "comprehension": False, "reduction": False, "inplace_binop": False, "setitem": False,
               "numpy": False, "stencil": False, "fusion": False}


def build(bodies):
    """(rates, time_loop, settle) for one set of bodies (sph.step); settle(ctl, fail) is the
    step's close alone, what time_loop(0) does, so that a first rates need not compile the
    time loop (a third of a scene's compile, which tests of one evaluation do not use). It
    takes the two arrays the close reads, not the state: a wrapper that unboxes the whole
    record from Python took ~1 s of compile. Each compiles at its first call."""
    # the bodies' arithmetic model; of numba's parallel passes only prange: the loops have
    # no array expressions for the others to convert, and they cost compile time
    jit = numba.njit(parallel=dict(PRANGE_ONLY), error_model="numpy", _nrt=False)
    plan = phases(bodies)
    rates, time_loop = make_step_plan(jit, plan, bodies["density_pass"])
    finish = bodies["finish"]

    @numba.njit(error_model="numpy", _nrt=False)
    def settle(ctl, fail):
        finish(ctl, fail)

    for compiled in (rates, time_loop, settle):
        jit_cache.install(compiled, bodies["spec"])
    return rates, time_loop, settle


class CpuBackend:
    name = "cpu"
    loop = "cpu"

    def __init__(self, bodies, n, threads="adaptive"):
        self.policy = threads
        self.threads = ThreadChoice(threads)
        self.device = f"cpu ({numba.config.NUMBA_NUM_THREADS} threads)"
        if "cpu" not in bodies:  # compiled once per scene specification, reused by later runs
            bodies["cpu"] = build(bodies)
        self._rates, self._loop, self._settle = bodies["cpu"]

    def load(self, host):
        self.s = {k: np.array(v, copy=True) for k, v in host.items()}
        self.record = record(self.s)
        self.work = make_work(self.s)
        self.threads = ThreadChoice(self.policy)  # a run's own speeds: not the compiling warm-up's
        self.saved = None

    def _run(self, steps):
        self.work.shares[0] = numba.get_num_threads()  # as the thread policy set it for this call
        self._loop(steps, self.record, self.work)

    def init(self):
        self.work.shares[0] = numba.get_num_threads()
        self._rates(0, self.record, self.work)
        self._settle(self.s["ctl"], self.s["fail"])

    def run_steps(self, steps):
        self.threads.run(self._run, steps, lambda: self.s["ctl"][STEPS])

    def control(self):
        return self.s["ctl"].copy(), self.s["fail"].copy()

    def set_control(self, ctl):
        self.s["ctl"][:] = ctl

    def checkpoint(self, names):
        """The named fields as they are now, in buffers made at the run's first call and
        overwritten at each later one."""
        if self.saved is None:
            self.saved = {k: np.empty_like(self.s[k]) for k in names}
        for k in names:
            self.saved[k][...] = self.s[k]
        return self.saved

    def fetch(self, names, source=None):
        source = source or self.s
        return {k: np.array(source[k], copy=True) for k in names}

    def synchronize(self):
        pass
