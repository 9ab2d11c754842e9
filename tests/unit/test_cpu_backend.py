import pytest

from sph.cpu import CpuBackend
from sph.engine import STATE

BODIES = ("cell_of", "density", "forces", "advance", "correct", "finish", "continuity")


def test_the_compiled_loops_take_the_engine_state_in_its_order():
    CpuBackend(dict.fromkeys(BODIES), 10, list(STATE))


def test_a_reordered_state_is_refused_before_anything_runs():
    swapped = list(STATE)
    swapped[1], swapped[2] = swapped[2], swapped[1]
    with pytest.raises(RuntimeError, match="evaluate takes"):
        CpuBackend(dict.fromkeys(BODIES), 10, swapped)
