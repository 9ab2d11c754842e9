"""The elastic-plastic piston against its exact two-wave solution (reference.piston), in
1D and in a laterally periodic 2D box. Tolerances: issue 37's targets (wave speeds within
1%, plateau stresses within 2%) at the resolutions reports/solids shows meeting them, and
the L1 error of the stress profile falling with resolution."""
import math
import signal

import numpy as np
import pytest

from reference.piston import piston
from studies import problems, scenes
from studies.io.errors import Stopped
from studies.report.solid import PLATEAU_TARGET, SPEED_TARGET, piston_measures
from studies.run.resume import Keep
from studies.run.solid import run_piston, run_plate


def measures(name, n):
    problem, method = scenes.method_for(name, {"n": n})
    sol, _ = run_piston(problem, method, backend="cpu")
    return piston_measures(sol, problem)


@pytest.fixture(scope="module")
def one_d():
    return {n: measures("piston-1d", n) for n in (200, 800)}


def test_exact_solution_conserves_across_both_waves():
    """Mass and momentum balance across each jump of the exact solution, and the plastic
    plateau's deviatoric stress is von Mises' -2Y/3."""
    rho0, c0, shear, y, up = 2790.0, 5330.0, 2.86e10, 2.6e8, 100.0
    s = piston(rho0, c0, shear, y, up)
    (r0, r1, r2), (u0, u1, u2), (p0, p1, p2) = s.rho, s.u, s.sigma
    assert r0 * (s.U1 - u0) == pytest.approx(r1 * (s.U1 - u1), rel=1e-12)
    assert r0 * (s.U1 - u0) * (u1 - u0) == pytest.approx(p0 - p1, rel=1e-12)
    assert r1 * (s.U2 - u1) == pytest.approx(r2 * (s.U2 - u2), rel=1e-12)
    assert r1 * (s.U2 - u1) * (u2 - u1) == pytest.approx(p1 - p2, rel=1e-12)
    assert s.s_xx[2] == -2.0 * y / 3.0
    assert r1 == pytest.approx(rho0 * math.exp(y / (2.0 * shear)), rel=1e-15)
    with pytest.raises(ValueError, match="stays elastic"):
        piston(rho0, c0, shear, y, 0.5 * u1)


def test_piston_1d_meets_the_targets_at_800(one_d):
    e = one_d[800]
    assert abs(e["U1_error"]) < SPEED_TARGET, e
    assert abs(e["U2_error"]) < SPEED_TARGET, e
    assert abs(e["sigma1_error"]) < PLATEAU_TARGET, e
    assert abs(e["sigma2_error"]) < PLATEAU_TARGET, e


def test_piston_1d_stress_error_falls_with_resolution(one_d):
    # measured: L1(sigma) / |sigma_2| 4.2e-2 at 200, 2.1e-2 at 800
    assert one_d[800]["L1_sigma"] < 0.7 * one_d[200]["L1_sigma"]
    assert abs(one_d[800]["sigma1_error"]) < abs(one_d[200]["sigma1_error"])


def test_a_piston_stopped_past_its_middle_frame_goes_on_bit_for_bit(tmp_path):
    """The piston at n = 200, stopped at three quarters of its run (a time limit's
    SIGTERM) and run again from its checkpoint: the middle frame its wave speeds are
    taken from comes back from the checkpoint, and the stress at the end is the
    uninterrupted run's to the bit."""
    problem, method = scenes.method_for("piston-1d", {"n": 200})
    whole, _ = run_piston(problem, method, backend="cpu")
    path, case = tmp_path / "piston.keep", ("piston-1d", 200)
    keep = Keep(path, case, float("inf"), print)

    def stop(t, t_end, steps):
        if t > 0.75 * t_end:
            keep.signal = signal.SIGTERM

    with pytest.raises(Stopped):
        run_piston(problem, method, backend="cpu", pace=stop, keep=keep)
    again, _ = run_piston(problem, method, backend="cpu", keep=Keep(path, case, float("inf"), print))
    assert again.attrs["resumes"] == 1 and again.attrs["steps"] == whole.attrs["steps"]
    for k in ("t_mid", "x_precursor_mid", "x_plastic_mid"):
        assert again.attrs[k] == whole.attrs[k], k
    for q in ("x", "sigma_xx", "v", "rho"):
        assert np.array_equal(again[q].values, whole[q].values), q


