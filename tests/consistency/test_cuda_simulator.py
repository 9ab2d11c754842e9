"""CPU and CUDA backends (launch per phase, and the one-block time loop) agree to 1e-12
in every field, with the CUDA kernels run by
numba's simulator in a separate process (the simulator must be enabled before numba is
imported, and the PTX tests need it off)."""
import json
import os
from pathlib import Path
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def differences():
    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", PYTHONPATH=str(ROOT))
    run = subprocess.run([sys.executable, str(ROOT / "tests/consistency/sim_compare.py")],
                         env=env, capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert run.returncode == 0, run.stderr[-3000:]
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("path", ["cuda-phases", "cuda-block"])
@pytest.mark.parametrize("case", ["sod-summation", "wave-continuity-periodic", "walls-summation", "sod-every-term"])
def test_cpu_and_simulated_cuda_agree(differences, case, path):
    diff = differences[case]
    assert diff["steps"][0] == diff["steps"][1] == diff["steps"][2] > 0
    for field in ("pos", "vel", "rho", "e", "p"):
        assert diff[path][field] <= 1e-12, (case, path, field, diff[path][field])
