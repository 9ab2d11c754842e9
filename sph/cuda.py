"""CUDA backend (numba-cuda): a scene's state on the card, advanced by one of the time
loops of sph.cuda_loops, or launched per phase from here, all running the one step plan
(sph.step) on the same bodies as the CPU; the sort by cell is deterministic
(sph.cuda_sort) and the time step is reduced on the device.

No host round trip per step: the host launches `check_every` steps, then reads the
control values once. Sums over neighbours are gathers in a fixed order (cells in order,
particles in a cell by their previous index), so results do not depend on scheduling;
the only atomics are counts and minima, which are order-independent."""
import math
import re
import warnings

import numpy as np

if not hasattr(np, "row_stack"):  # numba-cuda 0.30 registers an overload for it on the first
    np.row_stack = np.vstack      # kernel compile; numpy 2.5 (the GPU machine's) removed it
from numba import config, cuda  # noqa: E402

from sph import cuda_loops  # noqa: E402
from sph.cuda_loops import GRID_MARKS, Work  # noqa: E402
from sph.cuda_reduce import TEAM, _reduce_dt  # noqa: E402
from sph.cuda_sort import (SCAN_THREADS, SCAN_TILE, THREADS, TILED_SCAN_MIN, _count, _disorder,  # noqa: E402
                           _gather, _order_cells, _put_back, _scan, _scatter, _tile_scan, _tile_sums, _zero)
from sph.state import DT_MIN, PERMUTED, record  # noqa: E402
from sph.step import make_step_plan  # noqa: E402

# Small scenes run their whole time loop in one launch: by default over many blocks in a
# cooperative grid (k_grid_loop), a team of TEAM threads sharing each particle's
# neighbour candidates, up to GRID_LOOP_MAX particles; "block" is the one-block loop
# (k_block_loop), one thread per particle on one SM, up to ONE_BLOCK_MAX, where
# sod-seed's step was the serial latency of one particle's ~40 pairs (0.25 ms/step,
# H100). Larger scenes, or SMALL_SCENE_LOOP = "phases", launch per phase.
ONE_BLOCK_MAX = 4096
# the grid loop took 0.120 ms a step at 10049 particles against 0.94 launched per phase
# (H100); block 0 alone advances and sorts, 16 particles a thread at this size
GRID_LOOP_MAX = 16384
SMALL_SCENE_LOOP = "grid"
# the 1D sort in place (below) from this many particles: under it the host's launches,
# not the card, bound the step, and the sort's two launches more cost more than the copies
# they save (docs/performance.md, card parts 44-45)
IN_PLACE_MIN = 8_000_000


def resources(kernel):
    """Registers and local (spilled) bytes per thread of a compiled kernel, the most over
    its compiled signatures, and its machine instructions (-1 where the image has no
    nvdisasm); {} under the simulator, which compiles nothing."""
    if config.ENABLE_CUDASIM or not kernel.overloads:
        return {}
    out = {name: max(value.values()) if isinstance(value, dict) else value
           for name, value in (("registers", kernel.get_regs_per_thread()),
                               ("local_bytes", kernel.get_local_mem_per_thread()))}
    try:
        sass = kernel.inspect_sass()
    except Exception:  # nvdisasm missing: its error type varies with numba-cuda's version
        out["instructions"] = -1
    else:
        texts = sass.values() if isinstance(sass, dict) else [sass]
        out["instructions"] = max(len(re.findall(r"/\*[0-9a-f]{4,}\*/", text)) for text in texts)
    return out


def device_label():
    """The current card's name, compute capability and index (which card of a multi-GPU
    host ran it: the Dask workers pin one each)."""
    dev = cuda.get_current_device()
    name = getattr(dev, "name", "CUDA simulator")  # the simulator's device has no name
    name = name.decode() if isinstance(name, bytes) else str(name)
    cc = dev.compute_capability
    return f"{name} (cc {cc[0]}.{cc[1]}, device {getattr(dev, 'id', 0)})"


def _loop_for(n):
    """The time loop a scene of n particles runs: "grid", "block" or "phases"."""
    if SMALL_SCENE_LOOP == "grid" and n <= GRID_LOOP_MAX:
        return "grid"
    if SMALL_SCENE_LOOP != "phases" and n <= ONE_BLOCK_MAX:
        return "block"
    return "phases"


def _blocks(n, threads=THREADS):
    return (n + threads - 1) // threads


def bare(rec):
    """A record as a kernel takes it. Under the simulator kernels are Python and the
    bodies they call are CPU code, which takes numpy arrays: the record of the arrays
    inside the simulator's device arrays (the same memory). What the simulator tests is
    then everything around the bodies (sort, scan, reductions, control); the PTX build
    tests compile the bodies for the card."""
    if not config.ENABLE_CUDASIM:
        return rec
    return type(rec)(*[getattr(a, "_ary", a) for a in rec])


