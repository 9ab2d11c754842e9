"""The SPH engine: a scene's particles and method in, the final particle state out.

The time loop runs on the backend's device; the host looks at the control values only
every `check_every` steps (to stop at t_end or on a failure), keeping the state at each
look as the last good one. A failure raises `SimulationError` carrying that state."""
from dataclasses import dataclass
import math
import time

import numpy as np

from sph import state as S
from sph.bodies import make_bodies
from sph.lagrangian import fit_rows, stress_rows
from sph.boundaries import BOUNDARY_MODES, TRANSVERSE, mirror_codes, modes_of
from sph.pairs import LIST_ROWS, PAR, lists_pairs
from sph.kernels import KERNELS, SUPPORT
from sph.neighbours import LEVELS_MAX

TERMS = ("summation-density", "continuity-density", "momentum", "energy", "monaghan-viscosity",
         "artificial-conductivity", "density-diffusion", "renormalised-diffusion", "viscosity-switch", "adaptive-h",
         "pressure-energy", "tait-eos", "gravity", "no-tension", "stiff-eos", "elastic", "von-mises",
         "artificial-stress", "kernel-correction", "johnson-cook", "total-lagrangian", "quadratic-fit")
DENSITY_TERMS = ("summation-density", "continuity-density")
# a total-Lagrangian solid's only companions: its density is rho0 / det F, its pressure
# and shear stress Saint Venant-Kirchhoff's with K = rho0 c0^2 and G = shear
TOTAL_LAGRANGIAN = ("total-lagrangian", "momentum", "stiff-eos")
# and its one option: the deformation gradient exact for quadratic fields (2D)
TOTAL_LAGRANGIAN_OPTIONS = ("quadratic-fit",)
# total-lagrangian: the cells are this much larger than a support, so that a pair of the
# reference lattice stays among a particle's candidates while the solid stretches by up
# to half (its pairs are those of the reference positions, wherever the particles are)
STRETCH_MARGIN = 1.5
BOUNDARIES = tuple(BOUNDARY_MODES)
BACKENDS = ("auto", "cpu", "cuda")
# float32 stores in 4 bytes the fields a step recomputes or only reads (m, h, p, c, the
# rates); the arithmetic, time, the time step, the grid and the fields a step adds to stay
# float64: a float32 coordinate near 0.5 is off by up to 6% of the spacing of 1e6 particles
# on a unit tube (two of 1e7 coincide), and an increment to e or v below half a unit in its
# last place, as a step's is at such resolution, would be lost
PRECISIONS = ("float64", "float32")
ACCUMULATED = ("pos", "vel", "rho", "e", "alpha")
STATE = S.STATE


class SceneError(ValueError):
    """Bad scene input; the message names the field and the value."""


class SimulationError(RuntimeError):
    """A run that went bad; `state` is the last good particle state (host arrays)."""

    def __init__(self, message, state, t, steps):
        super().__init__(message)
        self.state, self.t, self.steps = state, t, steps


