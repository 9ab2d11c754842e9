import numba
import pytest

from sph.cpu import CpuBackend
from sph.engine import STATE

BODIES = ("spec", "cell_of", "density", "forces", "advance", "correct", "continuity")


def _bodies():  # build compiles nothing; finish gets its cache installed, so it must be a dispatcher
    return dict.fromkeys(BODIES) | {"finish": numba.njit(lambda ctl, fail: None)}


def test_the_compiled_loops_take_the_engine_state_in_its_order():
    CpuBackend(_bodies(), 10, list(STATE))


def test_a_reordered_state_is_refused_before_anything_runs():
    swapped = list(STATE)
    swapped[1], swapped[2] = swapped[2], swapped[1]
    with pytest.raises(RuntimeError, match="evaluate takes"):
        CpuBackend(_bodies(), 10, swapped)
