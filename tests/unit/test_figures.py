"""The figures say what they show: convergence plots carry order-1 and order-2 reference
lines, a single-resolution Pareto chart labels its points with error and time, runs in one
profile figure have distinct markers, the seed figure's velocity axis spans the data (not
an exact solution's excursion), and the matrix figure explains its colours and labels.
Each figure is taken as drawn, before it is saved, from the committed datasets."""
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from studies import problems
from studies.report import plots, study_plots
from studies.run import matrix

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def drawn(monkeypatch, tmp_path):
    """The figures drawn, in order (plots.save still writes them)."""
    figures = []
    save = plots.save

    def keep(fig, path, dpi=120):
        figures.append(fig)
        fig.canvas.draw()  # tick labels exist only once drawn
        return save(fig, tmp_path / Path(path).name, dpi)
    monkeypatch.setattr(plots, "save", keep)
    return figures


def _open(name):
    return xr.open_dataset(ROOT / name, engine="h5netcdf").load()


def test_convergence_plot_has_order_one_and_two_reference_lines(drawn, tmp_path):
    study_plots.convergence(_open("reports/baselines/sod_convergence_reduced.nc"), tmp_path / "c.png")
    labels = [t.get_text() for t in drawn[0].axes[0].get_legend().get_texts()]
    assert "order 1" in labels and "order 2" in labels
    assert any(label.startswith("sph summation: order") for label in labels)


def test_single_resolution_pareto_labels_each_point(drawn, tmp_path):
    ds = _open("reports/baselines/sod_seed.nc")
    assert ds.sizes["resolution"] == 1
    study_plots.pareto(ds, tmp_path / "p.png")
    ax = drawn[0].axes[0]
    texts = [t.get_text() for t in ax.texts]
    assert len(texts) == len(study_plots.lines(ds)) and all(" in " in t and t.endswith(" s") for t in texts)


def test_runs_in_one_profile_figure_have_distinct_markers(drawn, tmp_path):
    problem = problems.load("sod-seed")
    x = np.linspace(-0.5, 0.5, 50)
    run = {q: v for q, v in problem.exact(x, problem.t_end).items()}
    plots.profiles({"a": (x, run), "b": (x, run)}, problem, problem.t_end, problem.window, tmp_path / "f.png")
    ax = drawn[0].axes[0]
    markers = [line.get_marker() for line in ax.get_lines() if line.get_label() in ("a", "b")]
    assert len(markers) == 2 and markers[0] != markers[1]


def test_seed_velocity_axis_spans_the_runs(drawn, tmp_path):
    ds = _open("reports/baselines/sod_seed.nc")
    study_plots.profiles(ds, tmp_path / "s.png")
    velocity = drawn[0].axes[1]
    v = ds.profile_v.values
    low, high = velocity.get_ylim()
    span = v.max() - v.min()
    assert low >= v.min() - 0.2 * span and high <= v.max() + 0.2 * span


def test_matrix_figure_explains_its_cells(drawn, tmp_path):
    matrix.plot(_open("reports/hard_cases/hard_cases.nc"), tmp_path / "m.png")
    fig = drawn[0]
    legend = fig.axes[0].get_legend()
    assert {t.get_text() for t in legend.get_texts()} == {
        "within the bound", "above the bound", "stopped with a named failure", "not run"}
    assert "bad rho" in legend.get_title().get_text()
    title = fig.axes[0].title  # not clipped: inside the figure once laid out
    box = title.get_window_extent()
    assert box.x0 >= 0 and box.x1 <= fig.bbox.width


def _vortex_run(scale):
    """The Gresho vortex on a lattice, turning at `scale` times the exact speed."""
    problem = problems.load("gresho")
    axis = np.linspace(-0.49, 0.49, 30)
    pos = np.array([g.ravel() for g in np.meshgrid(axis, axis, indexing="ij")])
    rho, v, p = problem.initial(problem.coordinate(pos))
    vel = problem.velocity(pos, scale * v)
    sol = xr.Dataset({"rho": ("x", rho), "v": ("x", vel[0]), "vy": ("x", vel[1]), "p": ("x", p),
                      "e": ("x", p / ((problem.gamma - 1) * rho)), "m": ("x", np.full(rho.size, 1.0 / rho.size)),
                      "y": ("x", pos[1])}, coords={"x": pos[0]}, attrs={"t": 1.0})
    return sol, problem, v


def test_a_field_map_shows_the_field_and_its_error(drawn, tmp_path):
    from studies.report import maps
    sol, problem, v = _vortex_run(0.9)
    maps.field_map(sol, problem, tmp_path / "m.png")
    panels = [ax for ax in drawn[0].axes if ax.get_title()]
    titles = [ax.get_title() for ax in panels]
    assert titles[1] == "azimuthal velocity" and titles[5] == "azimuthal velocity - exact"
    low, high = panels[5].collections[0].get_clim()
    assert high == pytest.approx(0.1 * v.max(), rel=1e-9) and low == pytest.approx(-high)


def test_a_profile_far_off_a_bounded_exact_solution_shows_it_whole(drawn, tmp_path):
    sol, problem, _ = _vortex_run(0.3)
    plots.profiles({"run": plots.solution_profile(sol, problem)}, problem, 1.0, problem.window, tmp_path / "p.png")
    low, high = drawn[0].axes[1].get_ylim()
    assert low <= 0.0 and high >= 1.0  # the exact v_phi peaks at 1, the run at 0.3
