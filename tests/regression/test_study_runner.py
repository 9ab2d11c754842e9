"""The study runner: shipped studies at reduced size, netCDF round trip, resume after
SIGKILL, the Dask executor, and bad study files."""
import os
from pathlib import Path
import signal
import subprocess
import sys
import time
import tomllib

import numpy as np
import pytest
import xarray as xr

from studies.run import matrix, runner, study
from studies import scenes
from studies.cli import main

ROOT = Path(__file__).resolve().parents[2]
TIMING = ("wall_s",)


def reduced(name, resolutions, **sweep):
    text = (ROOT / "studies" / f"{name}.toml").read_text()
    data = tomllib.loads(text)
    data["sweep"]["resolution"] = resolutions
    data["sweep"].update(sweep)
    data["repeats"] = 1
    return study.parse(data, name=name, source=text)


def same_results(a, b):
    """Equal in every variable but the timings, and in the study's provenance."""
    assert set(a.data_vars) == set(b.data_vars)
    for v in a.data_vars:
        if v in TIMING:
            continue
        if a[v].dtype.kind in "fc":
            assert np.array_equal(a[v].values, b[v].values, equal_nan=True), v
        else:
            assert (a[v].values == b[v].values).all(), v


@pytest.mark.parametrize("path", sorted((ROOT / "studies").glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_study_and_matrix_file_loads(path):
    """Loading validates every case's method (or every variant against every problem)."""
    if path.stem.startswith("hard_cases"):
        m = matrix.load(path)
        assert m["problems"] and m["methods"]
    else:
        assert len(list(study.cases(study.load(path)))) >= 2


@pytest.mark.parametrize("name", scenes.names())
def test_every_shipped_scene_builds(name):
    problem, method = scenes.method_for(name)
    scene = scenes.build(problem, method, name)
    assert scene.pos.shape[1] == scene.m.size >= method["n"] // 2
    assert np.all(scene.h > 0)
    # a gas's energies are positive; a liquid carries none (its Tait pressure needs none)
    assert np.all(scene.e > 0) if "energy" in scene.terms else np.all(scene.e == 0)


@pytest.mark.parametrize("name,resolutions", [("sod_seed", [800]), ("sod_convergence", [100, 200, 400])])
def test_shipped_studies_run_and_round_trip(tmp_path, name, resolutions):
    s = reduced(name, resolutions)
    ds, path = runner.run(s, tmp_path, backend="cpu")
    back = xr.open_dataset(path, engine="h5netcdf").load()
    same_results(ds, back)
    assert np.array_equal(ds.wall_s.values, back.wall_s.values, equal_nan=True)
    for key, value in ds.attrs.items():
        assert np.array_equal(np.asarray(back.attrs[key]), np.asarray(value)), key
    assert list(back.status.dims) == list(s.axes)
    # each computation once: a mesh case at density = summation only, n/a along the rest
    first = {d: back[d].values[0] for d in back.status.dims}
    for case in study.cases(s):
        point = back.sel(case)
        if study.computed(case, first):
            assert str(point.status.values) == "ok", case
        else:
            assert str(point.status.values) == "n/a" and int(point.profile_count) == 0, case
            assert np.isnan(float(point.L1_rho)) and "density does not apply" in str(point.message.values)
    for attr in ("git_commit", "code_version", "numba", "numba_cuda", "date", "devices", "study_file"):
        assert back.attrs[attr]
    # ragged profiles: every case's slice is its own solution
    idx = {d: 0 for d in back.status.dims}
    n = int(back.profile_count.isel(idx))
    assert n > 0 and back.profile_x.size == int(back.profile_count.sum())
    if name == "sod_convergence":
        sph = back.L1_rho.sel(solver="sph", density="summation").values
        assert np.all(np.diff(sph) < 0), sph  # error falls with resolution


def test_rerun_skips_finished_cases(tmp_path):
    s = reduced("sod_convergence", [100, 200])
    runner.run(s, tmp_path, backend="cpu")
    stamps = {p: p.stat().st_mtime_ns for p in (tmp_path / "cases").iterdir()}
    runner.run(s, tmp_path, backend="cpu")
    assert stamps == {p: p.stat().st_mtime_ns for p in (tmp_path / "cases").iterdir()}


def test_progress_names_each_case_as_its_solver_sees_it_with_a_time_left(tmp_path, capsys):
    s = reduced("sod_convergence", [100], solver=["godunov", "sph"])
    runner.run(s, tmp_path, backend="cpu")
    lines = capsys.readouterr().err.splitlines()
    done = [line for line in lines if line.startswith("[")]
    assert len(done) == 3 and all("ETA" in line for line in done), done  # 1 mesh case, 2 SPH cases
    assert any("solver=godunov resolution=100: ok" in line for line in done), done  # no density=
    assert not any("solver=godunov" in line and "density" in line for line in lines), lines
    runner.run(s, tmp_path, backend="cpu")
    again = [line for line in capsys.readouterr().err.splitlines() if line.startswith("[")]
    assert sorted(line.split("cached  ")[1] for line in again) == sorted(
        [f"solver=sph resolution=100 density={d}: in the store" for d in ("summation", "continuity")]
        + ["solver=godunov resolution=100: in the store"])


def test_sigkill_mid_study_then_rerun_equals_an_uninterrupted_run(tmp_path):
    spec = tmp_path / "kill.toml"
    spec.write_text('problem = "sod"\nrepeats = 1\n[sweep]\nsolver = ["godunov", "muscl", "sph"]\n'
                    'resolution = [100, 200, 400]\ndensity = ["summation"]\n')
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    cmd = [sys.executable, "-m", "studies.cli", "study", str(spec), "--backend", "cpu", "--no-plots"]
    killed = tmp_path / "killed"
    proc = subprocess.Popen(cmd + ["--out", str(killed)], env=env, cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and len(list((killed / "cases").glob("*.nc"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stored = len(list((killed / "cases").glob("*.nc")))
    assert 3 <= stored < 9, stored  # killed part-way
    assert not (killed / "kill.nc").exists()
    # the rerun and the uninterrupted run in this process, where the solvers are compiled already
    assert main(["study", str(spec), "--backend", "cpu", "--no-plots", "--out", str(killed)]) == 0
    whole, _ = runner.run(study.load(spec), tmp_path / "whole", backend="cpu")
    same_results(xr.open_dataset(killed / "kill.nc", engine="h5netcdf").load(), whole)
    assert not list(killed.rglob("*.tmp"))


def test_dask_local_cluster_equals_the_local_executor(tmp_path):
    pytest.importorskip("dask.distributed")
    s = reduced("sod_convergence", [100], density=["summation"])  # one SPH case: one worker compiles
    local, _ = runner.run(s, tmp_path / "local", backend="cpu")
    dask, _ = runner.run(s, tmp_path / "dask", backend="cpu", executor="dask", workers=2)
    same_results(local, dask)


@pytest.mark.parametrize("text,field", [
    ('problem = "sod"\n[sweep]\nsolver = ["sph"]\nresolution = [100]\nflavour = [1]\n', "sweep.flavour"),
    ('problem = "sod"\n[sweep]\n', "sweep"),
    ('problem = "sod"\n[sweep]\nsolver = ["sph", "magic"]\nresolution = [100]\n', "sweep.solver = 'magic'"),
    ('problem = "sod"\n[sweep]\nsolver = ["muscl"]\nresolution = [1]\n', "sweep.resolution = 1"),
    ('problem = "sod"\nwindow = [-2.0, 0.0]\n[sweep]\nsolver = ["muscl"]\nresolution = [100]\n', "window"),
    ('problem = "sod"\n[sweep]\nsolver = []\nresolution = [100]\n', "sweep.solver = []"),
    ('problem = "sod"\ncolour = 1\n[sweep]\nsolver = ["muscl"]\nresolution = [100]\n', "colour"),
    # a variant crossed with a density it cannot take: refused before the first case runs
    ('problem = "sod"\n[sweep]\nsolver = ["sph"]\nresolution = [100]\ndensity = ["summation", "continuity"]\n'
     'variant = ["a"]\n[variants.a]\nterms = ["summation-density", "momentum", "energy", "adaptive-h"]\n',
     "adaptive-h is solved with summation-density"),
])
def test_bad_study_files_exit_2_and_write_nothing(tmp_path, capsys, text, field):
    spec = tmp_path / "bad.toml"
    spec.write_text(text)
    out = tmp_path / "out"
    assert main(["study", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert field in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_summary_shows_each_computation_once():
    ds = xr.open_dataset(ROOT / "reports/baselines/sod_convergence_reduced.nc", engine="h5netcdf").load()
    rows = [line.split() for line in runner.summary(ds).splitlines()[1:]]
    sph = [r for r in rows if r[0] == "sph"]
    mesh = [r for r in rows if r[0] != "sph"]
    assert len(sph) == ds.sizes["resolution"] * ds.sizes["density"]
    assert {r[2] for r in sph} == {"summation", "continuity"}
    # density does not apply to a mesh solver: one row per solver and resolution, shown as "-"
    assert len(mesh) == (ds.sizes["solver"] - 1) * ds.sizes["resolution"] and {r[2] for r in mesh} == {"-"}


def test_a_study_of_a_problem_with_a_cut_stores_the_cut_profiles(tmp_path, monkeypatch):
    """The square's profile is the line through its centre: the dataset keeps those
    points, each case's count theirs (the pressure-energy variant at 16 along x shares
    the square test's compile). A profile longer than PROFILE_POINTS is stored as a
    sample of that many, its length before in profile_total."""
    s = reduced("square", [16, 32], variant=["pressure-energy"])
    ds, _ = runner.run(s, tmp_path, backend="cpu")
    count = ds.profile_count.values.ravel()
    assert count.sum() == ds.profile_x.size and np.all(count > 0)
    assert np.all(count < np.array([448, 1792]))  # fewer than the particles: a cut
    start = int(ds.profile_start.values.ravel()[0])
    first = slice(start, start + int(count[0]))
    inside = np.abs(ds.profile_x.values[first]) < 0.25
    assert np.allclose(ds.profile_rho.values[first][inside].max(), 4.0, rtol=0.05)
    assert np.array_equal(ds.profile_total.values.ravel(), count)
    monkeypatch.setattr(runner, "PROFILE_POINTS", 50)
    thinned, _ = runner.run(s, tmp_path, backend="cpu")  # the cases are stored: assembled again
    assert np.array_equal(thinned.profile_count.values.ravel(), np.minimum(count, 50))
    assert np.array_equal(thinned.profile_total.values.ravel(), count)
    t1, n1 = int(thinned.profile_start.values.ravel()[1]), int(count[1])
    kept = thinned.profile_x.values[t1:t1 + 50]  # the second case's sample, from its whole profile
    s1 = int(ds.profile_start.values.ravel()[1])
    assert np.all(np.isin(kept, ds.profile_x.values[s1:s1 + n1]))
