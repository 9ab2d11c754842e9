"""The card's time loops, each the step plan (sph.step) with the phases run its own way:
in one block (`k_block_loop`, one thread a particle, block barriers between phases), over
a cooperative grid of blocks (`k_grid_loop`: block 0 advances and counts the cells, every
block permutes the particles into cell order where they left it, a team of TEAM threads
shares each particle's neighbour candidates, grid barriers between phases), and
many scenes at once, a group of blocks each (`k_batch_loop`: the group's first block
advances and sorts, all of them share the pair sums, one thread a particle, barriers
between the group's blocks). The step launched per phase is the
same plan run from the host (sph.cuda). The physics are the scene's bodies (sph.bodies),
the same source the CPU runs."""
import math
import time
from collections import namedtuple

import numpy as np
from numba import config, cuda

from sph.cuda_reduce import TEAM, _block_min, _team_combine
from sph.cuda_sort import SCAN_THREADS, make_block_sort
from sph.state import DONE, DT_MIN, FROZEN, make_case_view
from sph.step import ended, make_step_plan

# what a loop works in beside the state: the sort's order, cursor and spare record, the
# grid loop's clock marks, its team buffer (made in shared memory by the kernel), and the
# batch's barrier counters (a row per case: arrivals, generation; the grid loop's
# [0, 0]: whether block 0 found the keys in order, for every block to read)
Work = namedtuple("Work", ("order", "cursor", "spare", "stamps", "buf", "bar"))
# its registers must allow a full block (the simulator's jit takes no launch bounds)
ONE_BLOCK_JIT = {} if config.ENABLE_CUDASIM else {"launch_bounds": (SCAN_THREADS,)}
# the pair passes, one thread a particle, are bound by latency at the occupancy their
# registers allow: capped, they run more warps an SM for a few spilled registers, and
# every 2D/3D scene measured but the solid's gains by it (docs/performance.md, card part 42)
FORCES_JIT = {} if config.ENABLE_CUDASIM else {"max_registers": 80}
DENSITY_JIT = {} if config.ENABLE_CUDASIM else {"max_registers": 56}
device = cuda.jit(device=True)
case_view = make_case_view(device)


@device
def _grid_barrier():
    cuda.cg.this_grid().sync()


# marks a grid-loop step can stamp per block (`k_grid_loop`'s stamps): its start, block 0's
# count done, after its barrier, the permutation done (at once where the keys came out in
# order), then before and after each grid barrier
GRID_MARKS = 9

if config.ENABLE_CUDASIM:
    def _globaltimer():  # the simulator runs kernels as Python
        return time.perf_counter_ns()
else:
    from llvmlite import ir
    from numba import types
    from numba.cuda.extending import intrinsic

    @intrinsic
    def _globaltimer(typingctx):
        """The GPU's nanosecond clock, the same on every SM (numba-cuda 0.30 has no
        intrinsic for it)."""
        def codegen(context, builder, sig, args):
            return builder.asm(ir.FunctionType(ir.IntType(64), []), "mov.u64 $0, %globaltimer;", "=l", [],
                               side_effect=True)
        return types.int64(), codegen


@cuda.jit(device=True)
def _stamp(stamps, step, mark):
    """Thread 0 of each block notes the clock at `mark` of `step`, for the first
    stamps.shape[0] steps (none for a 0-row array)."""
    if step < stamps.shape[0] and cuda.threadIdx.x == 0:
        stamps[step, mark, cuda.blockIdx.x] = _globaltimer()


@cuda.jit(device=True)
def _no_stamp(stamps, step, mark):
    """The grid loop users run: no clock read, no store (a probe builds with `_stamp`)."""
    pass