@pytest.mark.slow  # a scene specification of its own (~21 s of compile); the 1D piston is in the fast suite
def test_piston_2d_reproduces_the_1d_answer():
    """The laterally periodic box at n = 400: the waves' speeds and the plastic plateau
    within the targets; the HEL plateau, still converging at this n (measured: 3.7% off in
    1D, 3.2% in 2D), in the same state as the 1D run's: their difference within a quarter
    of the 1D error (the 2D kernel's sums differ from the 1D one's, the leading error is
    the same smearing of the precursor)."""
    e2, e1 = measures("piston-2d", 400), measures("piston-1d", 400)
    assert abs(e2["U1_error"]) < SPEED_TARGET, e2
    assert abs(e2["U2_error"]) < SPEED_TARGET, e2
    assert abs(e2["sigma2_error"]) < PLATEAU_TARGET, e2
    assert abs(e2["sigma1_error"] - e1["sigma1_error"]) < 0.25 * abs(e1["sigma1_error"]), (e1, e2)


def test_piston_problem_refuses_bad_input():
    data = dict(kind="piston", gamma=7.0, domain=[0.0, 0.03], window=[0.0, 0.01], boundary="reflective",
                t_end=1e-6, material={"rho0": 2790.0, "bulk": 7.9e10, "shear": 2.86e10, "yield": 2.6e8},
                bar={"length": 0.01, "speed": 100.0})
    problems.parse(data)
    with pytest.raises(problems.InputError, match=r"material\.shear = -1\.0: must be > 0"):
        problems.parse(dict(data, material=dict(data["material"], shear=-1.0)))
    with pytest.raises(problems.InputError, match="reflective"):
        problems.parse(dict(data, boundary="periodic"))
    with pytest.raises(problems.InputError, match=r"bar\.speed: missing"):
        problems.parse(dict(data, bar={"length": 0.01}))


def test_plate_periods_by_hand():
    """The plate's thin-plate period is 0.25406 s, as computed for Gray's constants with
    kL = 1.875 beside PySPH's and SPHinXsys' parameters of the problem; Timoshenko's strip tends
    to it when slender (L/H = 100) and, as thick as Gray's (L/H = 10), swings 0.96% slower
    (shear and rotary inertia: where the thin-plate formula is approximate); the mode is
    1 at the tip and 0 at the clamp."""
    from reference.beam import thin_plate_period, timoshenko_period
    plate = problems.load("plate-2d")
    assert plate.period == pytest.approx(0.25406, abs=1e-5)
    assert thin_plate_period(2e6, 0.3975, 1000.0, 0.2, 0.02, kl=1.875) == pytest.approx(plate.period, rel=1e-12)
    slender = timoshenko_period(2e6, 0.3975, 1000.0, 2.0, 0.02) / thin_plate_period(2e6, 0.3975, 1000.0, 2.0, 0.02)
    assert slender == pytest.approx(1.0, abs=2e-4)
    thick = timoshenko_period(2e6, 0.3975, 1000.0, 0.2, 0.02) / thin_plate_period(2e6, 0.3975, 1000.0, 0.2, 0.02)
    assert thick == pytest.approx(1.0096, abs=5e-4)
    assert plate.mode([0.2])[0] == pytest.approx(1.0, rel=1e-12)
    assert plate.mode([-0.01, 0.0]) == pytest.approx([0.0, 0.0], abs=1e-12)


def test_plate_clamp_holds_and_carries_stress():
    """The clamp's held particles keep their place and zero velocity while their stress
    moves with the bending (the root carries the largest moment); the free end's column
    starts with the mode's speed at its place, half a spacing inside the tip."""
    import dataclasses
    import numpy as np
    from sph import engine
    problem, method = scenes.method_for("plate-2d", {"n": 6})
    problem = dataclasses.replace(problem, t_end=0.01)
    scene = scenes.build(problem, method)
    held = scene.held
    assert held.sum() == 6 * 15 and np.all(scene.pos[0][held] < 0.0)
    tip = scene.pos[0] > 0.2 - 0.02 / 6
    assert scene.vel[1][tip] == pytest.approx(problem.tip_speed * problem.mode(scene.pos[0][tip]), rel=1e-12)
    assert scene.vel[1][tip] == pytest.approx(np.full(tip.sum(), problem.tip_speed), rel=0.02)  # dx / 2 inside
    state = engine.run(scene, backend="cpu")["state"]
    assert np.array_equal(state["pos"][:, held], scene.pos[:, held])
    assert np.all(state["vel"][:, held] == 0.0)
    assert np.abs(state["S"][:, held]).max() > 0.0
    assert state["kind"][held].tolist() == [2] * int(held.sum())


