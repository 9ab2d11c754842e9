"""The levelled neighbour search (adaptive h) against all pairs: with h spread over two
decades, every pair within the larger of its two supports (the extent the force pass
needs, and more than the density pass's) is visited exactly once, and the particles sit
on several levels. Then an adaptive-h density pass on a particle set whose spacing jumps
a hundredfold, against the sum over all pairs at the engine's own h."""
import numpy as np
import numba
import pytest

from sph import engine
from sph.boundaries import BOUNDARY_MODES, wrap_mask
from sph.cpu import CpuBackend, _sort_by_keys, make_work
from sph.kernels import SUPPORT
from sph.neighbours import make_search
from sph.state import record
from studies import scenes

ADAPTIVE = ("summation-density", "momentum", "energy", "monaghan-viscosity", "adaptive-h")
# sod-adaptive-switch's terms, read from the scene: its verification and the adaptive-h
# tests at rest share one compile; between particles at rest the viscosity adds exactly 0
ADAPTIVE_AT_REST = tuple(scenes.method_for("sod-adaptive-switch")[1]["terms"])


def _scene(pos, h, modes):
    dim, n = pos.shape
    return engine.Scene(pos=pos, vel=np.zeros((dim, n)), rho=np.ones(n), e=np.ones(n), m=np.full(n, 1.0 / n),
                        h=h, gamma=1.4, t_end=1.0, domain=(0.0, 1.0), boundary=modes[0],
                        box=((0.0, 1.0),) * (dim - 1), transverse=tuple(modes[1:]), terms=ADAPTIVE)


def _visits(dim, modes):
    search = make_search(dim, engine.REACH if dim == 1 else engine.REACH_ND,
                         wrap_mask(tuple(BOUNDARY_MODES[m] for m in modes)), levelled=True)
    cell_of, levels, level_of, segments, search_from, segment = (search.cell_of, search.levels, search.level_of,
                                                                 search.segments, search.search_from, search.segment)

    @numba.njit
    def visits(s, w):
        """Sort by cell; then, per slot, each particle's level and how often each slot is
        visited by its search."""
        n = s.pid.size
        for i in range(n):
            s.keys[i] = cell_of(i, s)
        _sort_by_keys(s, w)
        seen = np.zeros((n, n), dtype=np.int64)
        level = np.zeros(n, dtype=np.int64)
        for i in range(n):
            li = level_of(i, s)
            level[i] = li
            for lv in range(levels(s)):
                at = search_from(i, li, lv, s)
                for o in range(segments(i, li, lv, s)):
                    start, count = segment(at, lv, o, s)
                    for j in range(start, start + count):
                        seen[i, j] += 1
        return seen, level

    return visits


@pytest.mark.parametrize("dim,modes", [(1, ("free",)), (1, ("periodic",)), (2, ("periodic", "free")),
                                       (3, ("periodic", "periodic", "periodic"))],
                         ids=lambda c: "-".join(c) if isinstance(c, tuple) else f"{c}d")
def test_every_pair_within_the_larger_support_is_visited_once(dim, modes):
    rng = np.random.default_rng(dim)
    n = {1: 600, 2: 800, 3: 2000}[dim]
    pos = rng.uniform(0.0, 1.0, (dim, n))
    h = 0.08 * 10.0 ** rng.uniform(-2.0, 0.0, n)
    scene = _scene(pos, h, modes)
    host = engine.initial_state(scene)
    s = record(host)
    seen, level = _visits(dim, modes)(s, make_work(host))
    x, hs = host["pos"], host["h"]  # in slot order now
    sep = x[:, :, None] - x[:, None, :]
    for k, mode in enumerate(modes):
        if mode == "periodic":
            sep[k] -= np.floor(sep[k] + 0.5)
    r = np.sqrt(np.sum(sep**2, axis=0))
    needed = r < SUPPORT * np.maximum(hs[:, None], hs[None, :])
    assert seen.max() == 1, "a slot visited twice would count a neighbour twice"
    assert np.all(seen[needed] == 1), f"{np.count_nonzero(seen[needed] == 0)} pairs within reach were missed"
    assert len(np.unique(level)) >= (3 if dim == 3 else 4)
    # the point of levels: far fewer candidates than one grid sized by the largest h
    assert seen.sum() < 0.5 * n * n


def test_adaptive_density_across_a_hundredfold_jump_in_spacing_matches_all_pairs():
    """A 1D tube, spacing 1e-3 on the left and 0.1 on the right (the light side's h 100
    times the dense side's): the engine's rho_i against sum_j m_j W(|x_i - x_j|, h_i) over
    all pairs at the engine's h_i, and h_i against eta (m_i / rho_i), to round-off (1e-12,
    the sums differing only in order; the h solve's tolerance is 1e-10)."""
    x = np.concatenate([np.arange(0.0005, 0.3, 0.001), 0.3 + np.arange(0.05, 3.0, 0.1)])
    n = x.size
    m = np.concatenate([np.full(300, 0.001), np.full(n - 300, 0.1)])
    scene = engine.Scene(pos=x[None, :], vel=np.zeros((1, n)), rho=np.ones(n), e=np.ones(n), m=m,
                         h=1.2 * m, gamma=1.4, t_end=1.0, domain=(0.0, 3.3), boundary="free",
                         terms=ADAPTIVE_AT_REST, eta=1.2)
    host = engine.initial_state(scene)
    assert host["grid_i"][2] >= 6  # levels enough for the hundredfold range
    be = CpuBackend(engine.compiled_bodies(scene), n)
    be.load(host)
    be.init()
    got = engine._sorted(be.fetch(("pid", "rho", "h")))
    h = got["h"]
    q = np.abs(x[:, None] - x[None, :]) / h[:, None]
    w = np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0)) * 2 / 3
    rho = np.sum(m[None, :] * w, axis=1) / h
    assert h.max() / h.min() > 50
    assert np.allclose(got["rho"], rho, rtol=1e-12, atol=0)
    assert np.allclose(h, 1.2 * m / got["rho"], rtol=1e-9)
