"""CPU and CUDA backends (launch per phase, and the cooperative-grid time loop) agree to
1e-12 in every field, with the CUDA kernels run by numba's simulator in a separate
process (the simulator must be enabled before numba is imported, and the PTX tests need
it off)."""

import pytest
import background


# started by conftest when collection ends: two processes, about equal, so that the
# simulator's share of the suite runs on both cores once the rest is done
SIM_SCRIPTS = ("sim_compare.py walls-summation sod-every-term plane-2d dam-break-liquid solid-tl-quadratic",
               "sim_compare.py sod-summation wave-continuity-periodic sod-float32 sod-tiny solid-2d solid-tl "
               "dam-break-renormalised")


@pytest.fixture(scope="module")
def differences():
    out = {}
    for script in SIM_SCRIPTS:
        out.update(background.result(script))
    return out


CASES = [("sod-summation", "cuda-phases"), ("sod-summation", "cuda-tiled"), ("sod-float32", "cuda-phases"),
         ("sod-tiny", "cuda-fallback")] + [
    (c, p) for c in ("wave-continuity-periodic", "walls-summation", "sod-every-term", "plane-2d", "dam-break-liquid",
                     "dam-break-renormalised", "solid-2d", "solid-tl", "solid-tl-quadratic")
    for p in ("cuda-phases", "cuda-grid")] + [("walls-summation", "cuda-grid-stamped")]


@pytest.mark.parametrize("case,path", CASES)
def test_cpu_and_simulated_cuda_agree(differences, case, path):
    diff = differences[case]
    assert diff["steps"]["cpu"] == diff["steps"][path] > 0
    if path.startswith("cuda-grid"):
        # a team of threads sums each particle's pairs in another order than the CPU's one
        # thread: round-off differences, element-wise where the field is far from zero,
        # against the field's largest value where it is not (v in still gas)
        for field in ("pos", "vel", "rho", "e", "p", "S", "eps_p"):
            assert diff[path]["scaled"][field] <= 1e-12, (case, path, field, diff[path]["scaled"][field])
        for field in ("rho", "e", "p"):
            assert diff[path][field] <= 1e-12, (case, path, field, diff[path][field])
        return
    for field in ("pos", "vel", "rho", "e", "p", "S", "eps_p"):
        assert diff[path][field] <= 1e-12, (case, path, field, diff[path][field])


def test_grid_loop_clock_marks_are_filled_in_order(differences):
    # the build the probes use (stamped=True); its result is compared with the CPU's above
    assert differences["walls-summation"]["marks"] == {"filled": True, "ordered": True}


def test_tiled_scan_spans_several_tiles(differences):
    assert differences["sod-summation"]["tiles"] >= 3  # so tile offsets are exercised


def test_grid_loop_that_cannot_launch_falls_back_to_the_one_block_loop_with_a_warning(differences):
    assert differences["sod-tiny"]["fallback"] == {"warned": True, "loop": "block"}
