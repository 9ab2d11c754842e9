"""A liquid at rest and a small dam break against their references, at the coarse
resolutions CI affords (one compiled set of bodies for all: the scenes share their
terms). Bounds: the issue's 1% of rho0 g H for the tank's pressure (TrixiParticles'
validation accepts 4.4% for WCSPH) and 0.1 spacing for the drift below the surface;
Koshizuka & Oka's MPS front (numerical, inviscid as this) within 5%; the experiments,
which every inviscid run outpaces (the gate's opening and the floor's friction are not in
the model), within 15% on average. The full resolutions: `sph-verify liquids`, in
reports/liquids (docs/results.md)."""
import dataclasses
import signal

import numpy as np
import pytest

from sph.kernels import SUPPORT
from sph.state import HELD
from studies import problems, scenes
from studies.io.errors import Stopped
from studies.report import liquid as report
from studies.run.liquid import run_liquid
from studies.run.resume import Keep


@pytest.fixture(scope="module")
def tank():
    problem, method = scenes.method_for("hydrostatic-2d", {"n": 20})
    return run_liquid(problem, method, backend="cpu")[0]


@pytest.fixture(scope="module")
def dam():
    problem, method = scenes.method_for("dam-break-2d", {"n": 20})
    return run_liquid(problem, method, backend="cpu", frames=100)[0]


def test_a_tank_at_rest_keeps_its_hydrostatic_pressure(tank):
    e = report.hydrostatic(tank)
    # measured at n = 20 after t sqrt(g / H) = 20: 0.69% largest, 0.23% median; 0.021 spacing
    assert e["p_max"] < 0.01 and e["p_median"] < 0.005
    assert e["drift_max_deep"] < 0.1
    # the two rows under the surface settle by 0.15 spacing, once, and stay there
    assert e["drift_max"] < 0.2
    assert tank.attrs["mass_drift"] == 0.0 and tank.attrs["escaped"] == 0
    # the probes read the same pressure: the bottom one on the floor, the other mid-depth
    rho_g_h = tank.attrs["rho0"] * tank.attrs["g"] * tank.attrs["H"]
    np.testing.assert_allclose(tank["p_middle"].values[-20:] / rho_g_h, 0.5, atol=0.01)
    assert abs(tank["p_bottom"].values[-1] / rho_g_h - 1.0) < 0.05  # its support half out of the liquid


def test_the_dam_break_front_follows_the_references(dam):
    assert report.front_mps_error(dam) < 0.05  # measured 2.5%
    errors = report.front_errors(dam)
    assert errors["Koshizuka & Oka 1996"][1] < 0.15  # measured 11.6% on average, ahead of it
    T, Z = report.front(dam)
    assert Z[0] == pytest.approx(1.0, abs=1e-12)
    before_wall = Z < 3.9  # it meets the right wall (Z = 4) at T = 3
    assert before_wall.sum() > 80 and np.all(np.diff(Z[before_wall]) >= -1e-12)  # and only advances before
    assert dam.attrs["mass_drift"] == 0.0 and dam.attrs["escaped"] == 0


def test_a_run_carries_the_probe_series_and_the_liquid_constants(dam):
    problem = problems.load("dam-break-2d")
    assert dam.sizes["time"] == 100 and dam["time"].values[0] == 0.0
    assert dam["time"].values[-1] == pytest.approx(problem.t_end)
    assert dam["h_middle"].attrs["position"] == [0.292]
    for key, value in (("g", 9.81), ("rho0", 1000.0), ("H", 0.292), ("L", 0.146)):
        assert dam.attrs[key] == value
    # the gauge halfway along the tank: dry until the surge passes it at Z = 2, then wet
    T, Z = report.front(dam)
    wet = dam["h_middle"].values > 0
    assert not wet[Z < 1.9].any() and wet[Z > 2.2].all()


def test_a_dam_break_stopped_and_resumed_keeps_its_probe_series(dam, tmp_path):
    """Stopped a third of the way (a time limit's SIGTERM) and run again, the dam break's
    probe series and final state are the uninterrupted run's, to the bit: the series
    taken before the stop come back from the checkpoint, the frames after it follow."""
    problem, method = scenes.method_for("dam-break-2d", {"n": 20})
    path, case = tmp_path / "dam.keep", ("dam-break-2d", 20)
    keep = Keep(path, case, float("inf"), print)

    def stop(t, t_end, steps):
        if t > t_end / 3:
            keep.signal = signal.SIGTERM

    with pytest.raises(Stopped):
        run_liquid(problem, method, backend="cpu", frames=100, pace=stop, keep=keep)
    sol = run_liquid(problem, method, backend="cpu", frames=100, keep=Keep(path, case, float("inf"), print))[0]
    assert sol.attrs["resumes"] == 1 and sol.attrs["steps"] == dam.attrs["steps"]
    for q in ("time", "front_x", "h_middle", "x", "y", "rho", "p"):
        assert np.array_equal(sol[q].values, dam[q].values), q


