"""The CUDA-simulator comparisons run as separate processes (the simulator must be on
before numba is imported; the PTX tests need it off). They are single-threaded and
slow, so conftest queues every selected one as soon as collection ends, and a
background thread runs them one after another beside the rest of the suite (one at a
time: on the 2-core CI machine, three at once left the suite itself half a core); a
test's fixture then waits for its script's JSON."""
import json
import os
from pathlib import Path
import subprocess
import sys
import threading

ROOT = Path(__file__).resolve().parents[2]
_QUEUE = []
_DONE = {}  # script -> (returncode, stdout, stderr)
_LOCK = threading.Condition()
_WORKER = []


def _work():
    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", PYTHONPATH=str(ROOT))
    while True:
        with _LOCK:
            if not _QUEUE:
                _WORKER.clear()
                return
            script = _QUEUE.pop(0)
        proc = subprocess.run([sys.executable, str(ROOT / "tests/consistency" / script)], env=env,
                              capture_output=True, text=True, cwd=ROOT)
        with _LOCK:
            _DONE[script] = (proc.returncode, proc.stdout, proc.stderr)
            _LOCK.notify_all()


def launch(script):
    with _LOCK:
        if script in _QUEUE or script in _DONE:
            return
        _QUEUE.append(script)
        if not _WORKER:
            _WORKER.append(threading.Thread(target=_work, daemon=True))
            _WORKER[0].start()


def result(script, timeout=1200):
    """The JSON the script printed last; fails with its stderr if it failed."""
    launch(script)
    with _LOCK:
        if not _LOCK.wait_for(lambda: script in _DONE, timeout=timeout):
            raise AssertionError(f"{script} did not finish in {timeout} s")
        code, out, err = _DONE[script]
    if code != 0:
        raise AssertionError(f"{script} failed:\n{err[-3000:]}")
    return json.loads(out.strip().splitlines()[-1])
