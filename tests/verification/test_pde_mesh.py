"""The py-pde mesh solver: second order on smooth flow, agreeing with MUSCL-Hancock;
unusable at shocks (it fails loudly)."""
import numpy as np
import pytest

from studies import mesh, norms, problems


def test_pde_second_order_and_agrees_with_muscl_on_the_density_wave():
    problem = problems.load("density-wave")
    cells = [64, 128, 256]
    sols = [mesh.run_reference(problem, "pde", n) for n in cells]
    errs = [norms.errors(s, problem)["L1"]["rho"] for s in sols]
    order = -np.polyfit(np.log(cells), np.log(errs), 1)[0]
    assert order >= 1.9, errs
    muscl = mesh.run_reference(problem, "muscl", 256)
    # both are within their own discretisation errors (about 1e-4) of the exact solution
    assert np.max(np.abs(sols[-1].rho.values - muscl.rho.values)) < 5e-4


def test_pde_cannot_serve_at_shocks():
    problem = problems.load("sod")
    with pytest.raises(FloatingPointError, match="pde"):
        mesh.run_reference(problem, "pde", 200)