@dataclass
class Scene:
    """Particles (pos, vel: (dim, N); rho, e, m, h: (N,); frozen: bool (N,)) and the
    method. `domain` bounds the box along axis 0 (walls, period), `boundary` is axis 0's;
    `box` bounds axes 1.. and `transverse` gives their boundaries (free, periodic, walls)."""

    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    e: np.ndarray
    m: np.ndarray
    h: np.ndarray
    gamma: float
    t_end: float
    domain: tuple
    terms: tuple = ("summation-density", "momentum", "energy", "monaghan-viscosity")
    kernel: str = "cubic"
    boundary: str = "free"
    alpha: float = 1.0
    beta: float = 1.0
    eps: float = 0.01
    cfl: float = 0.3
    cfl_force: float = 0.25
    alpha_u: float = 1.0
    delta: float = 0.1          # density diffusion strength
    alpha_min: float = 0.1      # viscosity switch: the floor alpha decays to
    switch_sigma: float = 0.1   # viscosity switch: decay rate in units of c / h
    eta: float = 1.2            # adaptive h: h = eta (m / rho)^(1 / dim)
    rho0: float = 1.0           # tait-eos: the reference density
    c0: float = 1.0             # tait-eos: the sound speed at rho0
    g: float = 0.0              # gravity: its acceleration, downward along the last axis
    shear: float = 0.0          # elastic: the shear modulus G (stiff-eos: K = rho0 c0^2)
    yield_stress: float = 0.0   # von-mises: the yield stress, Johnson & Cook's A
    jc_b: float = 0.0           # von-mises: Johnson & Cook's hardening B (0: perfectly plastic)
    jc_n: float = 1.0           # von-mises: Johnson & Cook's hardening exponent n
    jc_c: float = 0.0           # johnson-cook: the strain-rate coefficient C
    jc_m: float = 1.0           # johnson-cook: the thermal-softening exponent m
    t_melt: float = 0.0         # johnson-cook: the melting temperature (K; 0: no softening)
    t_room: float = 294.0       # johnson-cook: the room temperature, the solid's at the start (K)
    heat_capacity: float = 0.0  # johnson-cook: the specific heat (J / (kg K))
    stress_eps: float = 0.3     # artificial-stress: Monaghan's epsilon
    stress_n: float = 4.0       # artificial-stress: the exponent of W / W(dp)
    dp: float = 0.0             # artificial-stress: the initial particle spacing
    precision: str = "float64"  # storage of the fields not ACCUMULATED (PRECISIONS)
    frozen: np.ndarray = None
    held: np.ndarray = None     # bool (N,): held in place at their velocity (a clamp)
    name: str = "scene"
    full_domain_particles: int = 0  # the fluid count without trimming (0: not trimmed)
    box: tuple = ()             # (lo, hi) of each axis after the first
    transverse: tuple = ()      # the boundary of each axis after the first (TRANSVERSE)

    @property
    def boundaries(self):
        """Each axis's boundary."""
        return (self.boundary,) + tuple(self.transverse)

    @property
    def dim(self):
        return self.pos.shape[0]

    @property
    def n(self):
        return self.pos.shape[1]

    def validate(self):
        def bad(name, value, why):
            raise SceneError(f"{name} = {value!r}: {why}")

        if self.pos.ndim != 2 or self.pos.shape[0] not in (1, 2, 3):
            bad("pos.shape", self.pos.shape, "must be (dim, N) with dim 1, 2 or 3")
        if self.n < 2:
            bad("n", self.n, "need at least 2 particles")
        for name in ("rho", "e", "m", "h"):
            a = getattr(self, name)
            if a.shape != (self.n,):
                bad(f"{name}.shape", a.shape, f"must be ({self.n},)")
            positive = name != "e" or "energy" in self.terms  # without the energy equation e is carried unused
            ok = np.isfinite(a) & ((a > 0) if positive else (a >= 0))
            if not np.all(ok):
                i = int(np.argmax(~ok))
                bad(f"{name}[{i}]", float(a[i]), f"must be finite and {'>' if positive else '>='} 0")
        if not self.gamma > 1.0:
            bad("gamma", self.gamma, "must be > 1")
        if not self.t_end > 0.0:
            bad("t_end", self.t_end, "must be > 0")
        if not 0.0 < self.cfl <= 1.0:
            bad("cfl", self.cfl, "must be in (0, 1]")
        if not 0.0 < self.cfl_force <= 1.0:
            bad("cfl_force", self.cfl_force, "must be in (0, 1]")
        for name in ("alpha", "beta", "eps", "alpha_u", "delta", "alpha_min", "switch_sigma"):
            if not getattr(self, name) >= 0.0:
                bad(name, getattr(self, name), "must be >= 0")
        if not self.eta > 0.0:
            bad("eta", self.eta, "must be > 0")
        for name in ("rho0", "c0"):
            if not getattr(self, name) > 0.0:
                bad(name, getattr(self, name), "must be > 0")
        if not self.g >= 0.0:
            bad("g", self.g, "must be >= 0 (gravity pulls down the last axis)")
        strength = "total-lagrangian" if "total-lagrangian" in self.terms else "elastic"
        for name, term in (("shear", strength), ("yield_stress", "von-mises"), ("dp", "artificial-stress")):
            value = getattr(self, name)
            if not (value > 0.0 if term in self.terms else value >= 0.0):
                bad(name, value, f"must be {'> 0 with ' + term if term in self.terms else '>= 0'}")
        if "johnson-cook" in self.terms:
            if not self.jc_c >= 0.0:
                bad("jc_c", self.jc_c, "must be >= 0")
            if not self.jc_m > 0.0:
                bad("jc_m", self.jc_m, "must be > 0")
            if not (self.t_melt == 0.0 or self.t_melt > self.t_room >= 0.0):
                bad("t_melt", self.t_melt, f"must be 0 (no thermal softening) or above t_room = {self.t_room!r} >= 0")
            if self.t_melt > 0.0 and not self.heat_capacity > 0.0:
                bad("heat_capacity", self.heat_capacity, "must be > 0 with t_melt")
        for name in ("jc_b", "stress_eps"):
            if not getattr(self, name) >= 0.0:
                bad(name, getattr(self, name), "must be >= 0")
        for name in ("jc_n", "stress_n"):
            if not getattr(self, name) > 0.0:
                bad(name, getattr(self, name), "must be > 0")
        if "artificial-stress" in self.terms and self.dim == 3:
            bad("terms", list(self.terms), "artificial-stress is built for 1D and 2D (its principal axes in 2D)")
        if "gravity" in self.terms and self.dim == 1:
            bad("terms", list(self.terms), "gravity pulls along the last axis of a 2D or 3D scene")
        if self.precision not in PRECISIONS:
            bad("precision", self.precision, f"must be one of {', '.join(PRECISIONS)}")
        if self.kernel not in KERNELS:
            bad("kernel", self.kernel, f"must be one of {', '.join(KERNELS)}")
        if self.boundary not in BOUNDARIES:
            bad("boundary", self.boundary, f"must be one of {', '.join(BOUNDARIES)}")
        if len(self.transverse) != self.dim - 1 or len(self.box) != self.dim - 1:
            bad("transverse", self.transverse, f"a {self.dim}D scene needs a boundary and a box for "
                f"each of its {self.dim - 1} axes after the first (box = {self.box!r})")
        for k, (mode, (lo, hi)) in enumerate(zip(self.transverse, self.box), start=1):
            if mode not in TRANSVERSE:
                bad(f"transverse[{k - 1}]", mode, f"axis {k} must be one of {', '.join(TRANSVERSE)}")
            if not lo < hi:
                bad(f"box[{k - 1}]", (lo, hi), "must be (lo, hi) with lo < hi")
            inside = (self.pos[k] >= lo) & ((self.pos[k] < hi) if mode == "periodic" else (self.pos[k] <= hi))
            if mode != "free" and not np.all(inside):
                bad(f"pos[{k}]", (float(self.pos[k].min()), float(self.pos[k].max())),
                    f"a {mode} axis's particles must lie in [{lo}, {hi}{')' if mode == 'periodic' else ']'}")
        check_terms(self.terms)
        if "quadratic-fit" in self.terms and self.dim != 2:
            bad("terms", list(self.terms), f"quadratic-fit is built for 2D (its five monomials), not {self.dim}D")
        if "total-lagrangian" in self.terms and any(mode != "free" for mode in self.boundaries):
            bad("boundary", list(self.boundaries), "total-lagrangian is built for a solid in free space: "
                "every axis free (its pairs are the reference lattice's, with no images)")
        if "viscosity-switch" in self.terms and (not 0.0 <= self.alpha_min <= self.alpha or self.alpha == 0.0):
            bad("alpha_min", self.alpha_min, f"the switch needs 0 <= alpha_min <= alpha = {self.alpha} > 0")


