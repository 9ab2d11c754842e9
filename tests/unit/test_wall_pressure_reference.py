"""De Courcy et al.'s run of Buchner's tank as a reference: its four wall sensors are the
scene's probes D1-D3 and P1, and the mean over the settled window compares a run with
it."""
import numpy as np
import pytest
import xarray as xr

from reference import experiments
from studies import problems
from studies.report import liquid as report


def test_the_scene_probes_sit_at_de_courcys_sensor_heights():
    problem = problems.load("dam-break-2d-buchner")
    table = experiments._table("dambreak2d_decourcy2024_pressure_trixi.csv")
    for probe, sensor in experiments.DE_COURCY_SENSORS.items():
        height = np.unique(table["y_over_H"][table["probe"] == sensor])
        assert height.size == 1
        assert problem.probes[probe][-1] == pytest.approx(height[0] * problem.H, abs=2e-4)  # the file's 4 digits
        assert problem.probes[probe][0] == problem.domain[1]  # on the far wall


def _solution(scale):
    """A Solution whose probes read De Courcy's series times `scale` (H = 0.6 m)."""
    H, g, rho0 = 0.6, 9.81, 1000.0
    T = np.linspace(0.0, 4.5, 451)
    series = experiments.wall_pressure()
    data = {f"p_{probe}": ("time", scale * rho0 * g * H * np.interp(T, *series[probe][experiments.DE_COURCY]))
            for probe in experiments.DE_COURCY_SENSORS}
    return xr.Dataset(data, coords={"time": T / np.sqrt(g / H)}, attrs={"H": H, "g": g, "rho0": rho0})


def test_settled_errors_are_the_relative_difference_of_the_window_means():
    exact = report.settled_errors(_solution(1.0))
    assert set(exact) == set(experiments.DE_COURCY_SENSORS)
    # the run's series is the reference sampled every 0.01 in T: the same means to the
    # interpolation's error
    assert max(rel for _, _, rel in exact.values()) < 2e-3
    high = report.settled_errors(_solution(1.1))
    for probe, (run, ref, rel) in high.items():
        assert rel == pytest.approx(0.1, abs=3e-3), probe
        assert ref > 0.2  # P1's height, the lowest of the four means, reads ~0.3
