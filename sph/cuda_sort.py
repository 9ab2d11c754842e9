"""The stable sort by cell on the card: counts per cell, their prefix sum, the scatter
of particle slots, each cell's slots in their previous order, and the carried fields
permuted (sph.state). Launched per phase over many blocks, or inside the time loops
(`make_block_sort`): by one block in the one-block and batched loops; in the grid loop
block 0 counts and scans, and every block permutes.

Deterministic: the scatter's atomics place a cell's slots in any order, and
`_order_cell` puts them back in their previous order, so the permutation is the stable
sort by cell on any schedule, the CPU's (sph.cpu) bit for bit."""
import numpy as np
from numba import config, cuda

from sph.state import DONE, STEPS, make_move

THREADS = 128
SCAN_THREADS = 64 if config.ENABLE_CUDASIM else 1024  # each simulated thread costs ~0.1 ms
# from this many cells on, the launch-per-phase step scans the counts in tiles of
# SCAN_TILE cells over many blocks: in one block, each of the 1024 threads sums ncell /
# 1024 cells in series, 2.35 ms of a 23.7 ms step at 1e7 particles (8e5 cells, H100)
TILED_SCAN_MIN = 1 << 16
SCAN_TILE = 8 if config.ENABLE_CUDASIM else THREADS

move = make_move(cuda.jit(device=True))


@cuda.jit
def _count(keys, cell_count, ctl):
    i = cuda.grid(1)
    if i < keys.size and ctl[DONE] == 0.0:
        cuda.atomic.add(cell_count, keys[i], 1)


@cuda.jit
def _zero(cell_count, ctl):
    i = cuda.grid(1)
    if i < cell_count.size and ctl[DONE] == 0.0:
        cell_count[i] = 0


@cuda.jit(device=True)
def _inclusive_scan(buf, t, size):
    """Inclusive prefix sum of buf[:size] in shared memory (Hillis-Steele), thread t of
    the block holding buf[t]; every thread of the block must call it."""
    offset = 1
    while offset < size:
        v = buf[t - offset] if t >= offset else 0
        cuda.syncthreads()
        buf[t] += v
        cuda.syncthreads()
        offset *= 2


@cuda.jit(device=True)
def _block_scan(cell_count, cell_start, cursor):
    """Exclusive prefix sum of the counts by one block of SCAN_THREADS threads, each
    scanning a chunk."""
    partial = cuda.shared.array(SCAN_THREADS, dtype=np.int64)
    t = cuda.threadIdx.x
    n = cell_count.size
    chunk = (n + SCAN_THREADS - 1) // SCAN_THREADS
    lo = min(t * chunk, n)
    hi = min(lo + chunk, n)
    s = 0
    for k in range(lo, hi):
        s += cell_count[k]
    partial[t] = s
    cuda.syncthreads()
    _inclusive_scan(partial, t, SCAN_THREADS)
    run = partial[t] - s
    for k in range(lo, hi):
        cell_start[k] = run
        cursor[k] = run
        run += cell_count[k]


@cuda.jit
def _scan(cell_count, cell_start, cursor, ctl):
    if ctl[DONE] == 0.0:
        _block_scan(cell_count, cell_start, cursor)


@cuda.jit
def _tile_sums(cell_count, sums, ctl):
    """sums[b] = the counts of tile b (cells b * SCAN_TILE onwards), by a tree in shared
    memory: the tiled scan's first pass."""
    if ctl[DONE] != 0.0:
        return
    tile = cuda.shared.array(SCAN_TILE, dtype=np.int64)
    t = cuda.threadIdx.x
    i = cuda.blockIdx.x * SCAN_TILE + t
    tile[t] = cell_count[i] if i < cell_count.size else 0
    cuda.syncthreads()
    width = SCAN_TILE // 2
    while width > 0:
        if t < width:
            tile[t] += tile[t + width]
        cuda.syncthreads()
        width //= 2
    if t == 0:
        sums[cuda.blockIdx.x] = tile[0]


@cuda.jit
def _tile_scan(cell_count, offsets, cell_start, cursor, ctl):
    """The tiled scan's last pass: each tile's exclusive prefix sum in shared memory,
    plus the tile's offset (the exclusive scan of the tile sums)."""
    if ctl[DONE] != 0.0:
        return
    tile = cuda.shared.array(SCAN_TILE, dtype=np.int64)
    t = cuda.threadIdx.x
    i = cuda.blockIdx.x * SCAN_TILE + t
    v = cell_count[i] if i < cell_count.size else 0
    tile[t] = v
    cuda.syncthreads()
    _inclusive_scan(tile, t, SCAN_TILE)
    if i < cell_count.size:
        start = offsets[cuda.blockIdx.x] + tile[t] - v
        cell_start[i] = start
        cursor[i] = start


@cuda.jit(device=True)
def _permuting(moved, ctl):
    """Whether this step's sort permutes: moved[0] holds the last step (ctl[STEPS]) whose
    keys came out of order (+inf: every step's, where the keys are not checked). A value
    left from an earlier sort of the same step only repeats a permutation."""
    return ctl[DONE] == 0.0 and moved[0] >= ctl[STEPS]


