"""The problem catalog loads, and bad problem data is rejected naming the field."""
import math

import numpy as np
import pytest

from studies import problems
from studies.io.errors import InputError

SOD = {"kind": "riemann", "gamma": 1.4, "domain": [0.0, 1.0], "x0": 0.5, "t_end": 0.2,
       "window": [0.0, 1.0], "left": {"rho": 1.0, "v": 0.0, "p": 1.0},
       "right": {"rho": 0.125, "v": 0.0, "p": 0.1}}


def test_catalog_has_the_required_problems():
    required = {"sod-seed", "sod", "liu-liu", "toro-1", "toro-2", "toro-3", "toro-4", "toro-5",
                "leblanc", "stationary-contact", "density-wave", "noh", "sedov", "woodward-colella", "shu-osher"}
    assert required <= set(problems.names())
    for name in problems.names():
        p = problems.load(name)
        assert p.window[0] >= p.domain[0] and p.window[1] <= p.domain[1]


def test_sod_seed_is_the_article_tube():
    p = problems.load("sod-seed")
    assert p.gamma == pytest.approx(5 / 3)
    assert p.left == pytest.approx((1.0, 0.0, 2 / 3 * 2.5))
    assert p.right == pytest.approx((0.25, 0.0, 2 / 3 * 0.25 * 1.795))
    assert p.domain == (-1.2, 1.2) and p.window == (-0.5, 0.5) and p.t_end == 0.2


@pytest.mark.parametrize("change,field", [
    ({"left": {"rho": 0.0, "v": 0.0, "p": 1.0}}, "left.rho"),
    ({"right": {"rho": 1.0, "v": 0.0, "p": -1.0}}, "right.p"),
    ({"gamma": 1.0}, "gamma"),
    ({"t_end": 0.0}, "t_end"),
    ({"window": [-1.0, 0.5]}, "window"),
    ({"colour": "red"}, "colour"),
    ({"left": {"rho": 1.0, "v": 0.0, "p": 1.0, "T": 3}}, "left.T"),
    ({"boundary": "sticky"}, "boundary"),
    ({"x0": 2.0}, "x0"),
    ({"domain": [1.0, 0.0]}, "domain"),
])
def test_bad_problem_names_the_field(change, field):
    with pytest.raises(InputError, match=field.replace(".", r"\.")):
        problems.parse({**SOD, **change})


def test_initial_state_and_exact_solution_agree_before_the_waves_arrive():
    p = problems.load("sod")
    x = np.array([-0.45, 0.45])
    w = p.initial(x)
    exact = p.exact(x, 0.05)
    assert np.allclose(w[0], exact["rho"]) and np.allclose(w[2], exact["p"])


def test_a_study_variant_sets_the_method_keys_it_names():
    from studies.run import study as S
    data = {"problem": "gresho", "metric": "L1_v",
            "sweep": {"solver": ["sph"], "resolution": [16], "variant": ["plain", "c4"]},
            "variants": {"plain": {"terms": ["summation-density", "momentum", "energy", "monaghan-viscosity"]},
                         "c4": {"kernel": "wendland-c4", "eta": 2.0,
                                "terms": ["summation-density", "momentum", "energy", "monaghan-viscosity",
                                          "viscosity-switch"]}}}
    study = S.parse(data)
    methods = {case["variant"]: S.method_of(study, case)[1] for case in S.cases(study)}
    assert methods["c4"]["kernel"] == "wendland-c4" and methods["c4"]["eta"] == 2.0
    assert "viscosity-switch" in methods["c4"]["terms"] and methods["plain"]["kernel"] == "cubic"
    assert S.case_key(study, {"solver": "sph", "resolution": 16, "variant": "plain"}, "v") != \
        S.case_key(study, {"solver": "sph", "resolution": 16, "variant": "c4"}, "v")
    with pytest.raises(InputError, match="variants: plain, c4 defined, but no sweep.variant axis"):
        S.parse(dict(data, sweep={"solver": ["sph"], "resolution": [16]}))


def _neighbour_distances(pos, period, k):
    """The k nearest distances of each particle, in a periodic box (minimum image) where
    `period` is given."""
    d = pos[:, :, None] - pos[:, None, :]
    if period:
        d -= period * np.round(d / period)
    r = np.sqrt(np.sum(d * d, axis=0))
    return np.sort(r, axis=1)[:, 1:k + 1]


@pytest.mark.parametrize("name,n,neighbours,count", [("gresho", 16, 6, 270), ("noh-3d", 10, 12, 864)])
def test_a_close_packed_lattice_has_its_neighbours_alike_in_every_direction(name, n, neighbours, count):
    """Hexagonal rows in 2D, face-centred cubic cells in 3D: about n^dim particles (270
    and 864 here, against 256 and 1000 on the cubic lattice: the nearest whole counts
    of rows and cells), equal masses summing to rho times the box, and the first shell
    of 6 (2D) or 12 (3D) neighbours at one distance: exactly in 3D, within 4% in 2D,
    where the rows' spacing is rounded to close the periodic box (the free 3D box: its
    inner particles, whose shells are whole)."""
    from studies import scenes
    problem, method = scenes.method_for(name, {"n": n, "lattice": "close-packed"})
    scene = scenes.build(problem, method)
    a, b = problem.domain
    assert scene.n == count and np.allclose(scene.m, scene.m[0])
    assert scene.m.sum() == pytest.approx(scene.rho[0] * (b - a) ** problem.dim, rel=1e-12)
    periodic = problem.boundary == "periodic"
    shell = _neighbour_distances(scene.pos, (b - a) if periodic else None, neighbours + 1)
    if not periodic:
        shell = shell[np.all(np.abs(scene.pos) < 0.6 * b, axis=0)]
    first = shell[:, :neighbours]
    assert first.max() / first.min() - 1 < (1e-12 if problem.dim == 3 else 0.04)
    assert shell[:, neighbours].min() > 1.3 * first.max()  # the next shell is well beyond
    assert np.abs(scene.pos.mean(axis=1)).max() < 1e-12  # centred on the origin like the problem


