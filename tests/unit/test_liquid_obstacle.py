"""SPHERIC test 2's particles: a column whose depth and height are not whole numbers of
L / n (stretch), and a box of held particles standing dry in the tank."""
import numpy as np
import pytest

from sph import engine
from studies import scenes


@pytest.fixture(scope="module")
def built():
    problem, method = scenes.method_for("spheric-test2", {"n": 29})
    return problem, scenes.build(problem, method)


def test_the_column_fills_its_extents_within_the_stretch(built):
    problem, scene = built
    liquid = scene.pos[:, ~scene.held]
    dx = problem.spacing(29)
    assert liquid.shape[1] == 29 * 24 * 13  # 1 m / 24 and 0.55 m / 13 are within 5% of 1.228 m / 29
    for axis, extent in enumerate((1.228, 1.0, 0.55)):
        ticks = np.unique(np.round(liquid[axis], 12))
        step = extent / ticks.size
        np.testing.assert_allclose(np.diff(ticks), step, rtol=1e-9)
        assert ticks[0] == pytest.approx(0.5 * step) and abs(step / dx - 1.0) <= 0.05
    volume = 1.228 / 29 * 1.0 / 24 * 0.55 / 13
    np.testing.assert_allclose(scene.m[~scene.held], scene.rho[~scene.held] * volume, rtol=1e-12)
    assert np.sum(scene.m[~scene.held] / scene.rho[~scene.held]) == pytest.approx(1.228 * 1.0 * 0.55, rel=1e-12)


def test_the_box_is_filled_with_held_particles_dry_at_rho0(built):
    problem, scene = built
    box = scene.pos[:, scene.held]
    assert box.shape[1] == 4 * 10 * 4  # 0.161 / dx and 0.403 / dx rounded
    for axis, (lo, hi) in enumerate(problem.obstacle):
        assert box[axis].min() > lo and box[axis].max() < hi
        ticks = np.unique(np.round(box[axis], 12))
        assert ticks[0] - lo == pytest.approx(hi - ticks[-1]) == pytest.approx(0.5 * (hi - lo) / ticks.size)
    assert np.all(scene.rho[scene.held] == problem.rho0)
    assert np.all(engine.eos_host(scene, scene.rho[scene.held], scene.e[scene.held])[0] == 0.0)
    cell = 0.161 / 4 * 0.403 / 10 * 0.161 / 4
    np.testing.assert_allclose(scene.m[scene.held], problem.rho0 * cell, rtol=1e-12)
    # the liquid's hydrostatic start is untouched by the box, and the tank keeps its walls
    rho, _ = problem.hydrostatic(scene.pos[-1, ~scene.held])
    np.testing.assert_array_equal(scene.rho[~scene.held], rho)
    assert scene.boundary == "walls" and scene.transverse == ("walls", "walls")


def test_the_2d_scenes_keep_their_lattice_bit_for_bit():
    """Without stretch every spacing is L / n itself: the 2D tank's and dam break's
    particles as before the stretch (positions (k + 1/2) L / n, mass rho (L / n)^2)."""
    for name, n in (("dam-break-2d", 20), ("hydrostatic-2d", 20)):
        problem, method = scenes.method_for(name, {"n": n})
        scene = scenes.build(problem, method)
        dx = problem.L / n
        assert scene.held is None
        rows = round(problem.H / dx)
        expect = np.array([g.ravel() for g in np.meshgrid((np.arange(n) + 0.5) * dx, (np.arange(rows) + 0.5) * dx,
                                                            indexing="ij")])
        np.testing.assert_array_equal(scene.pos, expect)
        np.testing.assert_array_equal(scene.m, scene.rho * dx**2)


def test_a_gauge_reads_the_water_standing_on_the_floor_not_a_sheet_above_it():
    from studies.run.probes import Recorder
    problem, method = scenes.method_for("dam-break-2d", {"n": 20})
    recorder = Recorder(problem, scenes.build(problem, method), problem.spacing(20))
    z = recorder.heights
    below = z <= 0.05
    sheet = (z >= 0.2) & (z <= 0.25)
    # the floor's own point half filled (dry), wet to 0.05, a sheet in the air at 0.2-0.25
    wet = (below & (z > 0.0)) | sheet
    assert recorder._standing(wet) == pytest.approx(z[below][-1])
    assert recorder._standing(sheet) == 0.0  # a jet over a dry floor
    assert recorder._standing(np.zeros(z.size, bool)) == 0.0
    assert recorder._standing(np.ones(z.size, bool)) == z[-1]
