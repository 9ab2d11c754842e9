"""The cell-list neighbour search: which cell a particle is in, and the runs of slots a
search for its neighbours visits.

Particles are sorted by cell before each density pass, so a cell's particles are
contiguous. `grid_f` holds [lo_0.., inv_cell_0.., period_0.., wall_lo_0.., wall_hi_0.., open];
`grid_i` holds [ncell_0.., stride_0.., levels, offset_0 .. offset_LEVELS_MAX]. The grid
has `reach` cells to the support of the largest h it holds.

A levelled search (adaptive h, where h may vary by orders of magnitude) has `levels`
grids over the same box, level l with cells 2^-l the size of level 0's, so that they
nest. A particle goes to the finest level whose cells hold LEVEL_SLACK times its support
in `reach` cells (its h may grow by that factor within a step before the search caps it);
level l's cells are numbered from offset_l on, after the coarser levels', so the one sort
by key groups the particles by level and, within a level, by cell. A particle of level
li finds its neighbours of level L within reach cells of L when L is coarser or its own,
and within reach 2^(L - li) cells when L is finer: either way within the larger of the two
supports, the extent every pair sum needs (sph.pairs). Empty levels cost nothing."""
import math
from types import SimpleNamespace

import numba

from sph.kernels import SUPPORT

body = numba.njit(error_model="numpy")  # IEEE arithmetic, as in the CUDA kernels (sph.bodies)

LEVELS_MAX = 16
LEVEL_SLACK = 1.1


def level_slots(dim):
    """Where grid_i holds the level count and the first level's cell offset."""
    return 2 * dim, 2 * dim + 1


