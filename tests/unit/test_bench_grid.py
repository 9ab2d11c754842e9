"""The grid loop's step split from clock marks (bench_grid.split), on marks made by hand."""
import numpy as np
import pytest

from studies import bench_grid

# ns after each step's start, marks 0-7, for two blocks: block 0 sorts for 30 us while
# block 1 waits at the first barrier; block 1 has the slower density pass, block 0 the
# slower forces
BLOCK0 = (0, 30_000, 31_000, 41_000, 42_000, 60_000, 61_000, 63_000)
BLOCK1 = (500, 600, 31_000, 45_000, 46_000, 58_000, 61_000, 62_000)


def marks(steps=3, step_ns=100_000, density=True):
    m = np.zeros((steps, 8, 2), dtype=np.int64)
    for s in range(steps):
        m[s, :, 0] = np.array(BLOCK0) + s * step_ns + 10**9
        m[s, :, 1] = np.array(BLOCK1) + s * step_ns + 10**9
    if not density:
        m[:, 3] = 0
    return m


def test_split_of_hand_made_marks():
    got = bench_grid.split(marks())
    want = {"sort": 30, "barrier 1": 1, "density pass": 14, "barrier 2": 1, "forces pass": 18, "barrier 3": 1,
            "correct pass": 2, "barrier 4": 37, "step": 100}
    assert got == pytest.approx(want)


def test_continuity_marks_have_no_density_pass():
    got = bench_grid.split(marks(density=False))
    assert np.isnan(got["density pass"]) and np.isnan(got["barrier 2"])
    assert got["forces pass"] == pytest.approx(18) and got["step"] == pytest.approx(100)