class CudaBackend:
    name = "cuda"

    def __init__(self, bodies, n, stamped=False):
        self.n = n
        self.density_pass = bodies["density_pass"]
        # in 1D the keys come out in order nearly every step, and the sort is then the
        # identity: the step launched per phase checks them, sorts in place (a second copy
        # where it permutes) and skips the rest; in 2D/3D some particle changes cell every
        # step, and the gather's spare swaps with the state
        self.in_place = bodies["dim"] == 1 and n >= IN_PLACE_MIN
        self.stamped = stamped
        key = "cuda-stamped" if stamped else "cuda"
        if key not in bodies:  # compiled once per scene specification, reused by later runs
            bodies[key] = cuda_loops.build(bodies, stamped)
        vars(self).update(bodies[key])  # self.k_keys ... self.k_grid_loop, by name
        self.loop = _loop_for(n)
        self.grid_launched = False
        dev = cuda.get_current_device()
        # a cooperative grid must be co-resident: one block of SCAN_THREADS per SM (the
        # launch bounds allow 64 registers a thread, a full register file); the simulator
        # runs grid barriers in one block only
        sms = 1 if config.ENABLE_CUDASIM else dev.MULTIPROCESSOR_COUNT
        self.grid_blocks = min(_blocks(n, SCAN_THREADS // TEAM), sms)
        self.device = device_label()

    def load(self, host):
        host = dict(host)
        host["ctl"] = host["ctl"].copy()
        host["ctl"][DT_MIN] = math.inf
        self.rec = record({k: cuda.to_device(v) for k, v in host.items()})
        self.spare = self.rec._replace(**{k: cuda.device_array_like(getattr(self.rec, k)) for k in PERMUTED})
        self.order = cuda.device_array(self.n, dtype=np.int64)
        # the last step whose keys came out of order; where they are not checked, +inf:
        # every step permutes
        self.moved = cuda.to_device(np.array([-1.0 if self.in_place else math.inf]))
        self.cursor = cuda.device_array_like(self.rec.cell_start)
        ncell = self.rec.cell_start.size
        self.tiled = ncell >= TILED_SCAN_MIN
        tiles = (ncell + SCAN_TILE - 1) // SCAN_TILE
        self.tile_sums, self.tile_offsets, self.tile_cursor = (cuda.device_array(tiles, dtype=np.int64)
                                                               for _ in range(3))
        self.no_stamps = cuda.device_array((0, GRID_MARKS, 1), dtype=np.int64)
        # the grid kernel's team buffer is its own (shared memory): Work holds one of its type
        self.no_buf = cuda.device_array((1, 3), dtype=np.float64)
        self.no_bar = cuda.device_array((1, 2), dtype=np.int32)  # one case's barrier row; the grid loop's sort flag
        self.saved = None

    @property
    def s(self):
        """The state's device arrays by name."""
        return self.rec._asdict()

    def _phases(self, hook=lambda name: None):
        """The step plan launched per phase from the host, as (rates, time_loop); `hook`
        is called with each launch group's name as it is queued (for `profile`). The
        phases read the current record from the backend: the gather swaps it with its
        spare."""
        b = _blocks(self.n)

        def launch(kernel, blocks, name):
            def phase(step, s, w):
                getattr(self, kernel)[blocks, THREADS](bare(self.rec))
                hook(name)
            return phase

        def sort(step, s, w):
            s, ctl, ncell = self.rec, self.rec.ctl, self.rec.cell_count.size
            self.k_keys[b, THREADS](bare(s))
            hook("keys")
            _zero[_blocks(ncell), THREADS](s.cell_count, ctl)
            _count[b, THREADS](s.keys, s.cell_count, ctl)
            hook("count")
            if self.tiled:
                tiles = self.tile_sums.size
                _tile_sums[tiles, SCAN_TILE](s.cell_count, self.tile_sums, ctl)
                _scan[1, SCAN_THREADS](self.tile_sums, self.tile_offsets, self.tile_cursor, ctl)
                _tile_scan[tiles, SCAN_TILE](s.cell_count, self.tile_offsets, s.cell_start, self.cursor, ctl)
            else:
                _scan[1, SCAN_THREADS](s.cell_count, s.cell_start, self.cursor, ctl)
            hook("scan")
            if self.in_place:
                _disorder[b, THREADS](s.keys, self.moved, ctl)
            _scatter[b, THREADS](s.keys, self.cursor, self.order, self.moved, ctl)
            _order_cells[_blocks(ncell), THREADS](self.order, s.cell_start, s.cell_count, self.moved, ctl)
            hook("scatter")
            _gather[b, THREADS](self.order, self.moved, ctl, bare(s), bare(self.spare))
            if self.in_place:
                _put_back[b, THREADS](self.moved, ctl, bare(self.spare), bare(s))
            else:
                self.rec, self.spare = self.spare, self.rec
            hook("gather")

        forces = launch("k_forces", b, "forces")

        def forces_and_limit(step, s, w):
            forces(step, s, w)
            _reduce_dt[b, THREADS](self.rec.dt_i, self.rec.kind, self.rec.ctl)
            hook("reduce_dt")

        return make_step_plan(lambda f: f, {
            "advance": launch("k_advance", b, "advance"), "sort": sort, "density": launch("k_density", b, "density"),
            "forces": forces_and_limit, "correct": launch("k_correct", b, "correct"),
            "finish": launch("k_finish", 1, "finish"), "done": lambda s: False}, self.density_pass)

    def init(self):
        rates, time_loop = self._phases()
        rates(0, self.rec, None)
        time_loop(0, self.rec, None)  # no step: the loop's closing finish alone

    def _work(self, stamps):
        """The loops' Work: the spare as it is now (the per-phase gather swaps it)."""
        return Work(self.order, self.cursor, bare(self.spare), stamps, self.no_buf, self.no_bar)

    def run_steps(self, steps, stamps=None):
        """Advance `steps` steps (fewer where the run ends). In the grid loop, `stamps`
        (a device array of shape (steps, GRID_MARKS, grid_blocks)) takes the clock marks."""
        global SMALL_SCENE_LOOP
        if self.loop == "grid":
            try:
                self.k_grid_loop[self.grid_blocks, SCAN_THREADS](
                    steps, bare(self.rec), self._work(self.no_stamps if stamps is None else stamps))
                self.grid_launched = True
                return
            except Exception as err:  # at the first launch: no cudadevrt to link, no cooperative launch
                if self.grid_launched:
                    raise
                warnings.warn(f"the cooperative-grid time loop cannot run here ({type(err).__name__}: "
                              f"{err}); scenes up to {ONE_BLOCK_MAX} particles run the one-block loop "
                              f"instead, larger ones launch per phase")
                SMALL_SCENE_LOOP = "block"
                self.loop = _loop_for(self.n)
        if self.loop == "block":
            self.k_block_loop[1, SCAN_THREADS](steps, bare(self.rec), self._work(self.no_stamps))
            return
        _, time_loop = self._phases()
        time_loop(steps, self.rec, None)

    def profile(self, steps):
        """Run `steps` steps launched per phase with a CUDA event after each launch group;
        returns {group: [ms per step]}. The events themselves cost a little, so whole-step
        speed is timed apart."""
        marks = []

        def hook(name):
            event = cuda.event()
            event.record()
            marks.append((name, event))

        _, time_loop = self._phases(hook)
        hook("start")
        time_loop(steps, self.rec, None)
        cuda.synchronize()
        out = {}
        for (_, before), (name, after) in zip(marks, marks[1:]):
            out.setdefault(name, []).append(before.elapsed_time(after))
        return out

    def stamp_steps(self, steps):
        """Run `steps` steps of the grid loop with its clock marks; returns them (ns) as a
        host array of shape (steps, GRID_MARKS, grid_blocks), zero where a step did not run."""
        if not self.stamped:
            raise RuntimeError("clock marks need a backend built with stamped=True")
        if self.loop != "grid":
            raise RuntimeError(f"clock marks come from the grid loop; this scene runs the {self.loop!r} loop")
        stamps = cuda.to_device(np.zeros((steps, GRID_MARKS, self.grid_blocks), dtype=np.int64))
        self.run_steps(steps, stamps)
        if self.loop != "grid":  # its first launch fell back
            raise RuntimeError("the grid loop could not launch here; no clock marks")
        return stamps.copy_to_host()

    def time_steps(self, steps):
        """Milliseconds for `steps` whole steps, between two CUDA events."""
        start, stop = cuda.event(), cuda.event()
        start.record()
        self.run_steps(steps)
        stop.record()
        stop.synchronize()
        return start.elapsed_time(stop)

    def control(self):
        return self.rec.ctl.copy_to_host(), self.rec.fail.copy_to_host()

    def set_control(self, ctl):
        self.rec.ctl.copy_to_device(np.ascontiguousarray(ctl))

    def checkpoint(self, names):
        """The named fields as they are now, copied on the device into buffers made at the
        run's first call and overwritten at each later one (allocating them at every check
        was most of a small scene's host time)."""
        if self.saved is None:
            self.saved = {k: cuda.device_array_like(getattr(self.rec, k)) for k in names}
        for k in names:
            self.saved[k].copy_to_device(getattr(self.rec, k))
        return self.saved

    def fetch(self, names, source=None):
        source = source or self.s
        return {k: source[k].copy_to_host() for k in names}

    def synchronize(self):
        cuda.synchronize()
