"""Run a few steps of small scenes on the CPU backend and on the CUDA backend under
numba's simulator (NUMBA_ENABLE_CUDASIM=1 must be set before numba is imported), the
latter launch per phase (with the one-block or the tiled scan of the cell counts) and as
the one-block time loop, and print the largest
relative difference of each CUDA path from the CPU per field as JSON. Used by
test_cuda_simulator."""
import json
import sys
import warnings

import numpy as np

from sph import cuda, engine
from sph.cpu import CpuBackend
from sph.cuda import CudaBackend
from studies import scenes
import sim_fixes

# each step sorts, solves the density (Newton's iterations with adaptive h) and chooses
# a step size, so two, after the first rates, run every phase more than once; the
# simulator takes 3-10 s a step on the 2-core CI machine, a share of the suite's CPU time
STEPS = 2
CASES = {
    "sod-summation": ("sod", {"n": 200}, "summation"),
    "wave-continuity-periodic": ("density-wave", {"n": 100, "terms": ["continuity-density", "momentum", "energy",
                                                                      "monaghan-viscosity", "density-diffusion"]},
                                 "continuity"),
    "walls-summation": ("sod", {"n": 100, "boundary": "walls"}, "summation"),
    "sod-every-term": ("sod", {"n": 100, "eta": 1.2, "terms": ["summation-density", "momentum", "energy",
                                                               "monaghan-viscosity", "adaptive-h", "viscosity-switch",
                                                               "artificial-conductivity"]}, "summation"),
    "sod-float32": ("sod", {"n": 100, "precision": "float32"}, "summation"),
    "sod-tiny": ("sod", {"n": 80}, "summation"),
    "plane-2d": (None, {}, "summation"),
    "dam-break-liquid": ("dam-break-2d", {"n": 6}, "continuity"),
    "dam-break-renormalised": ("dam-break-2d", {"n": 6, "terms": ["continuity-density", "momentum", "tait-eos",
                                                                  "gravity", "monaghan-viscosity", "density-diffusion",
                                                                  "renormalised-diffusion"]}, "continuity"),
    "solid-2d": (None, {}, "continuity"),
    "solid-tl": ("plate-2d-tl", {"n": 2}, None),
    "solid-tl-quadratic": ("plate-2d-tl-quadratic", {"n": 4}, None),
}

# cases whose particles are put out of cell order after init, so that the first step's
# sort must permute: the loops skip the permutation when the keys come out in order
SHUFFLED = ("walls-summation", "sod-tiny")
# the cooperative-grid loop runs 64 simulated threads with barriers, so it takes the
# small cases (the one-block loop: test_batch_simulator)
GRID = ("cuda-phases", "cuda-grid")
PATHS = {"sod-summation": ("cuda-phases", "cuda-tiled"), "wave-continuity-periodic": GRID,
         "walls-summation": GRID + ("cuda-grid-stamped",), "sod-every-term": GRID, "sod-float32": ("cuda-phases",),
         "sod-tiny": ("cuda-fallback",), "plane-2d": GRID, "dam-break-liquid": GRID, "dam-break-renormalised": GRID,
         "solid-2d": GRID, "solid-tl": GRID, "solid-tl-quadratic": GRID}


def _plane_2d():
    """A 2D scene small enough for the simulator: gas at random places and velocities,
    free along x and periodic along y (sod-2d's modes: the CPU loops compile once for both),
    so that the pair loops visit 3 x 3 cells and wrap round y."""
    rng = np.random.default_rng(7)
    n = 150
    pos = np.array([rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 0.6, n)])
    return engine.Scene(pos=pos, vel=rng.normal(0.0, 0.3, (2, n)), rho=np.ones(n), e=rng.uniform(1.0, 2.0, n),
                        m=np.full(n, 0.6 / n), h=np.full(n, 0.05), gamma=1.4, t_end=1.0, domain=(0.0, 1.0),
                        boundary="free", box=((0.0, 0.6),), transverse=("periodic",),
                        terms=("summation-density", "momentum", "energy", "monaghan-viscosity"))


def _solid_2d():
    """A small elastic-plastic block in a walled 2D box: random velocities strain it past
    yield (von Mises, hardening), its stretched parts get artificial stress, and the
    walls' images carry its stress tensor reflected."""
    rng = np.random.default_rng(11)
    side, count = 10, 100
    dx = 1.0 / side
    axis = (np.arange(side) + 0.5) * dx
    pos = np.array([g.ravel() for g in np.meshgrid(axis, axis, indexing="ij")]) + rng.uniform(-0.05, 0.05, (2, count)) * dx
    return engine.Scene(pos=pos, vel=rng.normal(0.0, 0.05, (2, count)), rho=rng.uniform(0.98, 1.02, count),
                        e=np.zeros(count), m=np.full(count, dx * dx), h=np.full(count, 1.3 * dx), gamma=7.0, t_end=1.0,
                        domain=(0.0, 1.0), boundary="walls", box=((0.0, 1.0),), transverse=("walls",),
                        terms=("continuity-density", "momentum", "stiff-eos", "elastic", "von-mises",
                               "artificial-stress", "monaghan-viscosity"),
                        rho0=1.0, c0=1.0, shear=0.5, yield_stress=1e-3, jc_b=0.01, jc_n=0.5, dp=dx)