def build(bodies, stamped=False):
    """The kernels of one set of bodies; `stamped` compiles the grid loop's clock marks
    in (for the probes that split its step), otherwise they are not compiled at all."""
    mark = _stamp if stamped else _no_stamp
    cell_of, density, forces, advance, correct, finish = (
        bodies[k] for k in ("cell_of", "density", "forces", "advance", "correct", "finish"))
    density_sums, force_sums, force_store = (bodies[k] for k in ("density_sums", "force_sums", "force_store"))
    density_pass = bodies["density_pass"]
    block_sort, block_count, make_permute = make_block_sort(cell_of)
    grid_permute = make_permute(_grid_barrier)
    done = device(ended)

    # the step launched per phase: one thread a particle
    @cuda.jit
    def k_keys(s):
        i = cuda.grid(1)
        if i < s.keys.size and s.ctl[DONE] == 0.0:
            s.keys[i] = cell_of(i, s)

    @cuda.jit(**DENSITY_JIT)
    def k_density(s):
        i = cuda.grid(1)
        if i < s.m.size:
            density(i, i + 1, s)

    @cuda.jit(**FORCES_JIT)
    def k_forces(s):
        i = cuda.grid(1)
        if i < s.m.size:
            forces(i, i + 1, s)

    @cuda.jit
    def k_advance(s):
        i = cuda.grid(1)
        if i == 0 and s.ctl[DONE] == 0.0:  # this step's reduction starts afresh; the last one's
            s.ctl[DT_MIN] = math.inf       # minimum stayed readable, as on the CPU
        if i < s.rho.size:
            advance(i, i + 1, s)

    @cuda.jit
    def k_correct(s):
        i = cuda.grid(1)
        if i < s.rho.size:
            correct(i, i + 1, s)
            if s.code[i] != 0:
                cuda.atomic.min(s.fail, 0, s.code[i])

    @cuda.jit
    def k_finish(s):
        if cuda.grid(1) == 0:
            finish(s.ctl, s.fail)

    # one block: thread t of nt takes particles t, t + nt, ...
    @device
    def block_advance(step, s, w):
        for i in range(cuda.threadIdx.x, s.pid.size, cuda.blockDim.x):  # the sort's keys: the same threads
            advance(i, i + 1, s)

    @device
    def block_sort_phase(step, s, w):
        if s.ctl[DONE] == 0.0:
            block_sort(cuda.threadIdx.x, cuda.blockDim.x, s, w)

    @device
    def block_density(step, s, w):
        for i in range(cuda.threadIdx.x, s.pid.size, cuda.blockDim.x):
            density(i, i + 1, s)
        cuda.syncthreads()

    @device
    def block_forces(step, s, w):
        mine = math.inf
        for i in range(cuda.threadIdx.x, s.pid.size, cuda.blockDim.x):
            forces(i, i + 1, s)
            if s.kind[i] != FROZEN:
                mine = min(mine, s.dt_i[i])
        least = _block_min(mine)
        if cuda.threadIdx.x == 0:
            s.ctl[DT_MIN] = least

    @device
    def block_correct(step, s, w):
        for i in range(cuda.threadIdx.x, s.pid.size, cuda.blockDim.x):
            correct(i, i + 1, s)
            if s.code[i] != 0:
                cuda.atomic.min(s.fail, 0, s.code[i])
        cuda.syncthreads()

    @device
    def block_finish(step, s, w):
        if cuda.threadIdx.x == 0:
            finish(s.ctl, s.fail)
        cuda.syncthreads()

    _, block_loop = make_step_plan(device, {
        "advance": block_advance, "sort": block_sort_phase, "density": block_density, "forces": block_forces,
        "correct": block_correct, "finish": block_finish, "done": done}, density_pass)

    @cuda.jit(**ONE_BLOCK_JIT)
    def k_block_loop(steps, s, w):
        """The whole time loop of one scene in one block: the same bodies and the same
        stable sort as the launch-per-phase step, with block barriers between phases
        instead of launches, so `steps` steps cost one launch."""
        block_loop(steps, s, w)

    # many scenes at once: case b has blocks b * g ... b * g + g - 1 of the launch (g =
    # gridDim / cases); its first block advances and sorts, the group shares the rest
    @device
    def group_of(w):
        """(g, this block's rank in its case's group, the first of its threads' particle
        slots, the slots' stride)."""
        g = cuda.gridDim.x // w.bar.shape[0]
        rank = cuda.blockIdx.x % g
        return g, rank, rank * cuda.blockDim.x + cuda.threadIdx.x, g * cuda.blockDim.x

    @device
    def group_barrier(w):
        """Every thread of the case's g blocks waits here for all of them, their writes
        seen by all after it: a block barrier, then (g > 1) thread 0 of each block counts
        in at the case's row of w.bar and the last one in releases the others by raising
        the generation. The blocks must be resident together: the batch launches no
        more than one block per SM."""
        cuda.syncthreads()
        g = group_of(w)[0]
        if g > 1 and cuda.threadIdx.x == 0:
            b = cuda.blockIdx.x // g
            cuda.threadfence()
            gen = cuda.atomic.add(w.bar, (b, 1), 0)
            cuda.threadfence()
            if cuda.atomic.add(w.bar, (b, 0), 1) == g - 1:
                cuda.atomic.exch(w.bar, (b, 0), 0)
                cuda.threadfence()
                cuda.atomic.add(w.bar, (b, 1), 1)
            else:
                while cuda.atomic.add(w.bar, (b, 1), 0) == gen:
                    pass
            cuda.threadfence()
        cuda.syncthreads()

    @device
    def group_advance(step, s, w):
        if group_of(w)[1] == 0:
            block_advance(step, s, w)

    @device
    def group_sort(step, s, w):
        if group_of(w)[1] == 0 and s.ctl[DONE] == 0.0:
            block_sort(cuda.threadIdx.x, cuda.blockDim.x, s, w)
            if cuda.threadIdx.x == 0:
                s.ctl[DT_MIN] = math.inf
        group_barrier(w)

    @device
    def group_density(step, s, w):
        _, _, first, stride = group_of(w)
        for i in range(first, s.pid.size, stride):
            density(i, i + 1, s)
        group_barrier(w)

    @device
    def group_forces(step, s, w):
        _, _, first, stride = group_of(w)
        mine = math.inf
        for i in range(first, s.pid.size, stride):
            forces(i, i + 1, s)
            if s.kind[i] != FROZEN:
                mine = min(mine, s.dt_i[i])
        least = _block_min(mine)
        if cuda.threadIdx.x == 0:
            cuda.atomic.min(s.ctl, DT_MIN, least)
        group_barrier(w)

    @device
    def group_correct(step, s, w):
        _, _, first, stride = group_of(w)
        for i in range(first, s.pid.size, stride):
            correct(i, i + 1, s)
            if s.code[i] != 0:
                cuda.atomic.min(s.fail, 0, s.code[i])
        group_barrier(w)

    @device
    def group_finish(step, s, w):
        if group_of(w)[1] == 0:  # the others wait at the sort's barrier
            block_finish(step, s, w)

    _, group_loop = make_step_plan(device, {
        "advance": group_advance, "sort": group_sort, "density": group_density, "forces": group_forces,
        "correct": group_correct, "finish": group_finish, "done": done}, density_pass)

    @cuda.jit(**ONE_BLOCK_JIT)
    def k_batch_loop(steps, offsets, cell_offsets, s, w):
        """Many scenes at once, a group of blocks each (w.bar a row a case): the blocks of
        case b run its time loop on its slices of the concatenated arrays (particles
        offsets[b]:offsets[b + 1], cells cell_offsets[b]:cell_offsets[b + 1], row b of
        the per-case fields), so the cases share launches and nothing else; each
        particle's sums are the one-block loop's, whichever block takes them."""
        b = cuda.blockIdx.x // group_of(w)[0]
        lo, hi = offsets[b], offsets[b + 1]
        cl, ch = cell_offsets[b], cell_offsets[b + 1]
        mine = Work(w.order[lo:hi], w.cursor[cl:ch], case_view(w.spare, b, lo, hi, cl, ch), w.stamps, w.buf, w.bar)
        group_loop(steps, case_view(s, b, lo, hi, cl, ch), mine)

    # the cooperative grid: teams for the pair sums
    adaptive = bodies["adaptive"]
    # the team sums go through a 3-column buffer, in as few passes as the scene's terms need
    density_dys = adaptive and bodies["pressure_energy"]
    force_a12_drho = bodies["dim"] > 1 or bodies["diffusion"]
    force_div = bodies["divergence"]
    elastic = bodies["elastic"]
    corrected = bodies["corrected"]
    one_thread = bodies["one_thread_density"]

    @device
    def team_sums(busy, i, hi, lane, t, buf, s):
        rs, drs, ys, dys = 0.0, 0.0, 0.0, 0.0
        if busy:
            rs, drs, ys, dys = density_sums(i, hi, lane, TEAM, s)
        buf[t, 0], buf[t, 1], buf[t, 2] = rs, drs, ys
        rs, drs, ys = _team_combine(buf, t, lane, 3, -1)
        if density_dys:
            buf[t, 0] = dys
            dys, _, _ = _team_combine(buf, t, lane, 1, -1)
        return rs, drs, ys, dys

    @device
    def team_busy(busy):
        return cuda.syncthreads_or(1 if busy else 0) != 0

    solve_team = bodies["make_density_solver"](device, team_sums, team_busy)

    @device
    def team_density(i, lane, t, buf, s):
        """`density` for particle i by its team; every thread of the block must call it
        (i >= n: a lane with nothing to do)."""
        n = s.m.size
        solve_team(i, i < n and s.kind[min(i, n - 1)] != FROZEN, lane, t, buf, s)

    @device
    def team_forces(i, lane, t, buf, s):
        """`forces` for particle i by its team; returns its step limit to lane 0 (inf to
        the others). Every thread of the block must call it."""
        n = s.m.size
        active = i < n and s.kind[min(i, n - 1)] != FROZEN
        a0, a1, a2, dei, drhoi, divi, vsig = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        grad = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        moment = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        if active:
            a0, a1, a2, dei, drhoi, divi, vsig, grad, moment = force_sums(i, lane, TEAM, s)
        buf[t, 0], buf[t, 1], buf[t, 2] = a0, dei, vsig
        a0, dei, vsig = _team_combine(buf, t, lane, 3, 2)
        if force_a12_drho:
            buf[t, 0], buf[t, 1], buf[t, 2] = a1, a2, drhoi
            a1, a2, drhoi = _team_combine(buf, t, lane, 3, -1)
        if force_div:
            buf[t, 0] = divi
            divi, _, _ = _team_combine(buf, t, lane, 1, -1)
        if elastic:  # the velocity gradient's sums, a row at a time
            buf[t, 0], buf[t, 1], buf[t, 2] = grad[0], grad[1], grad[2]
            g0, g1, g2 = _team_combine(buf, t, lane, 3, -1)
            buf[t, 0], buf[t, 1], buf[t, 2] = grad[3], grad[4], grad[5]
            g3, g4, g5 = _team_combine(buf, t, lane, 3, -1)
            buf[t, 0], buf[t, 1], buf[t, 2] = grad[6], grad[7], grad[8]
            g6, g7, g8 = _team_combine(buf, t, lane, 3, -1)
            grad = (g0, g1, g2, g3, g4, g5, g6, g7, g8)
        if corrected:  # the moment matrix's
            buf[t, 0], buf[t, 1], buf[t, 2] = moment[0], moment[1], moment[2]
            m0, m1, m2 = _team_combine(buf, t, lane, 3, -1)
            buf[t, 0], buf[t, 1], buf[t, 2] = moment[3], moment[4], moment[5]
            m3, m4, m5 = _team_combine(buf, t, lane, 3, -1)
            moment = (m0, m1, m2, m3, m4, m5)
        if active and lane == 0:
            force_store(i, a0, a1, a2, dei, drhoi, divi, vsig, grad, moment, s)
            return s.dt_i[i]
        return math.inf

    @device
    def grid_advance(step, s, w):
        mark(w.stamps, step, 0)
        if cuda.blockIdx.x == 0:
            block_advance(step, s, w)

    @device
    def grid_sort(step, s, w):
        """Block 0 takes the keys, the counts and their scan (a few thousand particles:
        block barriers are cheaper than grid ones) and tells the grid in w.bar[0, 0]
        whether they came out of order; then every block takes its share of the
        permutation's stages, a grid barrier after each."""
        grid = cuda.cg.this_grid()
        if cuda.blockIdx.x == 0 and s.ctl[DONE] == 0.0:
            in_order = block_count(cuda.threadIdx.x, cuda.blockDim.x, s, w)
            if cuda.threadIdx.x == 0:
                w.bar[0, 0] = in_order
                s.ctl[DT_MIN] = math.inf
        mark(w.stamps, step, 1)
        grid.sync()
        mark(w.stamps, step, 2)
        if s.ctl[DONE] == 0.0 and w.bar[0, 0] == 0:
            grid_permute(cuda.grid(1), cuda.gridsize(1), s, w)
        mark(w.stamps, step, 3)

    @device
    def grid_density(step, s, w):
        if one_thread:  # a particle's strain or gradient a thread: its sums are 9 to 15 (the density's 1 to 4)
            for i in range(cuda.grid(1), s.pid.size, cuda.gridsize(1)):
                density(i, i + 1, s)
            mark(w.stamps, step, 4)
            cuda.cg.this_grid().sync()
            return
        teams = cuda.blockDim.x // TEAM
        t = cuda.threadIdx.x
        slot, lane = cuda.blockIdx.x * teams + t // TEAM, t % TEAM
        for base in range(0, s.pid.size, cuda.gridDim.x * teams):
            team_density(base + slot, lane, t, w.buf, s)
        mark(w.stamps, step, 4)
        cuda.cg.this_grid().sync()

    @device
    def grid_forces(step, s, w):
        mark(w.stamps, step, 5)
        teams = cuda.blockDim.x // TEAM
        t = cuda.threadIdx.x
        slot, lane = cuda.blockIdx.x * teams + t // TEAM, t % TEAM
        mine = math.inf
        for base in range(0, s.pid.size, cuda.gridDim.x * teams):
            mine = min(mine, team_forces(base + slot, lane, t, w.buf, s))
        least = _block_min(mine)
        if t == 0:
            cuda.atomic.min(s.ctl, DT_MIN, least)
        mark(w.stamps, step, 6)
        cuda.cg.this_grid().sync()
        mark(w.stamps, step, 7)

    @device
    def grid_correct(step, s, w):
        for i in range(cuda.grid(1), s.pid.size, cuda.gridsize(1)):
            correct(i, i + 1, s)
            if s.code[i] != 0:
                cuda.atomic.min(s.fail, 0, s.code[i])
        mark(w.stamps, step, 8)
        cuda.cg.this_grid().sync()

    @device
    def grid_finish(step, s, w):
        if cuda.blockIdx.x == 0:  # only block 0 advances and counts next: the others wait at its barrier
            block_finish(step, s, w)

    _, grid_loop = make_step_plan(device, {
        "advance": grid_advance, "sort": grid_sort, "density": grid_density, "forces": grid_forces,
        "correct": grid_correct, "finish": grid_finish, "done": done}, density_pass)

    @cuda.jit(**ONE_BLOCK_JIT)
    def k_grid_loop(steps, s, w):
        """The whole time loop of one scene in one cooperative launch over many blocks:
        block 0 advances and counts the cells, then every block takes its share of the
        particles: of the permutation into cell order where the keys came out of order,
        a team of TEAM threads a particle for density and forces, one thread a particle
        to correct. Four grid barriers a step (three where the density pass is skipped), four more
        where it permutes; a step's close runs at the start of the next. `w.stamps` (steps, GRID_MARKS, blocks) takes
        each block's clock at the phases' edges."""
        buf = cuda.shared.array((SCAN_THREADS, 3), dtype=np.float64)
        grid_loop(steps, s, Work(w.order, w.cursor, w.spare, w.stamps, buf, w.bar))

    return {"k_keys": k_keys, "k_density": k_density, "k_forces": k_forces, "k_advance": k_advance,
            "k_correct": k_correct, "k_finish": k_finish, "k_block_loop": k_block_loop,
            "k_grid_loop": k_grid_loop, "k_batch_loop": k_batch_loop}