@pytest.fixture(scope="module")
def dam_on_a_box():
    """Koshizuka & Oka's column running into a box on the floor (5 x 4 held particles,
    the dynamic boundary of the 3D SPHERIC test 2), with a probe on the box's face and a
    gauge just before it."""
    problem, method = scenes.method_for("dam-break-2d", {"n": 20})
    problem = dataclasses.replace(problem, obstacle=((0.36, 0.40), (0.0, 0.03)), probes={"face": (0.36, 0.01)},
                                  gauges={"before": (0.34,)}, t_end=0.35)
    sol, result = run_liquid(problem, method, backend="cpu", frames=100)
    return problem, sol, result


def test_no_liquid_gets_into_a_box_and_the_box_stays_put(dam_on_a_box):
    problem, sol, result = dam_on_a_box
    held = result["state"]["kind"] == HELD
    assert held.sum() == 20 and sol.attrs["n_fluid"] == 20 * 40
    start = scenes.build(problem, scenes.method_for("dam-break-2d", {"n": 20})[1])
    np.testing.assert_array_equal(result["state"]["pos"][:, held], start.pos[:, start.held])
    assert sol.attrs["in_obstacle"] == 0 and sol.attrs["escaped"] == 0 and sol.attrs["mass_drift"] == 0.0
    assert sol["front_x"].values[-1] > 0.5  # the surge went over the box and on


def test_the_box_face_holds_at_least_the_water_standing_against_it(dam_on_a_box):
    """Dry until the surge comes within a support; then, as the water piles up against
    the face, at least its hydrostatic pressure rho0 g (h - z) with h the depth just
    before the box (Bernoulli: the stopped stream adds rho0 u^2 / 2 to it)."""
    problem, sol, _ = dam_on_a_box
    p, h, front = sol["p_face"].values, sol["h_before"].values, sol["front_x"].values
    reach = SUPPORT * float(sol["h"].max())
    assert np.all(p[front < 0.36 - reach] == 0.0)
    later = sol["time"].values > 0.25
    assert np.all(p[later] >= problem.rho0 * problem.g * (h[later] - 0.01))


def _settled(n):
    problem, method = scenes.method_for("dam-break-2d-buchner", {"n": n})
    sol = run_liquid(problem, method, backend="cpu", frames=400)[0]
    assert sol.attrs["escaped"] == 0 and sol.attrs["mass_drift"] == 0.0
    return {probe: rel for probe, (_, _, rel) in report.settled_errors(sol).items()}


def test_buchners_wall_pressure_low_on_the_wall_follows_de_courcys_run_at_h_over_20():
    """Buchner's tank at H/20 (n = 40, 800 particles, seconds): the wall pressure 6, 30 and
    60 mm up, averaged over T = 3-4.5, against De Courcy et al.'s incompressible
    delta-SPH at H/400. Measured 9.4%, 7.8% and 19.4% (4.0%, 1.7%, 0.8% at H/80); at P1's
    160 mm this spacing still rings with the impact (test below, at H/40)."""
    rel = _settled(40)
    assert rel["D1"] < 0.15 and rel["D2"] < 0.15 and rel["D3"] < 0.25, rel


@pytest.mark.slow
def test_buchners_wall_pressure_at_four_heights_follows_de_courcys_run_at_h_over_40():
    """At H/40 (n = 80, 3,200 particles, ~40 s on 2 cores) all four heights, P1's among
    them, within 10% of De Courcy et al.'s H/400 run over T = 3-4.5 (measured 6.5%, 2.7%,
    1.4% and 4.8%), where Buchner's experiment reads P1 twice as high."""
    rel = _settled(80)
    assert max(rel.values()) < 0.10, rel


@pytest.mark.slow
def test_spheric_test2_at_n29_against_kleefsman():
    """SPHERIC test 2 at n = 29 (9,048 particles, ~4 min on 2 cores): the reservoir's
    gauge H4 within the issue's 10% RMS of the record (measured 2.9%), the surge at the
    box on time, P1 rising within the 2D dam break's 5% of the measured peak's 0.415 s
    (measured 0.2%); H2 is not within 10% here (22.8%; 17.2% at n = 58 on a card), so it
    is held only to stay under 25%. Nothing leaves the tank, the mass is exact, and no
    liquid gets past the box's outer layer but the few that dent it (3)."""
    from studies.report import spheric
    problem, method = scenes.method_for("spheric-test2", {"n": 29})
    sol = run_liquid(problem, method, backend="cpu")[0]
    assert spheric.gauge_error(sol, "H4") < 0.10
    assert spheric.gauge_error(sol, "H2") < 0.25
    assert spheric.impact_peak(sol, "P1")["time_error"] < 0.05
    assert sol.attrs["escaped"] == 0 and sol.attrs["mass_drift"] == 0.0 and sol.attrs["in_obstacle"] <= 5
