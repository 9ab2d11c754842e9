from pathlib import Path

import pytest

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
