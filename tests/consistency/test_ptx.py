"""Every CUDA kernel compiles to PTX for sm_90, for every variant of the terms and
boundaries: this catches what the simulator lets through (it runs kernels as Python).

No GPU here: device functions ask the current device for its compute capability, so the
test supplies one (9.0) in its place. The scene variants compile in ptx_compile.py, a
process of their own that runs beside the rest of the suite."""
import re
import types

import background
import numba.cuda.dispatcher as dispatcher
import ptx_compile
import pytest
from numba import config, cuda, typeof

from sph import cuda_reduce, cuda_sort, engine, state
from sph.ptx import LOOP_KERNELS, PHASE_KERNELS
from studies import scenes

pytestmark = pytest.mark.skipif(config.ENABLE_CUDASIM, reason="compile_ptx is a stub under the simulator")

# the kernels every scene shares, with the state fields their arguments are typed from
# ("state": the whole record)
SHARED = {
    cuda_sort: {
        "_count": ("keys", "cell_count", "ctl"), "_zero": ("cell_count", "ctl"),
        "_scan": ("cell_count", "cell_start", "cell_start", "ctl"), "_scatter": ("keys", "cell_start", "keys", "ctl", "ctl"),
        "_order_cells": ("keys", "cell_start", "cell_count", "ctl", "ctl"),
        "_gather": ("keys", "ctl", "ctl", "state", "state"), "_disorder": ("keys", "ctl", "ctl"),
        "_put_back": ("ctl", "ctl", "state", "state"),
        "_tile_sums": ("cell_count", "cell_start", "ctl"),
        "_tile_scan": ("cell_count", "cell_start", "cell_start", "cell_start", "ctl")},
    cuda_reduce: {"_reduce_dt": ("dt_i", "kind", "ctl")},
}


@pytest.fixture(autouse=True)
def hopper(monkeypatch):
    monkeypatch.setattr(dispatcher, "get_current_device", lambda: types.SimpleNamespace(compute_capability=(9, 0)))


def _ptx(kernel, names, host):
    args = {**host, "state": state.record(host)}
    ptx, _ = cuda.compile_ptx(kernel.py_func, tuple(typeof(args[k]) for k in names), cc=(9, 0))
    assert ".target sm_90" in ptx and ".entry" in ptx
    return ptx


PTX_SCRIPT = "ptx_compile.py"  # started by conftest when collection ends
VARIANTS = ptx_compile.VARIANTS


@pytest.fixture(scope="module")
def compiled():
    return background.result(PTX_SCRIPT)


@pytest.mark.parametrize("variant", VARIANTS)
def test_scene_kernels_compile_for_sm90(compiled, variant):
    ptx = compiled[variant]
    batch_loop = VARIANTS[variant][-1]
    names = list(PHASE_KERNELS + LOOP_KERNELS[:2]) + (["k_batch_loop"] if batch_loop else [])
    assert sorted(ptx) == sorted(names)
    for name in names:
        assert ".target sm_90" in ptx[name] and ".entry" in ptx[name], name
    for name in ("k_density", "k_forces"):  # no function call per pair (a float power is libdevice's pow)
        assert not re.search(r"^\s*call", ptx[name], re.M), name
    # the one-block and cooperative-grid loops, and the batch loop (all cases' blocks)
    block, grid = ptx["k_block_loop"], ptx["k_grid_loop"]
    assert ".maxntid 1024" in block and "bar.sync" in block and "cudaCGSynchronize" not in block
    assert ".maxntid 1024" in grid and "bar.sync" in grid and "call.uni" in grid and "cudaCGSynchronize" in grid
    # the clock marks are compiled in only for the probes (their build runs under the
    # simulator: test_cuda_simulator's clock-marks test)
    assert "%globaltimer" not in grid
    if batch_loop:  # a case's blocks meet at a barrier of their own (fenced atomics), not the grid's
        batch = ptx["k_batch_loop"]
        assert ".maxntid 1024" in batch and "%ctaid.x" in batch and "%nctaid.x" in batch
        assert "membar.gl" in batch and "atom.global.exch" in batch and "cudaCGSynchronize" not in batch


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_shared_kernels_compile_for_sm90(precision):
    prob, method = scenes.method_for("sod", {"n": 100, "precision": precision})
    host = engine.initial_state(scenes.build(prob, method))
    for module, kernels in SHARED.items():
        for name, names in kernels.items():
            _ptx(getattr(module, name), names, host)
