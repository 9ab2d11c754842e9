"""Renders (pyvista, off screen) of 2D and 3D Solutions built from exact solutions on a
lattice, checked by their pixels: not a blank image, the dense core coloured as the top of
the colour scale, the exact shock drawn in red; and the PVD time series read back with
meshio."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from studies import problems
from studies.io.errors import InputError
from studies.cli import main
from studies.io.solution import exact_on_lattice, make_solution, write_netcdf
from studies.report import render, snapshots


def exact_solution(name, n):
    problem = problems.load(name)
    return exact_on_lattice(problem, n), problem


def pixels(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def counts(img):
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return {"drawn": np.mean((r < 240) | (g < 240) | (b < 240)),
            "yellow": np.count_nonzero((r > 200) & (g > 200) & (b < 100)),   # viridis' top
            "purple": np.count_nonzero((r < 100) & (g < 50) & (b > 60)),      # viridis' bottom
            "red": np.count_nonzero((r > 180) & (g < 60) & (b < 60))}


def test_a_2d_render_shows_noh_s_dense_core_inside_the_exact_shock(tmp_path):
    sol, problem = exact_solution("noh-2d", 60)
    img = pixels(render.render(sol, problem, tmp_path / "noh.png"))
    c = counts(img)
    assert c["drawn"] > 0.4 and c["red"] > 200
    h, w, _ = img.shape
    centre = img[h // 2 - 5:h // 2 + 5, w // 2 - 5:w // 2 + 5].reshape(-1, 3).mean(axis=0)
    assert centre[0] > 200 and centre[1] > 200 and centre[2] < 100, centre  # rho = 16, the scale's top


def test_a_3d_render_cuts_the_blast_open(tmp_path):
    sol, problem = exact_solution("sedov-3d", 24)
    c = counts(pixels(render.render(sol, problem, tmp_path / "sedov.png")))
    # the cut face shows the evacuated core (the scale's bottom) inside the dense shell
    assert c["drawn"] > 0.3 and c["purple"] > 500 and c["yellow"] > 500 and c["red"] > 100, c


def test_render_command_writes_beside_the_run_and_refuses_a_bad_field(tmp_path, capsys):
    sol, _ = exact_solution("sedov-2d", 24)
    run = write_netcdf(sol, tmp_path / "blast.nc")
    assert main(["render", str(run), "--field", "vorticity"]) == 2
    assert "field = 'vorticity'" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blast.nc"]
    assert main(["render", str(run), "--field", "p"]) == 0
    assert counts(pixels(tmp_path / "blast_p.png"))["drawn"] > 0.3
    tube = write_netcdf(make_solution(np.linspace(0, 1, 5), {"rho": np.ones(5)}, t=0.1, solver="sph", method={},
                                      wall_s=0.0, steps=1, problem="sod"), tmp_path / "tube.nc")
    capsys.readouterr()
    assert main(["render", str(tube)]) == 2
    assert "dim = 1: sod is 1D" in capsys.readouterr().err
    assert not (tmp_path / "tube_rho.png").exists()


def test_snapshots_as_a_pvd_collection_read_back(tmp_path):
    rng = np.random.default_rng(1)
    frames = []
    for k in range(3):
        n = 50
        frames.append({"pos": rng.uniform(size=(2, n)), "vel": rng.normal(size=(2, n)), "rho": rng.uniform(1, 2, n),
                       "e": rng.uniform(1, 2, n), "m": np.full(n, 0.01), "h": np.full(n, 0.1),
                       "kind": np.zeros(n, np.int32), "t": 0.1 * (k + 1)})
    problem = problems.load("sedov-2d")
    path = snapshots.write_pvd(frames, problem, ("summation-density",), tmp_path / "run.nc")
    sets = ET.parse(path).getroot().findall("./Collection/DataSet")
    assert [float(s.get("timestep")) for s in sets] == pytest.approx([0.1, 0.2, 0.3])
    import meshio
    last = meshio.read(tmp_path / sets[-1].get("file"))
    assert np.allclose(last.points[:, :2], frames[-1]["pos"].T) and np.all(last.points[:, 2] == 0)
    assert np.allclose(last.point_data["velocity"][:, :2], frames[-1]["vel"].T)
    assert np.allclose(last.point_data["p"], (problem.gamma - 1) * frames[-1]["rho"] * frames[-1]["e"])
    assert {"rho", "e", "m", "h"} <= set(last.point_data)


def test_without_pyvista_the_command_says_so_in_one_line(tmp_path, capsys, monkeypatch):
    import sys
    sol, _ = exact_solution("sedov-2d", 16)
    run = write_netcdf(sol, tmp_path / "blast.nc")
    monkeypatch.setitem(sys.modules, "pyvista", None)  # import pyvista now raises ImportError
    assert main(["render", str(run)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "rendering needs pyvista" in err[0] and "pip install" in err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blast.nc"]


def test_a_run_beside_its_mesh_reference_on_one_colour_scale(tmp_path):
    """Sedov 2D on the mesh at 32^2 beside the exact solution on a 32^2 lattice, at
    t_end: two panels, each with the shell's dense ring at the top of the shared scale."""
    from studies.run import mesh
    problem = problems.load("sedov-2d")
    cells = mesh.run_reference(problem, "muscl", 32)
    exact = exact_on_lattice(problem, 32)
    img = pixels(render.beside(exact, cells, problem, tmp_path / "beside.png"))
    h, w, _ = img.shape
    left, right = counts(img[:, : w // 2]), counts(img[:, w // 2:])
    assert left["drawn"] > 0.3 and right["drawn"] > 0.3
    assert left["yellow"] > 50 and right["yellow"] > 50
    later = exact_on_lattice(problem, 32, t=0.5 * problem.t_end)
    with pytest.raises(InputError, match="same time"):
        render.beside(later, cells, problem, tmp_path / "never.png")
    assert not (tmp_path / "never.png").exists()


def test_a_mesh_solution_as_image_data_reads_back_with_its_cells(tmp_path):
    import pyvista as pv
    from studies.io.image_data import write_vti
    from studies.run import mesh
    problem = problems.load("sedov-3d")
    sol = mesh.run_reference(problem, "muscl", 16, max_steps=3)
    grid = pv.read(write_vti(sol, tmp_path / "sedov.vti"))
    assert grid.dimensions == (17, 17, 17)
    assert grid.spacing == pytest.approx((1.0 / 16,) * 3)
    assert set(grid.cell_data.keys()) >= {"rho", "p", "e", "velocity"}
    centres = grid.cell_centers().points
    probe = np.argmax(sol["p"].values)
    at = np.argmin(np.sum((centres - [sol[q].values[probe] for q in "xyz"]) ** 2, axis=1))
    assert grid.cell_data["p"][at] == sol["p"].values[probe]
    assert grid.cell_data["velocity"][at][1] == sol["vy"].values[probe]
