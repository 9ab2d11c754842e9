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
    # in 1D those cells hold one run of slots (the particles are sorted by cell), in two
    # or three pieces where a periodic search wraps; otherwise one cell a segment
    segments = (3 if periodic else 1) if dim == 1 else side**dim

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
    def neighbour_cell(i, o, s):
        """Linear index of the o-th of the side^dim cells around particle i, or -1."""
        lin = 0
        for k in range(dim):
            step = 1
            for _ in range(k):
                step *= side
            ck = coord(s.pos[k, i], k, s.grid_f, s.grid_i) + (o // step) % side - reach
            n = s.grid_i[k]
            if (wrap >> k) & 1:
                ck = (ck + n) % n
            elif ck < 0 or ck >= n:
                return -1
            lin += ck * s.grid_i[dim + k]
        return lin

    @numba.njit(inline="always")
    def cell_run(first, last, s):
        """(start, count) of the slots of cells first..last, or (0, 0) for none."""
        if first > last:
            return 0, 0
        start = s.cell_start[first]
        return start, s.cell_start[last] + s.cell_count[last] - start

    @numba.njit(inline="always")
    def segment(i, o, s):
        """(start, count) of the o-th run of candidate slots for particle i, in the order
        of the cells: in 1D the cells within `reach` of i's (with periodic wrap: the
        wrapped-round cells below, those in the box, the wrapped-round cells above),
        otherwise the o-th cell around i's."""
        if dim > 1:
            cell = neighbour_cell(i, o, s)
            if cell < 0:
                return 0, 0
            return s.cell_start[cell], s.cell_count[cell]
        n = s.grid_i[0]
        c = coord(s.pos[0, i], 0, s.grid_f, s.grid_i)
        lo, hi = c - reach, c + reach
        if o == 1 or not periodic:
            return cell_run(max(lo, 0), min(hi, n - 1), s)
        if o == 0:
            return cell_run(lo + n, n - 1, s)
        return cell_run(0, hi - n, s)

    @numba.njit(inline="always")
    def h_cap(grid_f):
        """The largest h whose support fits `reach` cells: the search visits that many each way."""
        cap = reach / (SUPPORT * grid_f[dim])
        for k in range(1, dim):
            cap = min(cap, reach / (SUPPORT * grid_f[dim + k]))
        return cap

    return SimpleNamespace(segments=segments, cell_of=cell_of, segment=segment, h_cap=h_cap)
