"""The cell grid: REACH cells to a kernel support in 1D, and the smallest periodic box."""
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
