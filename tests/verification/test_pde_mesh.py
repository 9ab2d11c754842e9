"""The py-pde mesh solver: second order on smooth flow, agreeing with MUSCL-Hancock;
unusable at shocks (it fails loudly)."""
import numpy as np
import pytest

from studies.run import mesh
from studies.io import norms
from studies import problems


def test_pde_second_order_and_agrees_with_muscl_on_the_density_wave():
    problem = problems.load("density-wave")
    # two resolutions: each py-pde run compiles its own stepper (10-18 s); measured L1
    # 1.28e-3 and 3.21e-4 (order 2.00), 8.0e-5 at 256 cells
    cells = [64, 128]
    sols = [mesh.run_reference(problem, "pde", n) for n in cells]
    errs = [norms.errors(s, problem)["L1"]["rho"] for s in sols]
    order = np.log2(errs[0] / errs[1])
    assert order >= 1.9, errs
    muscl = mesh.run_reference(problem, "muscl", 128)
    # both are within their own discretisation errors (max 9.1e-4 apart measured at 128
    # cells, 3.1e-4 at 256: second order) of the exact solution
    assert np.max(np.abs(sols[-1].rho.values - muscl.rho.values)) < 1.5e-3


def test_pde_cannot_serve_at_shocks():
    problem = problems.load("sod")
    with pytest.raises(FloatingPointError, match="pde"):
        mesh.run_reference(problem, "pde", 200)


@pytest.mark.slow  # py-pde compiles its stepper anew for every mesh: ~25 s a run
def test_py_pde_second_order_on_the_isentropic_vortex_and_a_named_failure_at_a_shock():
    """Central differences and RK4 in a periodic box: second order on the smooth vortex
    (2.15 from 32^2 to 64^2, 2.00 to 128^2 measured); at Sedov's shock the run stops with
    a named FloatingPointError, as in 1D."""
    vortex = problems.load("isentropic-vortex")
    errs = [norms.errors(mesh.run_reference(vortex, "pde", n), vortex)["L1"]["rho"] for n in (32, 64)]
    assert np.log2(errs[0] / errs[1]) >= 1.9, errs
    with pytest.raises(FloatingPointError, match="pde: non-positive or non-finite state"):
        mesh.run_reference(problems.load("sedov-2d"), "pde", 32)