# the compared fields: a solid's stress and plastic strain too (none in other scenes)
FIELDS = ("pos", "vel", "rho", "e", "p", "S", "eps_p")
GRID_ARRAYS = ("cell_start", "cell_count", "grid_f", "grid_i", "ctl", "fail", "par")


def _shuffle(be, n):
    """Permute every per-particle array of a backend's state the same way."""
    order = np.random.default_rng(5).permutation(n)
    for k, v in be.fetch(engine.STATE).items():
        if k not in GRID_ARRAYS and v.shape[-1] == n:
            moved = np.ascontiguousarray(v[..., order])
            if isinstance(be, CpuBackend):
                be.s[k][...] = moved
            else:
                be.s[k].copy_to_device(moved)


class _NoCooperativeLaunch:
    """The grid kernel on a machine where it cannot launch (no cudadevrt to link)."""

    def __getitem__(self, launch_config):
        def launch(*args):
            raise RuntimeError("no cooperative launch here")
        return launch


def compare(name):
    problem_name, over, density = CASES[name]
    if problem_name is None:
        scene = _solid_2d() if name == "solid-2d" else _plane_2d()
    else:
        problem, method = scenes.method_for(problem_name, over)
        scene = scenes.build(problem, method if density is None else scenes.with_density(method, density))
    bodies = engine.compiled_bodies(scene)
    host = engine.initial_state(scene)
    if name.startswith("solid-tl"):  # bent and stretched from the start, so that its stress is finite
        ref = host["ref"]
        host["pos"] = np.array([1.01 * ref[0], ref[1] + 2.0 * ref[0] ** 2])
    out = {}
    # the CPU last: by then the suite has often compiled the scene's CPU loops (sph/jit_cache.py)
    for key in PATHS[name] + ("cpu",):
        if key == "cpu":
            be = CpuBackend(bodies, scene.n)
        else:
            be = CudaBackend(bodies, scene.n, stamped=key == "cuda-grid-stamped")
            be.loop = {"cuda-block": "block", "cuda-grid": "grid", "cuda-grid-stamped": "grid",
                       "cuda-fallback": "grid"}.get(key, "phases")
            if key == "cuda-fallback":
                be.k_grid_loop = _NoCooperativeLaunch()
            # the 1D sort in place, which the card takes from IN_PLACE_MIN particles up; the
            # swap of 2D/3D is the same in 1D
            be.in_place = bodies["dim"] == 1
        be.load(host)
        if key == "cuda-tiled":  # the tiled scan of large grids, on this small one
            be.tiled = True
            tiles = be.tile_sums.size
        be.init()
        if name in SHUFFLED:
            _shuffle(be, scene.n)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if key == "cuda-grid-stamped":  # the probes' build: its marks must not change the result
                marks = be.stamp_steps(STEPS)[:, :, 0]  # the simulator runs the grid as one block
            else:
                be.run_steps(STEPS)
        if key == "cuda-fallback":
            fallback = {"warned": any("one-block loop" in str(w.message) for w in caught), "loop": be.loop}
            cuda.SMALL_SCENE_LOOP = "grid"  # the backend switched it for later scenes
        out[key] = engine._sorted(be.fetch(engine.OUTPUT))
        out[key]["steps"] = int(be.control()[0][5])
    def rel(a, b):  # in float64, where 1e-300 does not underflow
        if a.size == 0:  # a scene without strength carries no stress tensor
            return 0.0
        a, b = a.astype(np.float64), b.astype(np.float64)
        return float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1e-300)))

    def scaled(a, b):  # relative to the field's largest value: v is ~1e-17 in still gas
        if a.size == 0:
            return 0.0
        a, b = a.astype(np.float64), b.astype(np.float64)
        return float(np.max(np.abs(a - b)) / (np.max(np.abs(a)) or 1.0))

    diff = {path: {k: rel(out["cpu"][k], out[path][k]) for k in FIELDS} for path in PATHS[name]}
    for path in PATHS[name]:
        diff[path]["scaled"] = {k: scaled(out["cpu"][k], out[path][k]) for k in FIELDS}
    diff["steps"] = {k: out[k]["steps"] for k in ("cpu",) + PATHS[name]}
    diff["n"] = scene.n
    if "cuda-fallback" in PATHS[name]:
        diff["fallback"] = fallback
    if "cuda-tiled" in PATHS[name]:
        diff["tiles"] = tiles
    if "cuda-grid-stamped" in PATHS[name]:
        seq = marks.ravel()
        diff["marks"] = {"filled": bool((seq > 0).all()), "ordered": bool((np.diff(seq) >= 0).all())}
    return diff


if __name__ == "__main__":
    sim_fixes.install()
    print(json.dumps({name: compare(name) for name in sys.argv[1:] or CASES}))