def make_search(dim, reach, wrap, levelled=False):
    """The search functions for a grid of `reach` cells to a support in `dim` dimensions,
    periodic along the axes whose bits are set in `wrap` (sph.boundaries.wrap_mask), over
    the levels of grid_i when `levelled` (else over one level, as fast as before levels)."""
    periodic = wrap & 1
    # axis 0 has stride 1, so the cells a search visits along it are one run of slots (the
    # particles are sorted by cell), in two or three pieces where the search wraps round
    # axis 0; a search visits one such run for each row of cells across the other axes
    pieces = 3 if periodic else 1
    nlevels, offsets = level_slots(dim)

    @numba.njit(inline="always")
    def coord(x, k, level, grid_f, grid_i):
        c = int(math.floor((x - grid_f[k]) * (grid_f[dim + k] * float(1 << level))))
        return min(max(c, 0), (grid_i[k] << level) - 1)

    @numba.njit(inline="always")
    def cap0(grid_f):
        """The largest h whose support fits `reach` cells of level 0."""
        cap = reach / (SUPPORT * grid_f[dim])
        for k in range(1, dim):
            cap = min(cap, reach / (SUPPORT * grid_f[dim + k]))
        return cap

    @numba.njit(inline="always")
    def levels(s):
        return s.grid_i[nlevels] if levelled else 1

    @numba.njit(inline="always")
    def level_for(i, s):
        """The level particle i's present h puts it in."""
        if not levelled:
            return 0
        cap = 0.5 * cap0(s.grid_f)
        level = 0
        while level + 1 < s.grid_i[nlevels] and LEVEL_SLACK * s.h[i] <= cap:
            level += 1
            cap *= 0.5
        return level

    @body
    def cell_of(i, s):
        level = level_for(i, s)
        lin = s.grid_i[offsets + level] if levelled else 0
        for k in range(dim):
            lin += coord(s.pos[k, i], k, level, s.grid_f, s.grid_i) * (s.grid_i[dim + k] << (level * k))
        return lin

    @numba.njit(inline="always")
    def level_of(i, s):
        """The level of the particle in slot i since the last sort (its level's slots
        start at the first slot of its first cell)."""
        level = 0
        if levelled:
            for other in range(1, s.grid_i[nlevels]):
                if numba.int64(i) >= s.cell_start[s.grid_i[offsets + other]]:
                    level = other
        return level

    @numba.njit(inline="always")
    def h_cap(i, s):
        """The largest h of particle i whose support its level's search covers."""
        return cap0(s.grid_f) / float(1 << level_of(i, s))

    @numba.njit(inline="always")
    def reach_at(li, level):
        return reach if level <= li else reach << (level - li)

    @numba.njit(inline="always")
    def segments(i, li, level, s):
        """How many runs of slots a search from particle i (of level li) visits in `level`."""
        if levelled:
            first, last = s.grid_i[offsets + level], s.grid_i[offsets + level + 1] - 1
            if s.cell_start[first] == s.cell_start[last] + s.cell_count[last]:
                return 0
        return (2 * reach_at(li, level) + 1) ** (dim - 1) * pieces

    @numba.njit(inline="always")
    def search_from(i, li, level, s):
        """(reach, cell along axis 0, 1, 2) of a search from particle i (of level li) in
        `level`, 0 past dim: what each of its runs starts from, found once (a pass that
        stores in its loop would otherwise read i's position and the grid again at each)."""
        c1 = coord(s.pos[1, i], 1, level, s.grid_f, s.grid_i) if dim > 1 else 0
        c2 = coord(s.pos[2, i], 2, level, s.grid_f, s.grid_i) if dim > 2 else 0
        # one integer type throughout, so that a row can index it by axis
        return (numba.int64(reach_at(li, level)), numba.int64(coord(s.pos[0, i], 0, level, s.grid_f, s.grid_i)),
                numba.int64(c1), numba.int64(c2))

    @numba.njit(inline="always")
    def row_base(at, row, level, s):
        """Linear index of the axis-0 origin of the row-th of the (2 r + 1)^(dim-1) rows of
        cells of `level` around a search from `at` (search_from), or -1 where the row lies
        outside a non-periodic axis."""
        r = at[0]
        side = 2 * r + 1
        base = s.grid_i[offsets + level] if levelled else 0
        step = 1
        for k in range(1, dim):
            ck = at[1 + k] + (row // step) % side - r
            step *= side
            n = s.grid_i[k] << level
            if (wrap >> k) & 1:
                # a compare, not a 64-bit remainder: ck is within r < n cells of the box,
                # since a periodic axis has more than 2 r cells (sph.engine)
                if ck < 0:
                    ck += n
                elif ck >= n:
                    ck -= n
            elif ck < 0 or ck >= n:
                return -1
            base += ck * (s.grid_i[dim + k] << (level * k))
        return base

    @numba.njit(inline="always")
    def cell_run(first, last, s):
        """(start, count) of the slots of cells first..last, or (0, 0) for none."""
        if first > last:
            return 0, 0
        start = s.cell_start[first]
        return start, s.cell_start[last] + s.cell_count[last] - start

    @numba.njit(inline="always")
    def segment(at, level, o, s):
        """(start, count) of the o-th run of candidate slots in `level` for a search from
        `at` (search_from): in the row of cells o // pieces, the cells within reach along
        axis 0 (with periodic wrap: the wrapped-round cells below, those in the box, the
        wrapped-round cells above)."""
        r, c = at[0], at[1]
        n = s.grid_i[0] << level
        lo, hi = c - r, c + r
        piece = o % pieces
        # most particles' rows do not wrap round: their first and last pieces are empty,
        # known before the row's cell is found
        if periodic and (piece == 0 and lo >= 0 or piece == 2 and hi < n):
            return 0, 0
        base = row_base(at, o // pieces, level, s)
        if base < 0:
            return 0, 0
        if piece == 1 or not periodic:
            return cell_run(base + max(lo, 0), base + min(hi, n - 1), s)
        if piece == 0:
            return cell_run(base + lo + n, base + n - 1, s)
        return cell_run(base, base + hi - n, s)

    return SimpleNamespace(cell_of=cell_of, levels=levels, level_of=level_of, segments=segments,
                           search_from=search_from, segment=segment,
                           h_cap=h_cap)
