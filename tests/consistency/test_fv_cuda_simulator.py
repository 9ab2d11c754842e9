"""The finite-volume solvers' CUDA kernels reproduce the CPU solvers (same bodies):
under numba's simulator, in a separate process, the 1D solver's both loops and the 2D/3D
split mesh, to 1e-12 with the same step count; and every kernel compiles to PTX for sm_90."""

import numpy as np
import pytest
import background
from numba import config, cuda, typeof


SIM_SCRIPT = "fv_sim_compare.py"  # started by conftest when collection ends


@pytest.fixture(scope="module")
def differences():
    return background.result(SIM_SCRIPT)


@pytest.mark.parametrize("loop", ["block", "phases"])
@pytest.mark.parametrize("case", ["sod-muscl", "toro-3-godunov", "sod-muscl-walls"])
def test_cpu_and_simulated_cuda_agree(differences, case, loop):
    diff = differences[f"{case}/{loop}"]
    assert diff["loop"] == loop
    assert diff["steps"][0] == diff["steps"][1] > 0
    assert diff["t"][0] == diff["t"][1]
    assert diff["max_rel_diff"] <= 1e-12


@pytest.mark.parametrize("case", ["2d-muscl-hllc", "3d-muscl-exact", "3d-godunov-hllc"])
def test_split_mesh_cpu_and_simulated_cuda_agree(differences, case):
    diff = differences[case]
    assert diff["steps"][0] == diff["steps"][1] > 0
    assert diff["t"][0] == diff["t"][1]
    assert diff["max_rel_diff"] <= 1e-12


@pytest.mark.skipif(config.ENABLE_CUDASIM, reason="compile_ptx is a stub under the simulator")
def test_split_mesh_kernels_compile_for_sm90(monkeypatch):
    import types
    import numba.cuda.dispatcher as dispatcher
    from reference import finite_volume_nd_cuda as fvc
    monkeypatch.setattr(dispatcher, "get_current_device", lambda: types.SimpleNamespace(compute_capability=(9, 0)))
    w, ctl, bad = np.zeros((5, 64)), np.zeros(9), np.zeros(1, np.int64)
    f, i = typeof(1.0), typeof(1)
    args = [(typeof(w), f, typeof(ctl)), (f, f, typeof(ctl)),
            (typeof(w), typeof(w), i, i, i, i, i, i, f, f, typeof(ctl), typeof(bad)), (typeof(ctl), typeof(bad), i)]
    kernels = fvc._build("muscl", "hllc", "mc")
    assert len(kernels) == len(args)
    for kernel, sig in zip(kernels, args):
        ptx, _ = cuda.compile_ptx(kernel.py_func, sig, cc=(9, 0))
        assert ".target sm_90" in ptx and ".entry" in ptx


@pytest.mark.skipif(config.ENABLE_CUDASIM, reason="compile_ptx is a stub under the simulator")
def test_kernels_compile_for_sm90(monkeypatch):
    import types
    import numba.cuda.dispatcher as dispatcher
    from reference import finite_volume_cuda as fvc
    monkeypatch.setattr(dispatcher, "get_current_device", lambda: types.SimpleNamespace(compute_capability=(9, 0)))
    w, face, flux_at = np.zeros((3, 68)), np.zeros((3, 2, 66)), np.zeros((3, 65))
    ctl, bad = np.zeros(7), np.zeros(1, np.int64)
    f, i = typeof(1.0), typeof(1)
    args = [(typeof(w), i, i, i, typeof(ctl)), (typeof(w), f, typeof(ctl)), (f, f, typeof(ctl)),
            (typeof(w), typeof(face), f, f, typeof(ctl)), (typeof(face), typeof(flux_at), f, typeof(ctl)),
            (typeof(w), typeof(flux_at), f, f, typeof(ctl), typeof(bad)), (typeof(ctl), typeof(bad)),
            (i, typeof(w), typeof(face), typeof(flux_at), i, i, i, f, f, f, typeof(ctl), typeof(bad))]
    kernels = fvc._build("muscl", "hllc", "mc")
    assert len(kernels) == len(args)
    for kernel, sig in zip(kernels, args):
        ptx, _ = cuda.compile_ptx(kernel.py_func, sig, cc=(9, 0))
        assert ".target sm_90" in ptx and ".entry" in ptx
