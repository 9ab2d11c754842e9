"""The reduced stability matrix (studies/hard_cases_reduced.toml) on the CPU: every
cell completes or stops with a named failure, nothing is NaN without a failure, the
inviscid scheme fails on Toro 3 by name, plain SPH fails on Sedov by name, Noh's plateau
holds, and a rerun resumes."""
import numpy as np
import pytest

from studies.run import matrix
from studies.io.errors import InputError

FILE = "studies/hard_cases_reduced.toml"


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("matrix")
    ds, path = matrix.run(matrix.load(FILE), out, backend="cpu")
    return ds, path, out


def test_every_cell_completes_or_fails_by_name(result):
    ds, path, _ = result
    assert path.exists()
    for status, message, l1 in zip(ds.status.values.ravel(), ds.message.values.ravel(), ds.L1_rho.values.ravel()):
        assert status in matrix.STATUSES
        if status == "failed":
            assert "particle" in message or "cell" in message  # names what went bad
            assert np.isnan(l1)
        else:
            assert np.isfinite(l1) and message == ""


def test_known_outcomes(result):
    ds, _, _ = result
    cell = lambda p, m: ds.sel({"problem": p, "method": m})  # a dim named method needs the dict form
    # no viscosity: a strong shock with nothing to dissipate it goes bad, and says so
    assert str(cell("toro-3", "inviscid").status.values) == "failed"
    assert "non-finite or non-positive" in str(cell("toro-3", "inviscid").message.values)
    # MUSCL-Hancock keeps a stationary contact exactly and completes everywhere (at 100
    # cells Toro 3's thin shell is still above the 5% bound: 3.2% at 400 cells)
    assert float(cell("stationary-contact", "muscl").p_uniformity) < 1e-12
    assert (ds.status.sel({"method": "muscl"}).values != "failed").all()
    assert str(cell("noh", "muscl").status.values) == "ok"
    # Sedov: beside the hot core, the symmetric energy equation (P_i + P_j) drives a cold
    # neighbour's e below zero in the first step; MUSCL-Hancock completes (5.1% at 200 cells)
    assert str(cell("sedov", "summation").status.values) == "failed"
    assert "non-positive e of particle" in str(cell("sedov", "summation").message.values)
    assert "at step 1," in str(cell("sedov", "summation").message.values)
    assert str(cell("sedov", "muscl").status.values) != "failed"
    # Noh: post-shock plateau within 5% of 4 away from the wall-heating zone (SPH, 100 particles)
    assert abs(float(cell("noh", "summation").noh_plateau_rho) - 4.0) < 0.2


def test_rerun_uses_the_store(result, monkeypatch):
    ds, _, out = result
    monkeypatch.setattr(matrix, "run_case", lambda *a: pytest.fail("a stored case was recomputed"))
    again, _ = matrix.run(matrix.load(FILE), out, backend="cpu")
    assert (again.status.values == ds.status.values).all()
    np.testing.assert_array_equal(again.L1_rho.values, ds.L1_rho.values)


def test_figure_and_table(result, tmp_path):
    ds, _, _ = result
    png = matrix.plot(ds, tmp_path / "m.png")
    assert png.stat().st_size > 10_000
    text = matrix.table(ds)
    assert "FAILED" in text and "toro-3 / inviscid" in text


@pytest.mark.parametrize("data,match", [
    ({"problems": []}, "problems"),
    ({"problems": ["sod"], "resolution": 1, "mesh": ["muscl"]}, "resolution = 1"),
    ({"problems": ["sod"], "mesh": ["weno"]}, "mesh = 'weno'"),
    ({"problems": ["sod"], "variants": {"x": {"terms": ["summation-density"], "colour": 1}}}, "colour"),
    ({"problems": ["sod"], "bound": -1, "mesh": ["muscl"]}, "bound = -1"),
])
def test_bad_matrix_input_is_named(data, match):
    with pytest.raises(InputError, match=match):
        matrix.parse(data)


def test_a_2d_matrix_takes_radial_problems_and_skips_the_1d_mesh_solvers(tmp_path):
    """sedov-2d and the square under the sedov-2d scene's terms (its compile): the
    relative L1 divides by the volume-weighted mean of the exact density at the
    particles within the window, here a disc r = sqrt(x^2 + y^2) <= 0.45 (recomputed
    from the stored run); the square's pressure check is there; the 1D mesh solver is
    skipped by name."""
    import xarray as xr
    from studies import problems
    spec = matrix.parse({"problems": ["sedov-2d", "square"], "resolution": 32, "resolution_for": {"square": 16},
                         "mesh": ["muscl"],
                         "variants": {"conductivity": {"terms": [
                             "summation-density", "momentum", "energy", "monaghan-viscosity",
                             "artificial-conductivity"]}}}, name="m2d")
    ds, _ = matrix.run(spec, tmp_path, backend="cpu")
    cell = lambda p, m: ds.sel({"problem": p, "method": m})
    blast = cell("sedov-2d", "conductivity")
    assert str(blast.status.values) != "failed"
    runs = [xr.open_dataset(f, engine="h5netcdf").load() for f in sorted((tmp_path / "cases").glob("*.nc"))]
    sol = next(r for r in runs if r.sizes["x"] == 32 * 32)
    r = np.hypot(sol.x.values, sol.y.values)
    inside = r <= 0.45
    volume = (sol.m.values / sol.rho.values)[inside]
    exact = problems.load("sedov-2d").exact(r[inside], sol.attrs["t"])["rho"]
    assert float(blast.L1_rho / blast.rel_L1_rho) == pytest.approx(np.sum(exact * volume) / np.sum(volume),
                                                                    rel=1e-12)
    assert float(cell("square", "conductivity").p_uniformity) > 1e-2  # standard SPH's surface tension
    assert {str(s) for s in ds.status.sel({"method": "muscl"}).values} == {"skipped"}
    assert "1D" in str(cell("square", "muscl").message.values)
