"""Every CUDA kernel compiles to PTX for sm_90, for every variant of the terms and
boundaries: this catches what the simulator lets through (it runs kernels as Python).

No GPU here: device functions ask the current device for its compute capability, so the
test supplies one (9.0) in its place."""
import re
import types

import numpy as np

import numba.cuda.dispatcher as dispatcher
import pytest
from numba import config, cuda, typeof

from sph import cuda as sph_cuda
from sph import batch, engine
from studies import scenes

pytestmark = pytest.mark.skipif(config.ENABLE_CUDASIM, reason="compile_ptx is a stub under the simulator")

ARGS = sph_cuda.KERNEL_ARGS
SHARED = {
    "_count": ("keys", "cell_count", "ctl"), "_zero": ("cell_count", "ctl"),
    "_scan": ("cell_count", "cell_start", "cell_start", "ctl"), "_scatter": ("keys", "cell_start", "keys", "ctl"),
    "_order_cells": ("keys", "cell_start", "cell_count", "ctl"), "_reduce_dt": ("dt_i", "kind", "ctl"),
    "_gather": ("keys", "ctl") + sph_cuda.PERMUTED * 2,
    "_tile_sums": ("cell_count", "cell_start", "ctl"),
    "_tile_scan": ("cell_count", "cell_start", "cell_start", "cell_start", "ctl"),
}


@pytest.fixture(autouse=True)
def hopper(monkeypatch):
    monkeypatch.setattr(dispatcher, "get_current_device", lambda: types.SimpleNamespace(compute_capability=(9, 0)))


def _ptx(kernel, names, host):
    ptx, _ = cuda.compile_ptx(kernel.py_func, tuple(typeof(host[k]) for k in names), cc=(9, 0))
    assert ".target sm_90" in ptx and ".entry" in ptx
    return ptx


# every optional term in one variant, float32 storage in another: a variant is a
# compile of 30-50 s on 2 cores. The batch loop (about 40% of a variant's compile) runs
# block_loop, which every variant compiles in the one-block kernel, on slices of the
# concatenated cases: what it adds does not depend on the terms, so one variant compiles it.
@pytest.mark.parametrize("density,boundary,extra,precision,batch_loop", [
    ("summation", "buffer", [], "float64", False), ("continuity", "periodic", [], "float32", False),
    ("summation", "walls", ["adaptive-h", "pressure-energy", "viscosity-switch", "artificial-conductivity"],
     "float64", True)])
def test_scene_kernels_compile_for_sm90(density, boundary, extra, precision, batch_loop):
    problem = "density-wave" if boundary == "periodic" else "sod"
    prob, method = scenes.method_for(problem, {"n": 100, "boundary": boundary, "precision": precision})
    method["terms"] = method["terms"] + extra
    scene = scenes.build(prob, scenes.with_density(method, density))
    host = engine.initial_state(scene)
    built = sph_cuda._build(engine.compiled_bodies(scene))
    kernels = dict(zip(ARGS, built))
    for name, names in ARGS.items():
        ptx = _ptx(kernels[name], names, host)
        if name in ("k_density", "k_forces"):  # no function call per pair (h ** 1.0 once was libdevice's pow)
            assert not re.search(r"^\s*call", ptx, re.M), name
    # the one-block and cooperative-grid loops: steps, the state, order and cursor, the spares
    loop_types = ((typeof(1),) + tuple(typeof(host[k]) for k in sph_cuda.STATE)
                  + (typeof(host["keys"]), typeof(host["cell_start"]))
                  + tuple(typeof(host[k]) for k in sph_cuda.PERMUTED))
    block, grid = built[-3], built[-2]
    ptx, _ = cuda.compile_ptx(block.py_func, loop_types, cc=(9, 0), launch_bounds=(sph_cuda.SCAN_THREADS,))
    assert ".maxntid 1024" in ptx and "bar.sync" in ptx and "cudaCGSynchronize" not in ptx
    stamps = typeof(np.zeros((0, sph_cuda.GRID_MARKS, 1), dtype=np.int64))
    ptx, _ = cuda.compile_ptx(grid.py_func, loop_types + (stamps,), cc=(9, 0),
                              launch_bounds=(sph_cuda.SCAN_THREADS,))
    assert ".maxntid 1024" in ptx and "bar.sync" in ptx and "call.uni" in ptx and "cudaCGSynchronize" in ptx
    assert "%globaltimer" in ptx
    if not batch_loop:
        return
    # the batch loop: the same with offsets first and the per-case arrays stacked
    stacked = {k: np.stack([host[k]] * 2) for k in batch.PER_CASE}
    batch_types = ((typeof(1), typeof(host["keys"]), typeof(host["keys"]))
                   + tuple(typeof(stacked.get(k, host[k])) for k in sph_cuda.STATE)
                   + (typeof(host["keys"]), typeof(host["cell_start"]))
                   + tuple(typeof(host[k]) for k in sph_cuda.PERMUTED))
    ptx, _ = cuda.compile_ptx(built[-1].py_func, batch_types, cc=(9, 0), launch_bounds=(sph_cuda.SCAN_THREADS,))
    assert ".maxntid 1024" in ptx and "%ctaid.x" in ptx


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_shared_kernels_compile_for_sm90(precision):
    prob, method = scenes.method_for("sod", {"n": 100, "precision": precision})
    host = engine.initial_state(scenes.build(prob, method))
    for name, names in SHARED.items():
        _ptx(getattr(sph_cuda, name), names, host)