def check_terms(terms):
    """SceneError unless `terms` is a set of terms that work together."""
    def bad(why, value=None):
        raise SceneError(f"terms = {list(terms)!r}: {why}" if value is None else f"terms = {value!r}: {why}")

    unknown = [t for t in terms if t not in TERMS]
    if unknown:
        bad(f"unknown term; known: {', '.join(TERMS)}", unknown[0])
    if "total-lagrangian" in terms:
        other = [t for t in terms if t not in TOTAL_LAGRANGIAN + TOTAL_LAGRANGIAN_OPTIONS]
        if other or not set(TOTAL_LAGRANGIAN) <= set(terms) or len(set(terms)) != len(terms):
            bad(f"total-lagrangian is a solid's whole method, with exactly {', '.join(TOTAL_LAGRANGIAN)} "
                f"and optionally {', '.join(TOTAL_LAGRANGIAN_OPTIONS)} (its density comes from the deformation, "
                "its stress from Saint Venant-Kirchhoff's law)")
        return
    if "quadratic-fit" in terms:
        bad("quadratic-fit is an option of total-lagrangian")
    if sum(t in DENSITY_TERMS for t in terms) != 1:
        bad(f"need exactly one of {', '.join(DENSITY_TERMS)}")
    if "momentum" not in terms:
        bad("needs 'momentum'")
    if "tait-eos" in terms and "stiff-eos" in terms:
        bad("one equation of state: tait-eos (a liquid) or stiff-eos (a solid)")
    for eos, matter in (("tait-eos", "a liquid's Tait pressure"), ("stiff-eos", "a solid's pressure")):
        if eos in terms:
            energy = f"acts on the energy, which {matter} does not depend on"
            gas_only = {"energy": energy, "pressure-energy": energy, "artificial-conductivity": energy,
                        "adaptive-h": "is built for a gas only"}
            for term, why in gas_only.items():
                if term in terms:
                    bad(f"{term} {why}")
    needs = {"density-diffusion": ("continuity-density", "acts on continuity-density only"),
             "renormalised-diffusion": ("density-diffusion", "is density-diffusion's Antuono et al. (2010) form"),
             "adaptive-h": ("summation-density", "is solved with summation-density"),
             "pressure-energy": ("summation-density", "is built on summation-density"),
             "viscosity-switch": ("monaghan-viscosity", "needs monaghan-viscosity"),
             "no-tension": ("tait-eos", "floors a liquid's pressure (tait-eos)"),
             "elastic": ("stiff-eos", "is a solid's deviatoric stress, with stiff-eos its pressure"),
             "von-mises": ("elastic", "limits the deviatoric stress of elastic"),
             "artificial-stress": ("elastic", "acts on a solid's stress (elastic)"),
             "kernel-correction": ("elastic", "corrects a solid's velocity gradient (elastic)"),
             "johnson-cook": ("von-mises", "scales the yield stress of von-mises")}
    for term, (other, why) in needs.items():
        if term in terms and other not in terms:
            bad(f"{term} {why}")
    if "energy" not in terms and "tait-eos" not in terms and "stiff-eos" not in terms:
        bad("gas dynamics needs 'energy' (a liquid: 'tait-eos', a solid: 'stiff-eos')")
    if "elastic" in terms and "continuity-density" not in terms:
        bad("elastic needs continuity-density (its stress and density move together, step by step)")


