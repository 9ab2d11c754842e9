"""The speed-against-error table and figure drawn from gpu_check's JSON."""
import json

import pytest

from studies import perf_plots
from studies.errors import InputError

ROWS = [{"solver": "sph", "backend": "cuda", "resolution": n, "l1_rho": l1, "wall_s": w}
        for n, l1, w in ((400, 3e-3, 0.02), (800, 9e-4, 0.05), (1600, 5e-4, 0.04))]
ROWS += [{"solver": "muscl", "backend": "cpu", "resolution": 100, "l1_rho": 4e-3, "wall_s": 0.001}]


def test_cheapest_run_under_the_target_is_the_fastest_of_those_that_reach_it():
    best = perf_plots.cheapest(perf_plots.series(ROWS))
    assert best == {("sph", "cuda"): (1600, 5e-4, 0.04)}  # muscl never reaches 1e-3


def test_figure_and_table(tmp_path, capsys):
    path = tmp_path / "check.json"
    path.write_text(json.dumps({"seed": {"summation": {"device": "card"}}, "speed_vs_error": ROWS}))
    perf_plots.main([str(path), str(tmp_path / "f.png")])
    assert (tmp_path / "f.png").stat().st_size > 0
    assert "sph                  cuda    1600  L1 5.000e-04" in capsys.readouterr().out


def test_a_seed_only_result_is_refused(tmp_path):
    path = tmp_path / "check.json"
    path.write_text(json.dumps({"seed": {}}))
    with pytest.raises(InputError, match="no speed_vs_error"):
        perf_plots.main([str(path), str(tmp_path / "f.png")])
    assert not (tmp_path / "f.png").exists()
