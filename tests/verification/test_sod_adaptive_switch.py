"""The most accurate SPH variant on classic Sod (scene sod-adaptive-switch) against the
exact solution: its error at 360 particles (CI), at 720 and its order over four
resolutions (slow). The project's target at 720 is 1.5e-3, set beside an SPH framework's best
scheme (1.7e-3 on the development machine; its name and version were not recorded, so the
target is a specification, not a peer anchor); this variant reaches 1.4994e-3."""
import numpy as np
import pytest

from studies.io import norms
from studies.run import particles
from studies import scenes


def _l1(n):
    problem, method = scenes.method_for("sod-adaptive-switch", {"n": n})
    sol, _ = particles.run_sph(problem, method, backend="cpu")
    return norms.errors(sol, problem)["L1"]["rho"]


def test_sod_360_error():
    # the 720 target carried to half the particles at first order, the order a captured
    # shock allows (measured below: 0.99): 3.0e-3; measured 2.985e-3
    assert _l1(360) <= 3.0e-3


@pytest.mark.slow
def test_sod_720_error():
    # the target itself, 0.04% above the measured value: the runs are deterministic, and moving
    # every h by up to 1e-10 (the Newton tolerance) left L1 unchanged to 7 digits
    assert _l1(720) <= 1.5e-3  # 1.4994e-3


@pytest.mark.slow
def test_sod_first_order_convergence():
    ns = np.array([360, 720, 1440, 2880])
    errs = np.array([_l1(int(n)) for n in ns])
    order = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    # measured 0.99 (2.985e-3 ... 3.80e-4); first order is what a captured shock allows
    assert order >= 0.9, (errs, order)
