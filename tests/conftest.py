import os
from pathlib import Path

# The suite compiles at LLVM's -O1 (unless NUMBA_OPT says otherwise), before anything
# imports numba: a quarter less compile, most of the suite's time on two cores. Without
# fast-math the optimisation level does not change an IEEE result, so the numbers are
# those of -O3, to the bit (a slow test in tests/unit/test_jit_cache.py runs a scene at both).
os.environ.setdefault("NUMBA_OPT", "1")

import pytest  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", help="also run the full-size runs marked slow")


def pytest_configure(config):
    if config.getoption("--runslow"):
        config.option.markexpr = ""


@pytest.fixture(scope="session")
def toro_table():
    return DATA / "toro_table_4_3.csv"


def pytest_collection_modifyitems(items):
    """Tests that wait on a background process (a module with SIM_SCRIPT(S) or PTX_SCRIPT:
    tests/consistency/background.py) run last: the processes start when collection ends
    and run beside the rest of the suite, which then need not wait on them at its start."""
    waits = [any(getattr(getattr(item, "module", None), attr, None) for attr in ("SIM_SCRIPT", "SIM_SCRIPTS", "PTX_SCRIPT"))
             for item in items]
    items[:] = [item for item, w in zip(items, waits) if not w] + [item for item, w in zip(items, waits) if w]
