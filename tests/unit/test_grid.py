"""The cell grid: REACH cells to a kernel support in 1D, the smallest periodic box, and the
CPU backend's stable sort by cell."""
import numpy as np
import pytest

from sph import engine
from sph.engine import SceneError
from sph.kernels import SUPPORT

H = 0.01


def _periodic(length, n=20):
    x = np.linspace(0.0, length, n, endpoint=False)
    return engine.Scene(pos=x[None, :], vel=np.zeros((1, n)), rho=np.ones(n), e=np.ones(n),
                        m=np.full(n, length / n), h=np.full(n, H), gamma=1.4, t_end=0.1, domain=(0.0, length),
                        boundary="periodic", terms=("summation-density", "momentum", "energy"))


def test_a_1d_cell_is_a_reach_th_of_the_support():
    grid_f, grid_i, ncells = engine._grid(_periodic(0.2))
    assert ncells == grid_i[0] == int(0.2 / (SUPPORT * H) * engine.REACH + 1e-9)
    assert 1.0 / grid_f[1] == pytest.approx(SUPPORT * H / engine.REACH, rel=1e-12)


@pytest.mark.parametrize("supports, ok", [(2.95, False), (3.05, True)])
def test_a_periodic_box_needs_three_supports(supports, ok):
    scene = _periodic(supports * SUPPORT * H)
    if ok:
        assert engine._grid(scene)[2] == 3 * engine.REACH
    else:
        with pytest.raises(SceneError, match=r"domain = \[0.0, 0.059\d*\]: a periodic axis needs >= 3 kernel supports"):
            engine._grid(scene)


@pytest.mark.parametrize("precision", engine.PRECISIONS)
def test_the_cpu_sort_is_stable_and_builds_the_cell_lists(precision):
    from sph.cpu import _sort_by_keys, make_work
    from sph.state import PERMUTED, record
    rng = np.random.default_rng(3)
    n, ncells = 500, 37
    keys = rng.integers(0, ncells, n)  # many ties: a stable sort keeps their order
    scene = _periodic(1.0, n)
    scene.precision = precision
    host = engine.initial_state(scene)  # every field stored as the engine stores it (float32 mixes two)
    for name in PERMUTED:
        host[name] = rng.random(host[name].shape).astype(host[name].dtype) if name != "pid" else host[name]
    host["kind"] = rng.integers(0, 3, n).astype(np.int32)
    host.update(keys=keys, cell_start=np.zeros(ncells, np.int64), cell_count=np.zeros(ncells, np.int64))
    before = {k: v.copy() for k, v in host.items()}
    _sort_by_keys(record(host), make_work(host))
    order = np.argsort(keys, kind="stable")
    assert np.array_equal(host["pid"], order)
    for name in PERMUTED:
        assert np.array_equal(host[name], before[name][..., order]), name
    assert np.array_equal(host["cell_count"], np.bincount(keys, minlength=ncells))
    assert np.array_equal(host["cell_start"], np.concatenate([[0], np.cumsum(host["cell_count"])[:-1]]))
