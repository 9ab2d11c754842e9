"""The cell-list neighbour search: which cell a particle is in, and the runs of slots a
search for its neighbours visits.

Particles are sorted by cell before each density pass, so a cell's particles are
contiguous. `grid_f` holds [lo_0.., inv_cell_0.., period_0.., wall_lo_0.., wall_hi_0.., open];
`grid_i` holds [ncell_0.., stride_0..]. The grid has `reach` cells to a kernel support."""
import math
from types import SimpleNamespace

import numba

from sph.kernels import SUPPORT

body = numba.njit(error_model="numpy")  # IEEE arithmetic, as in the CUDA kernels (sph.bodies)


def make_search(dim, reach, wrap):
    """The search functions for a grid of `reach` cells to a support in `dim` dimensions,
    periodic along the axes whose bits are set in `wrap` (sph.boundaries.wrap_mask)."""
    side = 2 * reach + 1  # cells a neighbour search visits along each axis
    periodic = wrap & 1
    # axis 0 has stride 1, so the cells a search visits along it are one run of slots (the
    # particles are sorted by cell), in two or three pieces where the search wraps round
    # axis 0; a search visits one such run for each row of cells across the other axes
    pieces = 3 if periodic else 1
    segments = side ** (dim - 1) * pieces

    @numba.njit(inline="always")
    def coord(x, k, grid_f, grid_i):
        c = int(math.floor((x - grid_f[k]) * grid_f[dim + k]))
        return min(max(c, 0), grid_i[k] - 1)

    @body
    def cell_of(i, s):
        lin = 0
        for k in range(dim):
            lin += coord(s.pos[k, i], k, s.grid_f, s.grid_i) * s.grid_i[dim + k]
        return lin

    @numba.njit(inline="always")
    def row_base(i, row, s):
        """Linear index of the axis-0 origin of the row-th of the side^(dim-1) rows of cells
        around particle i, or -1 where the row lies outside a non-periodic axis."""
        base = 0
        step = 1
        for k in range(1, dim):
            ck = coord(s.pos[k, i], k, s.grid_f, s.grid_i) + (row // step) % side - reach
            step *= side
            n = s.grid_i[k]
            if (wrap >> k) & 1:
                ck = (ck + n) % n
            elif ck < 0 or ck >= n:
                return -1
            base += ck * s.grid_i[dim + k]
        return base

    @numba.njit(inline="always")
    def cell_run(first, last, s):
        """(start, count) of the slots of cells first..last, or (0, 0) for none."""
        if first > last:
            return 0, 0
        start = s.cell_start[first]
        return start, s.cell_start[last] + s.cell_count[last] - start

    @numba.njit(inline="always")
    def segment(i, o, s):
        """(start, count) of the o-th run of candidate slots for particle i: in the row of
        cells o // pieces, the cells within `reach` of i's along axis 0 (with periodic
        wrap: the wrapped-round cells below, those in the box, the wrapped-round cells
        above)."""
        base = row_base(i, o // pieces, s)
        if base < 0:
            return 0, 0
        n = s.grid_i[0]
        c = coord(s.pos[0, i], 0, s.grid_f, s.grid_i)
        lo, hi = c - reach, c + reach
        piece = o % pieces
        if piece == 1 or not periodic:
            return cell_run(base + max(lo, 0), base + min(hi, n - 1), s)
        if piece == 0:
            return cell_run(base + lo + n, base + n - 1, s)
        return cell_run(base, base + hi - n, s)

    @numba.njit(inline="always")
    def h_cap(grid_f):
        """The largest h whose support fits `reach` cells: the search visits that many each way."""
        cap = reach / (SUPPORT * grid_f[dim])
        for k in range(1, dim):
            cap = min(cap, reach / (SUPPORT * grid_f[dim + k]))
        return cap

    return SimpleNamespace(segments=segments, cell_of=cell_of, segment=segment, h_cap=h_cap)