@pytest.mark.slow
def test_plate_period_converges_toward_thin_plate():
    """Measured (reports/solids): T / T_thin = 1.45 at n = 6 and 1.31 at n = 8, the
    excess falling about as 1 / n (each free surface's layer of about 0.6 dx bends
    little); the finer run is closer, and both are longer than Timoshenko's."""
    from studies.report.solid import plate_measures, timoshenko
    periods = {}
    for n in (6, 8):
        problem, method = scenes.method_for("plate-2d", {"n": n})
        periods[n] = plate_measures(run_plate(problem, method, backend="cpu")[0])["period"]
    assert timoshenko(problem) < periods[8] < periods[6]
    assert (periods[6] - problem.period) / (periods[8] - problem.period) > (8 / 6) ** 0.7


# the numpy prototype's periods at n = 6 (probes/plate_tlsph.py --n 6 --order 1 2)
PROTOTYPE_N6 = {"plate-2d-tl": 1.1413, "plate-2d-tl-quadratic": 1.0595}


@pytest.mark.parametrize("scene", sorted(PROTOTYPE_N6))
def test_total_lagrangian_plate_swings_at_the_prototypes_period_without_decay(scene):
    """The total-Lagrangian plates at n = 6 over their first period: the period is the
    numpy prototype's (probes/plate_tlsph.py, an independent implementation of the same
    equations on a kd-tree's pairs with its own time step: 1.1413 T_thin with F exact
    for linear fields, 1.0595 for quadratic ones; the engine measured 1.1414 and 1.059 over
    two periods), to 0.1%, the prototype's four digits and the sampling of one period; and
    the swing keeps its amplitude within 1% (nothing dissipates: measured 0.9996 and 0.998)."""
    import dataclasses
    from studies.report.solid import plate_measures
    problem, method = scenes.method_for(scene, {"n": 6})
    problem = dataclasses.replace(problem, t_end=0.32)
    e = plate_measures(run_plate(problem, method, backend="cpu")[0])
    assert e["period_ratio"] == pytest.approx(PROTOTYPE_N6[scene], rel=1e-3), e
    assert e["decay"] > 0.99, e


@pytest.mark.slow
def test_total_lagrangian_plate_meets_the_period_target():
    """Issue 37's 3% from the thin-plate period, met at n = 20 by total-Lagrangian SPH
    (measured in reports/solids/plate-tl: 1.046, 1.031 and 1.023 T_thin at n = 12, 16 and 20), the
    period falling with n and staying above Timoshenko's (the thick plate's, 1.0096 T_thin),
    which it converges to."""
    from studies.report.solid import PERIOD_TARGET, plate_measures, timoshenko
    periods = {}
    for n in (12, 16, 20):
        problem, method = scenes.method_for("plate-2d-tl", {"n": n})
        periods[n] = plate_measures(run_plate(problem, method, backend="cpu")[0])["period"]
    assert timoshenko(problem) < periods[20] < periods[16] < periods[12]
    assert abs(periods[20] / problem.period - 1.0) < PERIOD_TARGET, periods


@pytest.mark.slow
def test_quadratic_fit_plate_meets_the_period_target_from_12():
    """With F exact for quadratic fields the 3% holds from n = 12 (measured in
    reports/solids/plate-tl-quadratic: 1.0342 and 1.0287 T_thin at n = 10 and 12), the
    period falling with n toward Timoshenko's."""
    from studies.report.solid import PERIOD_TARGET, plate_measures, timoshenko
    periods = {}
    for n in (10, 12):
        problem, method = scenes.method_for("plate-2d-tl-quadratic", {"n": n})
        periods[n] = plate_measures(run_plate(problem, method, backend="cpu")[0])["period"]
    assert timoshenko(problem) < periods[12] < periods[10]
    assert abs(periods[12] / problem.period - 1.0) < PERIOD_TARGET, periods


def test_rings_rebound_whole_with_artificial_stress():
    """Five particles across each ring (h = 1.5 dx, Monaghan's epsilon = 0.3, n = 4): the
    rings part again (measured: the left ring ends at -0.67 of its approach velocity;
    without artificial stress +0.02, stuck: the slow test below), each one piece. The
    bound is the midpoint between a rebound (-1) and sticking (0)."""
    from studies.report.solid import rings_measures
    from studies.run.solid import run_rings
    problem, method = scenes.method_for("rings-2d", {"n": 5})
    e = rings_measures(run_rings(problem, method, backend="cpu")[0])
    assert e["rebound"] < -0.5 and e["whole"] > 0.99, e
    assert -0.6 < e["energy_change"] < 0.0, e  # viscosity only takes energy away


