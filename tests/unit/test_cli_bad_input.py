"""Every command given bad input (unknown names, empty, negative, zero, too few particles,
wrong types, missing files, a file of the wrong kind) exits 2 with one line naming the
field and the value, and writes nothing."""
from pathlib import Path

import pytest

from studies.cli import main

CASES = [
    (["reference", "nowhere"], "problem = 'nowhere'"),
    (["reference", "sod", "--cells", "0"], "cells = 0"),
    (["reference", "sod", "--cfl", "-1"], "cfl = -1.0"),
    (["reference", "missing.toml"], "problem = 'missing.toml': no such file"),
    (["reference", "sedov-3d", "--solver", "pde"], "solver = 'pde': py-pde solves the 1D problems and 2D ones"),
    (["reference", "sedov-2d", "--cells", "8"], "cells = 8: the blast core"),
    (["bench-mesh", "sod", "--steps", "3"], "steps = 3: a step limit is for the 2D and 3D mesh"),
    (["reference", "kelvin-helmholtz", "--plot", "kh.png"], "--plot: kelvin-helmholtz has no exact solution"),
    (["meshes", "--out", "m", "--only", "sod"], "only = 'sod': not in the plan"),
    (["reference", "sod", "--image", "sod.vti"], "--image: for a 2D/3D problem on the mesh"),
    (["meshes", "--out", "m", "--sph", "missing.nc"], "sph = 'missing.nc': no such file"),
    (["render", "missing.nc", "--beside", "mesh.nc"], "run = 'missing.nc': no such file"),
    (["meshes", "--out", "m", "--cells", "1"], "cells = [1]: every count must be an integer >= 2"),
    (["reference", "sod", "--solver", "radial"], "solver = 'radial': for the 2D and 3D blasts"),
    (["reference", "sedov-3d", "--solver", "radial", "--cells", "8"], "cells = 8: the blast core"),
    (["run", "sedov-2d", "--n", "8"], "n = 8: the blast core"),
    (["reference", "dim4.toml"], "dim = 4: must be 1, 2 or 3"),
    (["run", "nowhere"], "problem = 'nowhere'"),
    (["run", "sod", "--n", "-3"], "n = -3"),
    (["run", "sod", "--n", "3"], "n = 3: gives"),
    (["run", "sod", "--set", "alpha="], "alpha = ''"),
    (["run", "sod", "--set", "n=x"], "n = 'x'"),
    (["run", "sod", "--set", "eta=0"], "eta = 0.0"),
    (["run", "sod", "--set", "lattice=hex"], "lattice = 'hex'"),
    (["run", "sod", "--snapshots", "-1", "--out", "a.nc"], "snapshots = -1"),
    (["run", "sod", "--map", "m.png"], "--map: needs a 2D or 3D problem; sod has dim = 1"),
    (["run", "sod", "--render", "m.png"], "--render: needs a 2D or 3D problem; sod has dim = 1"),
    (["render", "missing.nc"], "run = 'missing.nc': no such file"),
    (["render", "not.nc"], "run = 'not.nc': not a netCDF dataset"),
    (["render", "run.nc"], "run = 'run.nc': not a run's Solution"),
    (["run", "gresho1d.toml"], "dim = 1: a vortex problem is set up in 2D only"),
    (["run", "gresho-open.toml"], "boundary = 'transmissive': the vortex sits in a periodic box"),
    (["study", "variant.toml"], "sweep.variant = 'fast': no [variants.fast] table"),
    (["run", "square", "--n", "30"], "n = 30: the square's edges at +-0.25 must fall between lattice rows"),
    (["seed", "--backend", "tpu"], "backend = 'tpu'"),
    (["study", "missing.toml"], "study = 'missing.toml': no such file"),
    (["study", "alpha.toml", "--backend", "cpu"], "sweep.alpha = 'big'"),
    (["study", "not.nc"], "study file not.nc"),
    (["matrix", "missing.toml"], "matrix = 'missing.toml'"),
    (["plot", "missing.nc"], "dataset = 'missing.nc': no such file"),
    (["plot", "not.nc"], "dataset = 'not.nc': not a netCDF dataset"),
    (["plot", "run.nc"], "dataset = 'run.nc': neither a study dataset"),
    (["report", "not.nc", "--baseline", "not.nc"], "study = 'not.nc': not a netCDF dataset"),
    (["bench", "--busy", "-2"], "busy = -2"),
    (["bench", "--backend", "tpu"], "backend = 'tpu'"),
    (["bench-mesh", "sod", "--repeats", "0"], "repeats = 0"),
    (["bench-batch", "--cases", "1"], "cases = 1: a batch needs at least 2"),
    (["bench-batch", "--cases", "2", "--n", "130"], "n = 130: 16900 particles a case, more than one block"),
    (["bench-mesh", "sod", "--run", "gpu9"], "run = 'gpu9'"),
    (["run", "dam-break-2d-buchner", "--n", "41"], "n = 41: the column's height (0.6) must be a whole number"),
    (["run", "wide.toml"], "column.width = 1.0: the column must fit the tank"),
    (["run", "probe.toml"], "probes.P1 = [9.0, 0.16]: must lie in the tank"),
    (["run", "box-in-column.toml"], "must stand clear of the water column"),
    (["run", "box-outside.toml"], "obstacle.hi = [2.5565, 0.698, 1.5]: must lie in the tank"),
    (["run", "box-flat.toml"], "hi must exceed lo along every axis"),
    (["run", "stretch.toml"], "stretch = 0.5: must be a number from 0 to 0.1"),
    (["run", "spheric-test2", "--n", "12"], "n = 12: the column's height (0.55) must be within 5% of a whole"),
    (["run", "dam-break-2d", "--map", "a.png"], "--map: not for a liquid scene"),
    (["run", "dam-break-2d", "--animate", "a.mp4"], "--animate = 'a.mp4': the animation is a GIF"),
    (["run", "hydrostatic-2d", "--n", "2"], "a walled axis needs >= 2 kernel supports"),
    (["run", "hydrostatic-2d", "--set", "terms=continuity-density,momentum,tait-eos,energy"],
     "energy acts on the energy"),
    (["liquids", "--out", "x", "--n", "1"], "--n = [1]: every count must be >= 2"),
    (["solids", "--out", "x", "--n", "1"], "--n = [1]: every count must be >= 2"),
    (["run", "plate-2d", "--render", "x.png"], "--render: not for a solid scene (plate-2d)"),
]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A folder holding a file that is no netCDF, a single run's dataset and a study
    whose sweep gives a word where a number belongs."""
    import xarray as xr
    (tmp_path / "not.nc").write_text("x = [\n")
    xr.Dataset({"rho": ("x", [1.0, 2.0])}, coords={"x": [0.0, 1.0]}).to_netcdf(tmp_path / "run.nc",
                                                                             engine="h5netcdf")
    sod = (Path(__file__).resolve().parents[2] / "studies" / "problems" / "sod-2d.toml").read_text()
    (tmp_path / "dim4.toml").write_text(sod.replace("dim = 2", "dim = 4"))
    (tmp_path / "alpha.toml").write_text('problem = "sod"\n[sweep]\nsolver = ["sph"]\nresolution = [100]\n'
                                         'alpha = ["big"]\n')
    gresho = (Path(__file__).resolve().parents[2] / "studies" / "problems" / "gresho.toml").read_text()
    (tmp_path / "gresho1d.toml").write_text(gresho.replace("dim = 2", "dim = 1"))
    (tmp_path / "gresho-open.toml").write_text(gresho.replace('"periodic"', '"transmissive"'))
    (tmp_path / "variant.toml").write_text('problem = "sod"\n[sweep]\nsolver = ["sph"]\nresolution = [100]\n'
                                           'variant = ["fast"]\n')
    problems = Path(__file__).resolve().parents[2] / "studies" / "problems"
    dam = (problems / "dam-break-2d.toml").read_text()
    (tmp_path / "wide.toml").write_text(dam.replace("width = 0.146", "width = 1.0"))
    buchner = (problems / "dam-break-2d-buchner.toml").read_text()
    (tmp_path / "probe.toml").write_text(buchner.replace("P1 = [3.2196, 0.16]", "P1 = [9.0, 0.16]"))
    spheric = (problems / "spheric-test2.toml").read_text()
    box = "lo = [2.3955, 0.295, 0.0], hi = [2.5565, 0.698, 0.161]"
    for name, new in (("box-in-column", "lo = [1.0, 0.295, 0.0], hi = [1.5, 0.698, 0.161]"),
                      ("box-outside", "lo = [2.3955, 0.295, 0.0], hi = [2.5565, 0.698, 1.5]"),
                      ("box-flat", "lo = [2.3955, 0.295, 0.0], hi = [2.3955, 0.698, 0.161]")):
        (tmp_path / f"{name}.toml").write_text(spheric.replace(box, new))
    (tmp_path / "stretch.toml").write_text(spheric.replace("stretch = 0.05", "stretch = 0.5"))
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("argv,named", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_bad_input_exits_2_with_one_line_and_writes_nothing(folder, capsys, argv, named):
    before = sorted(p.name for p in folder.iterdir())
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err, err
    assert sorted(p.name for p in folder.iterdir()) == before
