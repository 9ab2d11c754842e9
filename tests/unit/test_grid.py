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
        with pytest.raises(SceneError, match=r"domain = \[0.0, 0.059\d*\]: a periodic box needs >= 3 kernel supports"):
            engine._grid(scene)


@pytest.mark.parametrize("precision", engine.PRECISIONS)
def test_the_cpu_sort_is_stable_and_builds_the_cell_lists(precision):
    from sph.cpu import _sort_by_keys
    rng = np.random.default_rng(3)
    n, ncells = 500, 37
    keys = rng.integers(0, ncells, n)  # many ties: a stable sort keeps their order

    def real(name, shape):  # stored as the engine stores it (float32 mixes two dtypes)
        return rng.random(shape).astype(engine.field_dtype(name, precision))

    per = {name: real(name, n) for name in ("m", "h", "rho", "e", "p", "c", "de_old", "drho_old", "alpha", "dalpha_old")}
    pos, vel, acc_old = (real(name, (1, n)) for name in ("pos", "vel", "acc_old"))
    pid, kind = np.arange(n, dtype=np.int64), rng.integers(0, 3, n).astype(np.int32)
    before = {"pos": pos.copy(), "vel": vel.copy(), "acc_old": acc_old.copy(), "kind": kind.copy(),
              **{k: v.copy() for k, v in per.items()}}
    cell_start, cell_count = np.zeros(ncells, np.int64), np.zeros(ncells, np.int64)
    _sort_by_keys(pid, pos, vel, acc_old, per["m"], per["h"], per["rho"], per["e"], per["p"], per["c"],
                  per["de_old"], per["drho_old"], kind, keys, cell_start, cell_count, per["alpha"], per["dalpha_old"])
    order = np.argsort(keys, kind="stable")
    assert np.array_equal(pid, order)
    for name, v in (("pos", pos), ("vel", vel), ("acc_old", acc_old)):
        assert np.array_equal(v, before[name][:, order]), name
    assert np.array_equal(kind, before["kind"][order])
    for name, v in per.items():
        assert np.array_equal(v, before[name][order]), name
    assert np.array_equal(cell_count, np.bincount(keys, minlength=ncells))
    assert np.array_equal(cell_start, np.concatenate([[0], np.cumsum(cell_count)[:-1]]))