# adaptive h may grow to this factor of the scene's largest initial h: the cells are made
# that much larger (and the engine caps h there), so no neighbour is ever missed
H_GROWTH = 2.0
# cells to a kernel support: a search over 2 reach + 1 cells along an axis takes in
# 2 + 1 / reach supports for the 2 a neighbour can be in. Along axis 0 those cells are one
# run of slots; in 2D and 3D there is one such run for each row of cells across the other
# axes, (2 reach + 1)^(dim - 1) of them, so more cells cost more runs: two cells to a
# support there, the fastest of one to four on the CPU (docs/performance.md).
REACH = 4
REACH_ND = 2
# adaptive h searches a grid of levels (sph.neighbours), each finer one with cells half as
# wide, as many as keep the cells of all levels within this many per particle: in 3D a
# level has eight times the cells of the one above it, and Noh's h shrinks four-fold, two
# levels below the first
LEVEL_CELLS = 8


def reach_of(scene):
    return REACH if scene.dim == 1 else REACH_ND


def _grid(scene):
    """Cell grid over the particles' box with `reach_of` cells to the kernel support,
    and with adaptive h its finer levels (LEVEL_CELLS); returns grid_f, grid_i and the
    number of cells of all levels. Particles that later leave the box are clamped into
    its edge cells, which keeps every pair within reach (see neighbours.coord)."""
    dim = scene.dim
    growth = H_GROWTH if "adaptive-h" in scene.terms else STRETCH_MARGIN if "total-lagrangian" in scene.terms else 1.0
    support = SUPPORT * float(np.max(scene.h)) * growth
    reach = reach_of(scene)
    size = support / reach
    lo = np.empty(dim)
    ncell = np.empty(dim, dtype=np.int64)
    inv = np.empty(dim)
    bounds = (scene.domain,) + tuple(scene.box)
    period = np.empty(dim)
    for k, mode in enumerate(scene.boundaries):
        if mode in ("periodic", "walls"):
            a, b = bounds[k]
        else:
            a, b = float(scene.pos[k].min()) - support, float(scene.pos[k].max()) + support
        ncell[k] = max(1, int(math.floor((b - a) / size)))
        lo[k] = a
        inv[k] = ncell[k] / (b - a)
        period[k] = bounds[k][1] - bounds[k][0]
        # a search must not wrap onto itself: the 2 reach + 1 cells it visits must differ
        # (in 1D, where a search is one run, three supports)
        name = "domain" if k == 0 else f"box[{k - 1}]"
        cells = 3 * reach if dim == 1 else 2 * reach + 1
        if mode == "periodic" and ncell[k] < cells:
            raise SceneError(f"{name} = {list(bounds[k])}: a periodic axis needs >= {cells / reach:g} kernel "
                             f"supports ({cells * size:.4g})")
        # a particle sees the images across one wall of an axis, never both
        if mode == "walls" and period[k] < 2 * support:
            raise SceneError(f"{name} = {list(bounds[k])}: a walled axis needs >= 2 kernel supports "
                             f"({2 * support:.4g})")
    stride = np.cumprod(np.concatenate([[1], ncell[:-1]])).astype(np.int64)
    open_ends = 1.0 if scene.boundary == "open" else 0.0
    walls = np.array(bounds, dtype=float).T
    grid_f = np.concatenate([lo, inv, period, walls[0], walls[1], [open_ends]])
    cells = int(np.prod(ncell))
    levels = 1
    if "adaptive-h" in scene.terms:
        while levels < LEVELS_MAX and cells << (dim * levels) <= LEVEL_CELLS * scene.n:
            levels += 1
    offsets = np.zeros(LEVELS_MAX + 1, dtype=np.int64)
    offsets[1:levels + 1] = np.cumsum([cells << (dim * level) for level in range(levels)])
    offsets[levels + 1:] = offsets[levels]
    return grid_f, np.concatenate([ncell, stride, [levels], offsets]), int(offsets[levels])


