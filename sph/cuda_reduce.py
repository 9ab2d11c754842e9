"""Reductions on the card in a fixed order (so that results do not depend on
scheduling): a block's minimum, a team's sums, the step limit's minimum over blocks."""
import math

import numpy as np
from numba import config, cuda

from sph.cuda_sort import SCAN_THREADS, THREADS
from sph.state import DONE, DT_MIN, FROZEN

# threads that share one particle's neighbour candidates in the cooperative-grid loop
TEAM = 4 if config.ENABLE_CUDASIM else 32


@cuda.jit(device=True)
def _block_min(value):
    """Minimum of `value` over the SCAN_THREADS threads of the block, seen by all."""
    best = cuda.shared.array(SCAN_THREADS, dtype=np.float64)
    t = cuda.threadIdx.x
    best[t] = value
    cuda.syncthreads()
    width = SCAN_THREADS // 2
    while width > 0:
        if t < width:
            best[t] = min(best[t], best[t + width])
        cuda.syncthreads()
        width //= 2
    out = best[0]
    cuda.syncthreads()
    return out


@cuda.jit(device=True)
def _team_combine(buf, t, lane, columns, max_column):
    """Combine buf[t, :columns] over each team of TEAM consecutive threads of the block:
    sums, and the maximum in column max_column (-1: none), by a fixed tree so that the
    result does not depend on scheduling; returns the team's totals to every lane.
    Every thread of the block must call it."""
    cuda.syncthreads()
    width = TEAM // 2
    while width > 0:
        if lane < width:
            for k in range(columns):
                if k == max_column:
                    buf[t, k] = max(buf[t, k], buf[t + width, k])
                else:
                    buf[t, k] += buf[t + width, k]
        cuda.syncthreads()
        width //= 2
    lead = t - lane
    out = (buf[lead, 0], buf[lead, 1], buf[lead, 2])
    cuda.syncthreads()  # before the buffer is written again
    return out


@cuda.jit
def _reduce_dt(dt_i, kind, ctl):
    """Block minimum of the fluid particles' step limits, then one atomic min per block."""
    if ctl[DONE] != 0.0:
        return
    best = cuda.shared.array(THREADS, dtype=np.float64)
    i = cuda.grid(1)
    t = cuda.threadIdx.x
    best[t] = dt_i[i] if i < dt_i.size and kind[i] != FROZEN else math.inf
    cuda.syncthreads()
    width = THREADS // 2
    while width > 0:
        if t < width:
            best[t] = min(best[t], best[t + width])
        cuda.syncthreads()
        width //= 2
    if t == 0:
        cuda.atomic.min(ctl, DT_MIN, best[0])
