"""SPHERIC test 2's measures on series made from the record itself: the RMS difference
is 0 for the record and 10% for it scaled by 1.1; the impact peak is the series' largest
value in the window, against the full record's largest sample."""
import numpy as np
import pytest
import xarray as xr

from reference import experiments
from studies import problems
from studies.report import spheric
from studies.run import liquid_study


def record_as_run(scale=1.0):
    t = np.linspace(0.0, 2.0, 401)
    measured = experiments.spheric_test2()
    data = {f"{'h' if name.startswith('H') else 'p'}_{name}": ("time", scale * np.interp(t, *measured[name]))
            for name in measured}
    return xr.Dataset(data, coords={"time": t}, attrs={"in_obstacle": 0, "n_fluid": 9048, "steps": 1,
                                                       "wall_s": 1.0, "mass_drift": 0.0, "escaped": 0})


def test_the_record_is_its_own_reference():
    run, scaled = record_as_run(), record_as_run(1.1)
    for gauge in ("H1", "H2", "H3", "H4"):
        assert spheric.gauge_error(run, gauge) == pytest.approx(0.0, abs=0.01)  # 5 ms against 4 ms samples
        assert spheric.gauge_error(scaled, gauge) == pytest.approx(0.1, abs=0.01)


def test_the_impact_peak_is_the_largest_in_its_window():
    run = record_as_run()
    t = run["time"].values
    run["p_P1"] = ("time", np.where(np.isclose(t, 0.42), 12000.0, 100.0) + np.where(t > 1.5, 1e5, 0.0))
    e = spheric.impact_peak(run, "P1")
    assert e["run"] == pytest.approx((0.42, 12000.0))  # the later 1e5 lies past the window
    assert e["measured"] == (0.415025, 11239.4)
    assert e["value_error"] == pytest.approx(12000.0 / 11239.4 - 1.0)


def test_the_study_table_has_its_row():
    table = liquid_study.summarize({("spheric-test2", 29, "continuity"): record_as_run()})
    assert float(table["h2_rms"][0]) < 0.01 and float(table["h4_rms"][0]) < 0.01
    line = liquid_study.markdown(table).splitlines()[-1]
    assert line.startswith("| spheric-test2 n=29 continuity | 9048 |") and "from Kleefsman" in line
    assert "past the box's outer layer 0" in line


def test_the_gauges_are_where_the_record_has_them():
    """H1 wets first (0.19 s), then H2, then H3 behind the box: at 1.488, 0.992 and 0.496 m
    from the dry wall, the scene's x = 3.22 m - that."""
    problem = problems.load("spheric-test2")
    measured = experiments.spheric_test2()
    wet = {g: measured[g][0][np.argmax(measured[g][1] > 0.005)] for g in ("H1", "H2", "H3")}
    assert wet["H1"] < wet["H2"] < wet["H3"]
    for gauge, x in (("H1", 1.488), ("H2", 0.992), ("H3", 0.496), ("H4", 2.638)):
        assert problem.gauges[gauge][0] == pytest.approx(3.22 - x)


def test_the_figure_is_written(tmp_path):
    from studies.report import liquid
    path = liquid.figure({"the record": record_as_run()}, problems.load("spheric-test2"), tmp_path / "st2.png")
    assert path.stat().st_size > 10_000 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