def initial_state(scene):
    """Host arrays of the full engine state, in STATE order."""
    n, dim = scene.n, scene.dim
    real = np.dtype(scene.precision)
    grid_f, grid_i, ncells = _grid(scene)
    frozen = np.zeros(n, bool) if scene.frozen is None else np.asarray(scene.frozen, bool)
    held = np.zeros(n, bool) if scene.held is None else np.asarray(scene.held, bool)
    rho = scene.rho.astype(np.float64)
    p, c = eos_host(scene, rho, scene.e)
    ctl = np.zeros(S.CTL_SIZE)
    ctl[S.T_END] = scene.t_end
    ctl[S.DT_FLOOR] = 1e-9 * scene.t_end
    ctl[S.DT_MIN] = np.inf

    def z(shape, dtype=real):
        return np.zeros(shape, dtype)

    fields = {"pos": scene.pos, "vel": scene.vel, "m": scene.m, "h": scene.h, "rho": rho, "e": scene.e,
              "p": p, "c": c, "alpha": np.full(n, float(scene.alpha)),
              "omega": np.ones(n)}
    state = {k: np.array(v, field_dtype(k, scene.precision), copy=True) for k, v in fields.items()}
    state.update({
        "pid": np.arange(n, dtype=np.int64), "acc": z((dim, n)), "acc_old": z((dim, n)),
        "de": z(n), "de_old": z(n), "drho": z(n), "drho_old": z(n),
        "kind": np.where(frozen, S.FROZEN, np.where(held, S.HELD, 0)).astype(np.int32), "keys": z(n, np.int64),
        "cell_start": z(ncells, np.int64), "cell_count": z(ncells, np.int64), "dt_i": z(n),
        "grid_f": grid_f, "grid_i": grid_i, "ctl": ctl,
        "fail": np.array([S.NO_FAIL, 0], dtype=np.int64), "dalpha": z(n), "dalpha_old": z(n),
        "code": z(n, np.int64),
        "par": np.array([float(getattr(scene, name)) for name in PAR])})
    # a solid's stress tensors and plastic strain; none (0 rows) where the scene has no strength
    rows = S.TENSOR if "elastic" in scene.terms else 0
    state.update({name: z((rows, n), np.float64) for name in ("S", "dS", "dS_old", "R")})
    state["eps_p"] = z((1 if "von-mises" in scene.terms else 0, n), np.float64)
    state.update({name: z((1 if "johnson-cook" in scene.terms else 0, n), np.float64) for name in ("rate", "heat")})
    total = "total-lagrangian" in scene.terms
    state["ref"] = np.array(scene.pos if total else z((0, n)), np.float64)
    quadratic = "quadratic-fit" in scene.terms
    state["Q"] = z((stress_rows(dim, quadratic) if total else 0, n), np.float64)
    state["fit"] = (fit_rows(np.asarray(scene.pos, np.float64), scene.h, scene.m, scene.rho0, scene.kernel)
                    if quadratic else z((0, n), np.float64))
    state["grad_rho"] = z((dim if "renormalised-diffusion" in scene.terms else 0, n), np.float64)
    state["nbr"] = z((list_rows(scene), n), np.uint32)
    return {k: state[k] for k in STATE}


