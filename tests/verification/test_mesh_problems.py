"""The problems whose reference is the mesh: Kelvin-Helmholtz's seeded mode against the
4096^2 run (tests/data), the 2D Riemann problems' states, and the mesh study's records
and resume."""
from pathlib import Path

import numpy as np
import pytest

from studies import problems
from studies.cli import main
from studies.run import mesh, mesh_nd

DATA = Path(__file__).resolve().parents[1] / "data"


def test_kelvin_helmholtz_mode_grows_as_on_the_finest_mesh():
    """256^2 on the CPU against 4096^2 on an H100 (tests/data/kelvin_helmholtz_4096.csv,
    the same scheme): within the issue's 2% over the whole run to t = 1.5, the linear
    phase's growth from 0.01 to about 0.15 included."""
    problem = problems.load("kelvin-helmholtz")
    fine = np.loadtxt(DATA / "kelvin_helmholtz_4096.csv", delimiter=",")
    sol = mesh.run_reference(problem, "muscl", 256)
    assert np.allclose(sol["series_t"].values, fine[:, 0])
    amplitude = sol["mode_amplitude"].values
    assert amplitude[0] == pytest.approx(problem.layers["amplitude"], rel=1e-12)
    assert amplitude[-1] / amplitude[0] > 10.0
    assert np.max(np.abs(amplitude / fine[:, 1] - 1.0)) <= 0.02


def test_kelvin_helmholtz_measure_reads_the_seed():
    """At t = 0 the measure returns the seeded amplitude (the projections of
    A sin(4 pi x) on its own mode), on the mesh's cells."""
    problem = problems.load("kelvin-helmholtz")
    pos, _, dx, _ = mesh_nd.cells_of(problem, 64)
    from studies.problems.shear import amplitude_of
    w = mesh_nd.initial_state(problem, pos, dx)
    assert amplitude_of(pos[0], pos[1], w[2], np.full(pos.shape[1], dx * dx)) == pytest.approx(0.01, rel=1e-12)


@pytest.mark.parametrize("name", ["riemann-2d-3", "riemann-2d-6"])
def test_riemann_2d_quadrant_states(name):
    """Each quadrant holds its state of the table (Lax & Liu's), and the mesh runs it to
    t = 0.3 with positive density and pressure everywhere."""
    problem = problems.load(name)
    corners = np.array([[0.99, 0.01, 0.01, 0.99], [0.99, 0.99, 0.01, 0.01]])
    rho, vx, vy, p = problem.state(corners[0], corners[1])
    for k, q in enumerate(("ne", "nw", "sw", "se")):
        s = problem.quadrants[q]
        assert (rho[k], vx[k], vy[k], p[k]) == (s["rho"], s["vx"], s["vy"], s["p"])
    sol = mesh.run_reference(problem, "muscl", 64)
    assert sol.attrs["t"] == pytest.approx(problem.t_end)
    assert float(sol["rho"].min()) > 0.0 and float(sol["p"].min()) > 0.0


def test_mesh_study_writes_its_records_and_resumes(tmp_path, capsys):
    out = tmp_path / "meshes"
    args = ["meshes", "--out", str(out), "--cells", "32", "--only", "sedov-2d", "riemann-2d-6", "kelvin-helmholtz"]
    assert main(args) == 0
    for name in ("meshes.nc", "summary.md", "sedov-profiles.png", "riemann-2d-6.png", "kelvin-helmholtz.png",
                 "kelvin-helmholtz-amplitude.png"):
        assert (out / name).stat().st_size > 0
    assert "| sedov-2d | 32^2 |" in (out / "summary.md").read_text()
    capsys.readouterr()
    assert main(args) == 0
    assert capsys.readouterr().out.count("kept from") == 3


def test_mesh_study_sets_an_sph_study_beside_its_runs(tmp_path):
    """With --sph, the summary and a figure put an SPH study's L1(rho) and time beside
    the mesh's runs of the same problem."""
    import xarray as xr
    from studies.io.solution import write_netcdf
    dims = ("solver", "resolution", "density")
    study = xr.Dataset({"L1_rho": (dims, [[[0.2, 0.19], [0.15, 0.14]]]), "wall_s": (dims, [[[1.0, 0.9], [4.0, 3.5]]])},
                       coords={"solver": ["sph"], "resolution": [16, 32], "density": ["summation", "continuity"]},
                       attrs={"problem": "sedov-2d", "backend": "cpu"})
    write_netcdf(study, tmp_path / "study.nc")
    out = tmp_path / "meshes"
    assert main(["meshes", "--out", str(out), "--cells", "32", "--only", "sedov-2d", "--sph",
                 str(tmp_path / "study.nc")]) == 0
    summary = (out / "summary.md").read_text()
    assert "sedov-2d: error against cost" in summary
    assert "| SPH, continuity density | 32^3 | 0.1400 | 3.50 s |" in summary
    assert (out / "sedov-2d-cost.png").stat().st_size > 0