@cuda.jit
def _disorder(keys, moved, ctl):
    """moved[0] = this step where some key is above the next: the stable sort is then
    not the identity."""
    i = cuda.grid(1)
    if i + 1 < keys.size and ctl[DONE] == 0.0 and keys[i] > keys[i + 1]:
        moved[0] = ctl[STEPS]


@cuda.jit
def _scatter(keys, cursor, order, moved, ctl):
    i = cuda.grid(1)
    if i < keys.size and _permuting(moved, ctl):
        order[cuda.atomic.add(cursor, keys[i], 1)] = i


@cuda.jit(device=True)
def _order_cell(order, cell_start, cell_count, cell):
    """Sort one cell's slots by previous index: the atomic scatter placed them in any
    order, this makes the permutation the stable sort by cell, on any schedule."""
    start = cell_start[cell]
    for a in range(start + 1, start + cell_count[cell]):
        v = order[a]
        b = a - 1
        while b >= start and order[b] > v:
            order[b + 1] = order[b]
            b -= 1
        order[b + 1] = v


@cuda.jit
def _order_cells(order, cell_start, cell_count, moved, ctl):
    cell = cuda.grid(1)
    if cell < cell_count.size and _permuting(moved, ctl):
        _order_cell(order, cell_start, cell_count, cell)


@cuda.jit
def _gather(order, moved, ctl, s, spare):
    """Permute every carried field into its spare in one launch."""
    k = cuda.grid(1)
    if k < order.size and _permuting(moved, ctl):
        move(k, order[k], s, spare)


@cuda.jit
def _put_back(moved, ctl, spare, s):
    """The permuted fields from the spare back into the state: the sort in place, for a
    step plan that does not swap the two."""
    k = cuda.grid(1)
    if k < s.pid.size and _permuting(moved, ctl):
        move(k, k, spare, s)


@cuda.jit(device=True)
def _block_barrier():
    cuda.syncthreads()


def make_block_sort(cell_of):
    """(block_sort, block_count, make_permute): the sort of one step.

    block_count(t, nt, s, w), by one block of nt threads (t: this thread), takes the
    keys, the counts and their scan, and returns whether the keys came out in order (in
    1D nearly every step: the stable sort is then the identity, skipped bit for bit the
    same). make_permute(barrier) makes the permutation, by thread t of nt: four stages,
    each needing all of the one before (the scatter, each cell's slots put back in order,
    the carried fields into the spare record and back), run by one block with block
    barriers between or by a whole grid with grid barriers; four functions, not one
    branching on a stage number, so that each compiles straight-line.
    block_sort(t, nt, s, w) is all of it by one block. w holds the order, the cursor and
    the spare record."""
    @cuda.jit(device=True)
    def block_count(t, nt, s, w):
        keys, cell_count = s.keys, s.cell_count
        n, ncell = keys.size, cell_count.size
        for i in range(t, n, nt):
            keys[i] = cell_of(i, s)
        for cell in range(t, ncell, nt):
            cell_count[cell] = 0
        cuda.syncthreads()
        in_order = 1
        for i in range(t, n, nt):
            cuda.atomic.add(cell_count, keys[i], 1)
            if i > 0 and keys[i - 1] > keys[i]:
                in_order = 0
        in_order = cuda.syncthreads_and(in_order)
        _block_scan(cell_count, s.cell_start, w.cursor)
        cuda.syncthreads()
        return in_order

    @cuda.jit(device=True)
    def scatter(t, nt, s, w):
        for i in range(t, s.keys.size, nt):
            w.order[cuda.atomic.add(w.cursor, s.keys[i], 1)] = i

    @cuda.jit(device=True)
    def order_cells(t, nt, s, w):
        for cell in range(t, s.cell_count.size, nt):
            _order_cell(w.order, s.cell_start, s.cell_count, cell)

    @cuda.jit(device=True)
    def carry_out(t, nt, s, w):
        for i in range(t, s.keys.size, nt):
            move(i, w.order[i], s, w.spare)

    @cuda.jit(device=True)
    def carry_back(t, nt, s, w):
        for i in range(t, s.keys.size, nt):
            move(i, i, w.spare, s)

    def make_permute(barrier):
        """permute(t, nt, s, w): the four stages, barrier() after each (a block's or the
        grid's)."""
        @cuda.jit(device=True)
        def permute(t, nt, s, w):
            scatter(t, nt, s, w)
            barrier()
            order_cells(t, nt, s, w)
            barrier()
            carry_out(t, nt, s, w)
            barrier()
            carry_back(t, nt, s, w)
            barrier()
        return permute

    block_permute = make_permute(_block_barrier)

    @cuda.jit(device=True)
    def block_sort(t, nt, s, w):
        if not block_count(t, nt, s, w):
            block_permute(t, nt, s, w)

    return block_sort, block_count, make_permute