def list_rows(scene):
    """Rows of the pair list (sph.pairs): none where the terms allow no list, or where a
    neighbour's number and its mirror code would not fit the list's 32 bits."""
    modes = modes_of(scene.boundaries)
    if not lists_pairs(scene.terms) or scene.n * mirror_codes(scene.dim, modes) >= 2**32:
        return 0
    return LIST_ROWS[scene.dim]


def eos_host(scene, rho, e):
    """(p, c) of the scene's equation of state, on the host."""
    if "stiff-eos" in scene.terms:
        shear = scene.shear if "elastic" in scene.terms or "total-lagrangian" in scene.terms else 0.0
        return scene.c0**2 * (rho - scene.rho0), np.sqrt(scene.c0**2 + 4.0 * shear / (3.0 * rho))
    if "tait-eos" in scene.terms:
        ratio = rho / scene.rho0
        p = scene.rho0 * scene.c0**2 / scene.gamma * (ratio**scene.gamma - 1.0)
        return (np.maximum(p, 0.0) if "no-tension" in scene.terms else p,
                scene.c0 * ratio ** (0.5 * (scene.gamma - 1.0)))
    p = (scene.gamma - 1.0) * rho * e
    return p, np.sqrt(scene.gamma * p / rho)


def field_dtype(field, precision):
    """The dtype a real particle field is stored in at a precision (ACCUMULATED: float64)."""
    return np.dtype(np.float64 if field in ACCUMULATED else precision)


_BODIES = {}


def compile_key(scene):
    """What the compiled bodies depend on: scenes with equal keys share them (the
    physics parameters are read at run time from `par`, open ends from `grid_f`)."""
    modes = modes_of(scene.boundaries)
    return (scene.dim, scene.kernel, tuple(sorted(scene.terms)), modes, scene.precision, reach_of(scene))


