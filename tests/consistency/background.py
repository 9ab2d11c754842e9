"""The scripts that compile or simulate for the consistency tests run as separate
processes: the CUDA-simulator comparisons (the simulator must be on before numba is
imported) and the PTX compiles (which need it off). They are single-threaded and slow,
so conftest starts every selected one as soon as collection ends, and they run beside
the rest of the suite at the lowest priority; a test's fixture then waits for its
script's JSON."""
import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile

ROOT = Path(__file__).resolve().parents[2]
_RUNS = {}
_RESULTS = {}


def launch(command, simulator=True):
    """Start "script [arguments]" (a script of this directory) once."""
    if command not in _RUNS:
        script, *args = command.split()
        env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1" if simulator else "0", PYTHONPATH=str(ROOT))
        out, err = tempfile.TemporaryFile("w+"), tempfile.TemporaryFile("w+")
        # at the lowest priority: they take the cores the suite leaves idle (on the 2-core CI
        # machine, at equal priority they slowed the suite's compiles and timed runs)
        proc = subprocess.Popen([sys.executable, str(ROOT / "tests/consistency" / script), *args], env=env,
                                stdout=out, stderr=err, text=True, cwd=ROOT, preexec_fn=lambda: os.nice(19))
        _RUNS[command] = (proc, out, err)


def result(command, timeout=1200):
    """The JSON the command printed last (conftest launched it); fails with its stderr if
    it failed."""
    if command not in _RESULTS:
        proc, out, err = _RUNS[command]
        proc.wait(timeout=timeout)
        out.seek(0)
        err.seek(0)
        if proc.returncode != 0:
            raise AssertionError(f"{command} failed:\n{err.read()[-3000:]}")
        _RESULTS[command] = json.loads(out.read().strip().splitlines()[-1])
    return _RESULTS[command]