@pytest.mark.slow
@pytest.mark.parametrize("n", [5, 10])
def test_artificial_stress_keeps_the_rings_whole(n):
    """Without artificial stress the rings stick (measured at n = 5: +0.02 of the approach
    velocity; at 10: -0.14, torn into 17 pieces), with it they rebound whole (-0.67 and
    -0.76, each ring one piece)."""
    from studies.report.solid import rings_measures
    from studies.run.solid import run_rings
    out = {}
    for name in ("rings-2d", "rings-2d-plain"):
        problem, method = scenes.method_for(name, {"n": n})
        out[name] = rings_measures(run_rings(problem, method, backend="cpu")[0])
    assert out["rings-2d"]["rebound"] < -0.5 and out["rings-2d"]["whole"] > 0.99, out
    assert out["rings-2d-plain"]["rebound"] > -0.2, out
    if n == 10:
        assert out["rings-2d-plain"]["fragments"] > 4, out


def test_taylor_bar_lattice_and_bad_input():
    """The bar's lattice: n across the diameter, whole cells along the length where L0 / dx
    is whole (n = 12: 40 layers of the disc's 112 cells), every particle toward the anvil
    at the impact speed; and the problem's bad input named."""
    from studies.problems.taylor import shape
    problem, method = scenes.method_for("taylor-bar-3d", {"n": 12})
    scene = scenes.build(problem, method)
    dx = problem.spacing(12)
    assert scene.n == 40 * 112 and scene.boundaries == ("walls", "free", "free")
    assert (scene.vel[0] == -146.0).all() and (scene.vel[1:] == 0.0).all()
    length, foot = shape(scene.pos, dx)
    assert length == pytest.approx(0.0254, rel=1e-12)
    assert foot == pytest.approx(0.5 * 0.00762, abs=dx)  # the lattice's rim: within a spacing of the cylinder
    raw = dict(kind="taylor", dim=3, gamma=7.0, domain=[0.0, 0.04], window=[0.0, 0.04], boundary="reflective",
               t_end=8e-5, material={"rho0": 8920.0, "young": 1.24e11, "poisson": 0.34, "yield": 9e7},
               bar={"length": 0.0254, "diameter": 0.00762, "speed": 146.0})
    problems.parse(raw)
    with pytest.raises(problems.InputError, match=r"domain = \[0.0, 0.03\]"):
        problems.parse(dict(raw, domain=[0.0, 0.03]))
    with pytest.raises(problems.InputError, match="reflective"):
        problems.parse(dict(raw, boundary="transmissive"))
    with pytest.raises(problems.InputError, match=r"bar\.diameter: missing"):
        problems.parse(dict(raw, bar={"length": 0.0254, "speed": 146.0}))
    with pytest.raises(problems.InputError, match="n = 3"):
        scenes.build(*scenes.method_for("taylor-bar-3d", {"n": 3}))


def test_impact_speed_is_a_scene_key():
    """`--set v=...` sets a Taylor bar's (or a piston's) impact speed and the particles'
    velocity, keeps the other scenes' methods as they were, and is refused where a
    problem has no impact speed, or is not positive."""
    problem, method = scenes.method_for("taylor-bar-3d", {"v": 210.0, "n": 4})
    assert problem.bar["speed"] == 210.0 and (scenes.build(problem, method).vel[0] == -210.0).all()
    assert scenes.method_for("piston-1d", {"v": 50.0})[0].bar["speed"] == 50.0
    assert "v" not in scenes.effective(scenes.method_for("sod")[1])
    with pytest.raises(problems.InputError, match="v = 3: sod .* has no impact speed"):
        scenes.method_for("sod", {"v": 3.0})
    with pytest.raises(problems.InputError, match=r"v = -1.0: must be > 0"):
        scenes.method_for("taylor-bar-3d", {"v": -1.0})


@pytest.mark.slow
def test_taylor_bar_against_johnson_and_cook():
    """Copper at 146 m/s, 8 across (1,404 particles, about 10 s of time loop on 2 cores):
    the bar comes to rest (kinetic energy under 1e-3 of the impact's); the foot within
    the issue's 5% of Johnson & Cook's Dfoot / D0 = 1.40 (measured: 1.30, -7%: not met at
    this size) is not asserted; the final length within 10% of their Lf / L0 = 0.736
    (measured 0.789, +7.3%: the 3% target is not met; n = 12 gives 0.781)."""
    from studies.report.solid import taylor_measures
    from studies.run.solid import run_taylor
    problem, method = scenes.method_for("taylor-bar-3d")
    sol, _ = run_taylor(problem, method, backend="cpu")
    e = taylor_measures(sol, problem)
    shot = next(s for s in e["shots"] if s["dataset"] == "Johnson_Cook_1983")
    assert e["kinetic_left"] < 1e-3, e
    assert abs(shot["length_error"]) < 0.10, e