def compiled_bodies(scene):
    key = compile_key(scene)
    if key not in _BODIES:
        _BODIES[key] = make_bodies(scene.dim, scene.kernel, frozenset(scene.terms), scene.boundaries,
                                     reach_of(scene))
    return _BODIES[key]


def cuda_available():
    try:
        from numba import cuda
        return cuda.is_available()
    except Exception:  # a missing driver raises many kinds of error; all mean "no GPU"
        return False


def resolve_backend(name):
    """cpu or cuda for a backend name (auto: cuda where there is a GPU); a bad name or a
    missing GPU is a SceneError."""
    if name not in BACKENDS:
        raise SceneError(f"backend = {name!r}: must be one of {', '.join(BACKENDS)}")
    if name == "auto":
        return "cuda" if cuda_available() else "cpu"
    if name == "cuda" and not cuda_available():
        raise SceneError("backend = 'cuda': no CUDA GPU is available on this machine")
    return name


def make_backend(name, scene, threads="adaptive"):
    """The backend that runs a scene; `threads` is the CPU's thread policy (sph.threads)."""
    if resolve_backend(name) == "cuda":
        from sph.cuda import CudaBackend
        return CudaBackend(compiled_bodies(scene), scene.n)
    from sph.cpu import CpuBackend
    return CpuBackend(compiled_bodies(scene), scene.n, threads)


OUTPUT = ("pid", "pos", "vel", "rho", "e", "p", "m", "h", "kind", "S", "eps_p")
# what a run keeps of its last good state at each check, for a failure's report
SAVED = OUTPUT + ("ctl",)
# what a checkpoint holds: all but the pair list, which each step's density pass rebuilds
RESUMED = tuple(k for k in STATE if k != "nbr")


def pressure(state, gamma, terms):
    """The pressure the scheme works with, per particle of an output state: with
    pressure-energy the smoothed one of the last density pass (its energies are the
    step's predicted ones, O(dt^2) from the final ones), a liquid's or a solid's from its
    equation of state, else (gamma - 1) rho e."""
    if "pressure-energy" in terms or "tait-eos" in terms or "stiff-eos" in terms:
        return state["p"]
    return (gamma - 1.0) * state["rho"] * state["e"]