def test_a_box_filling_lattice_is_refused_where_it_cannot_place_the_particles():
    from studies import scenes
    for name in ("sod", "square"):
        for lattice in ("close-packed", "glass"):
            with pytest.raises(InputError, match=f"lattice = '{lattice}'"):
                scenes.method_for(name, {"lattice": lattice})


def test_a_glass_is_even_disordered_and_reproducible_from_its_seed():
    """n^2 particles from random places, shifted until the kernel sum of their volumes
    varies by under 1% (GLASS_SPREAD); no two closer than half a spacing (a plain
    spline's slope lets pairs clump at a fifth); the same seed gives the same glass."""
    from studies import scenes
    from studies.problems.glass import GLASS_SPREAD, spread
    problem, method = scenes.method_for("gresho", {"n": 24, "lattice": "glass", "seed": 3})
    scene = scenes.build(problem, method)
    a, b = problem.domain
    spacing = (b - a) / 24
    assert scene.n == 24 * 24 and np.all((scene.pos >= a) & (scene.pos < b))
    assert spread(scene.pos.T - a, b - a, spacing) < GLASS_SPREAD
    assert _neighbour_distances(scene.pos, b - a, 1).min() > 0.5 * spacing
    again = scenes.build(*scenes.method_for("gresho", {"n": 24, "lattice": "glass", "seed": 3}))
    other = scenes.build(*scenes.method_for("gresho", {"n": 24, "lattice": "glass", "seed": 4}))
    assert np.array_equal(again.pos, scene.pos) and not np.allclose(other.pos, scene.pos)
    # not a lattice: the nearest-neighbour distances spread out
    nearest = _neighbour_distances(scene.pos, b - a, 1)
    assert nearest.std() > 0.05 * nearest.mean()


def test_noh_auto_domain_keeps_the_disc_that_reaches_the_window():
    """domain = "auto" on noh-2d: the particles within r = 0.35 + 1.05 (v0 + c0) t_end +
    one support of the centre, c0 = sqrt(gamma p0 / rho0) the cold gas's sound speed;
    the run's window errors are unchanged (tests/verification/test_domain_auto.py)."""
    from studies import scenes
    problem, method = scenes.method_for("noh-2d", {"n": 50})
    full = scenes.build(problem, method)
    auto = scenes.build(problem, dict(method, domain="auto"))
    radius = 0.35 + 1.05 * (1.0 + math.sqrt(5.0 / 3.0 * 1e-6)) * 0.6 + 2.0 * (4.0 / 3.0) * (2.0 / 50)
    inside = np.hypot(*full.pos) <= radius
    assert auto.n == inside.sum() < 0.9 * full.n and auto.full_domain_particles == full.n
    assert np.array_equal(auto.pos, full.pos[:, inside]) and auto.boundary == "free"


KH = {"kind": "kelvin-helmholtz", "dim": 2, "gamma": 5 / 3, "domain": [0.0, 1.0], "t_end": 1.5, "window": [0.0, 1.0],
      "boundary": "periodic",
      "layers": {"rho1": 1.0, "rho2": 2.0, "u1": 0.5, "u2": -0.5, "width": 0.025, "p0": 2.5, "amplitude": 0.01}}
QUADS = {"kind": "riemann-2d", "dim": 2, "gamma": 1.4, "domain": [0.0, 1.0], "t_end": 0.3, "window": [0.0, 1.0],
         "boundary": "transmissive", "centre": [0.5, 0.5],
         "quadrants": {q: {"rho": 1.0, "vx": 0.0, "vy": 0.0, "p": 1.0} for q in ("ne", "nw", "sw", "se")}}


@pytest.mark.parametrize("base,change,field", [
    (KH, {"domain": [-0.5, 0.5], "window": [-0.5, 0.5]}, "domain"),
    (KH, {"boundary": "transmissive"}, "boundary"),
    (KH, {"layers": {**KH["layers"], "width": 0.0}}, "layers.width"),
    (QUADS, {"centre": [0.5, 1.5]}, "centre"),
    (QUADS, {"quadrants": {**QUADS["quadrants"], "ne": {"rho": -1.0, "vx": 0.0, "vy": 0.0, "p": 1.0}}},
     "quadrants.ne.rho"),
    (QUADS, {"quadrants": {"ne": QUADS["quadrants"]["ne"]}}, "quadrants.nw"),
    (QUADS, {"dim": 3}, "dim"),
])
def test_bad_mesh_problem_names_the_field(base, change, field):
    with pytest.raises(InputError, match=field.replace(".", r"\.")):
        problems.parse({**base, **change})


def test_a_problem_without_an_exact_solution_says_where_its_reference_is():
    problem = problems.load("kelvin-helmholtz")
    with pytest.raises(InputError, match="no exact solution"):
        problem.exact_at(np.zeros((2, 3)), 1.0)