def run(scene, backend="auto", check_every=64, snapshots=0, threads="adaptive", on_frame=None, on_pace=None,
        keep=None):
    """Advance a scene to t_end. Returns a dict with the host state (sorted by pid),
    t, steps, wall_s (the time loop alone), compile_s, backend, device, loop (cpu, or the
    CUDA backend's: grid, block or phases), and `frames`:
    the states at `snapshots` evenly spaced times before t_end (the time step is
    clipped to land on each), or none where `on_frame(state)` takes each as it comes (a
    long series need not be held; wall_s then includes its time). `threads`: the CPU
    backend's thread policy (sph.threads); the result's `thread_steps` says how many steps
    ran on how many threads. `on_pace(t, t_end, steps)` hears where the run is at every
    check (a long run's progress line).

    `keep` (studies.run.resume.Keep or alike) lets a run stop and go on: where
    `keep.resume` holds a checkpoint, the run starts from it, and at a check or after a
    frame where `keep.due()`, `keep.save(checkpoint)` takes one (the state but the pair
    list, which each step rebuilds; the target it was heading for; the time loop's wall
    time so far). A resumed run goes on as the uninterrupted one would, step for step;
    its wall_s is the sum of its sessions', `resumes` says how many there were. The
    frames before a checkpoint went to `on_frame` in an earlier session, so a run that
    holds its frames cannot keep."""
    scene.validate()
    if isinstance(snapshots, bool) or not isinstance(snapshots, int) or snapshots < 0:
        raise SceneError(f"snapshots = {snapshots!r}: must be an integer >= 0")
    if keep is not None and snapshots and on_frame is None:
        raise ValueError("a run that keeps checkpoints hands its frames to on_frame (an earlier session's are gone)")
    be = make_backend(backend, scene, threads)
    host = initial_state(scene)
    resume = None if keep is None else keep.resume

    start = time.perf_counter()
    warm = dict(host, ctl=host["ctl"].copy())
    warm["ctl"][S.T_END] = 1e-6 * scene.t_end  # a throw-away step that compiles every kernel
    be.load(warm)
    be.init()
    be.run_steps(1)
    be.synchronize()
    compile_s = time.perf_counter() - start

    targets = [scene.t_end * (k + 1) / (snapshots + 1) for k in range(snapshots)] + [scene.t_end]
    frames = []
    start = time.perf_counter()
    if resume is None:
        be.load(host)
        be.init()
        first, before, resumes = 0, 0.0, 0
    else:
        be.load(_resumed(resume["state"], host))
        be.set_control(resume["state"]["ctl"])  # load clears the step limit for a first rates; this is the last step's
        first, before, resumes = resume["target"], resume["wall_s"], resume["resumes"] + 1

    def keep_if_due(k):  # heading for target k, mid-way or from the frame before it
        if keep is not None and keep.due():
            keep.save({"state": be.fetch(RESUMED), "target": k, "resumes": resumes,
                       "wall_s": before + time.perf_counter() - start})

    good = be.checkpoint(SAVED)
    for k in range(first, len(targets)):
        target = targets[k]
        ctl, _ = be.control()
        ctl[S.T_END], ctl[S.DONE] = target, 0.0
        ctl[S.DT] = min(ctl[S.DT_MIN], target - ctl[S.T])
        be.set_control(ctl)
        while True:
            be.run_steps(check_every)
            ctl, fail = be.control()
            if fail[0] != S.NO_FAIL:
                raise _failure(fail, ctl, be.fetch(SAVED, good))
            if on_pace is not None:
                on_pace(float(ctl[S.T]), scene.t_end, int(ctl[S.STEPS]))
            if ctl[S.DONE] != 0.0:
                break
            keep_if_due(k)
            good = be.checkpoint(SAVED)
        if target < scene.t_end:
            frame = dict(_sorted(be.fetch(OUTPUT)), t=float(ctl[S.T]))
            if on_frame is None:
                frames.append(frame)
            else:
                on_frame(frame)
                keep_if_due(k + 1)
    be.synchronize()
    wall = before + time.perf_counter() - start
    return {"state": _sorted(be.fetch(OUTPUT)), "t": float(ctl[S.T]),
            "steps": int(ctl[S.STEPS]), "wall_s": wall, "compile_s": compile_s,
            "resumes": resumes,
            "backend": be.name, "device": be.device, "loop": be.loop, "frames": frames,
            "thread_steps": dict(be.threads.used) if be.name == "cpu" else {}}


def describe_failure(fail, ctl):
    """What went bad, where and when, from the fail and control slots."""
    code = int(fail[0])
    if code == S.DT_FAIL:
        what = f"time step collapsed below {ctl[S.DT_FLOOR]:.3g}"
    else:
        what = f"non-finite or non-positive {S.FAIL_FIELDS[code % 8 - 1]} of particle {code // 8}"
    return f"{what} at step {int(fail[1])}, t = {ctl[S.T]:.6g}"


def _failure(fail, ctl, good):
    t_good = float(good.pop("ctl")[S.T])
    msg = f"{describe_failure(fail, ctl)}; last good state: t = {t_good:.6g}"
    return SimulationError(msg, _sorted(good), t_good, int(fail[1]))


def _resumed(saved, host):
    """The host state of a checkpoint: its fields, each checked against the scene's
    initial one, and the scene's empty pair list."""
    for k in RESUMED:
        if k not in saved:
            raise ValueError(f"checkpoint field {k!r}: missing")
        if saved[k].shape != host[k].shape or saved[k].dtype != host[k].dtype:
            raise ValueError(f"checkpoint field {k!r} = {saved[k].shape} {saved[k].dtype}: this scene's is "
                             f"{host[k].shape} {host[k].dtype}")
    return {k: saved[k] if k in RESUMED else host[k] for k in STATE}


def _sorted(state):
    order = np.argsort(state["pid"], kind="stable")
    return {k: v[..., order] for k, v in state.items()}
