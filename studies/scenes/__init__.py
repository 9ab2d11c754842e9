"""Scenes: a problem plus an SPH method, as data (TOML files beside this module), turned
into the engine's particle arrays.

The problem's kind places the particles (`Problem.lattice`: equal masses, buffer ends,
domain = "auto"); the method gives the smoothing length, uniform unless adaptive: the
scene's `h`, or `eta` times the coarsest initial spacing (the default 4/3 is the seed's
h / dx on its coarse side). A per-particle h that follows the local spacing is not
offered: with equal masses h then jumps by the density ratio at the contact, and
without adaptive h and its grad-h terms the pressure there does not balance (Sod at 720
particles: L1(rho) 3.3e-2 with h = 1.5 dx per side against 5.5e-3 with h = 1.5 dx_max).
Transmissive problem ends become `buffer` ends: frozen particles continuing the lattice,
drifting with the end state, so the fluid sees the undisturbed state (exact as long as
no wave reaches the end, which the catalog's domains ensure).
"""
from pathlib import Path
import tomllib

import numpy as np

from sph.engine import DENSITY_TERMS, PRECISIONS, Scene, SceneError, check_terms
from studies import problems
from studies.io.errors import InputError

CATALOG = Path(__file__).parent
DEFAULTS = {"n": 400, "h": None, "eta": 4.0 / 3.0, "kernel": "cubic", "boundary": None,
            "terms": ["summation-density", "momentum", "energy", "monaghan-viscosity"],
            "alpha": 1.0, "beta": 1.0, "eps": 0.01, "cfl": 0.3, "cfl_force": 0.25, "alpha_u": 1.0,
            "delta": 0.1, "alpha_min": 0.1, "switch_sigma": 0.1, "domain": "full", "precision": "float64",
            "lattice": "seed", "seed": 0, "v": None}
DOMAINS = ("full", "auto")
LATTICES = ("seed", "centred", "close-packed", "glass")
SCENE_BOUNDARIES = ("free", "buffer", "periodic", "walls")
_FROM_PROBLEM = {"transmissive": "buffer", "periodic": "periodic", "reflective": "walls"}


def names():
    return sorted(p.stem for p in CATALOG.glob("*.toml"))


def method_for(name, overrides=None):
    """(problem, method dict) for a scene file or a catalog problem, with overrides
    (already typed) applied. Unknown keys are rejected."""
    path = Path(name)
    data = {}
    if path.suffix == ".toml":
        if not path.exists():
            raise InputError(f"scene = {name!r}: no such file")
        data = tomllib.loads(path.read_text())
    elif (CATALOG / f"{name}.toml").exists():
        data = tomllib.loads((CATALOG / f"{name}.toml").read_text())
    else:
        data = {"problem": name}  # any catalog problem is a scene with the default method
    problem = problems.load(data.pop("problem", name))
    method = dict(DEFAULTS)
    for source in (data, overrides or {}):
        for key, value in source.items():
            if key not in DEFAULTS:
                raise InputError(f"{key}: unknown scene key (known: {', '.join(DEFAULTS)})")
            method[key] = value
    if method["boundary"] is None:
        method["boundary"] = _FROM_PROBLEM[problem.boundary]
    _check(method)
    if method["v"] is not None:  # a problem parameter the scenes sweep: the impact speed
        problem = problem.at_speed(method["v"])
    if method["lattice"] in ("close-packed", "glass") and not problem.fills_box:
        raise InputError(f"lattice = {method['lattice']!r}: a 2D or 3D lattice filling a box, which "
                         f"{problem.name} (kind {problem.kind}, dim = {problem.dim}) does not take")
    return problem, method


# coefficients that act only through a term: without it they are not part of the method
_THROUGH = {"alpha_u": "artificial-conductivity", "delta": "density-diffusion",
            "alpha_min": "viscosity-switch", "switch_sigma": "viscosity-switch",
            "alpha": "monaghan-viscosity", "beta": "monaghan-viscosity", "eps": "monaghan-viscosity"}


def effective(method):
    """The method as it acts: without the coefficients of terms it does not have, without
    eta where h is given and not adaptive, and without the seed but for a glass."""
    terms = set(method["terms"])
    out = {k: v for k, v in method.items() if _THROUGH.get(k, "") in terms or k not in _THROUGH}
    if method.get("h") is not None and "adaptive-h" not in terms:
        out.pop("eta", None)
    if method.get("lattice") != "glass":
        out.pop("seed", None)
    if method.get("v") is None:
        out.pop("v", None)
    return out


def with_density(method, density):
    """The method with its density term replaced by `density` (summation|continuity)."""
    term = f"{density}-density"
    if term not in DENSITY_TERMS:
        raise InputError(f"density = {density!r}: must be summation or continuity")
    terms = [t for t in method["terms"] if t not in DENSITY_TERMS]
    out = dict(method, terms=[term] + terms)
    _check(out)
    return out


def density_of(method):
    """summation or continuity: the method's density term."""
    return next(t for t in method["terms"] if t in DENSITY_TERMS).split("-")[0]


def parse_set(pairs):
    """--set key=value pairs, typed by the default's type."""
    out = {}
    for pair in pairs or []:
        if "=" not in pair:
            raise InputError(f"--set {pair!r}: expected key=value")
        key, text = pair.split("=", 1)
        if key not in DEFAULTS:
            raise InputError(f"{key}: unknown scene key (known: {', '.join(DEFAULTS)})")
        if key == "terms":
            out[key] = [t for t in text.split(",") if t]
        elif key in ("kernel", "boundary", "domain", "precision", "lattice"):
            out[key] = text
        else:
            try:
                out[key] = int(text) if key in ("n", "seed") else float(text)
            except ValueError:
                raise InputError(f"{key} = {text!r}: must be a number") from None
    return out


def _check(method):
    n = method["n"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise InputError(f"n = {n!r}: must be an integer >= 2")
    v = method["v"]
    if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0):
        raise InputError(f"v = {v!r}: must be > 0 (the impact speed, m/s)")
    seed = method["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed = {seed!r}: must be an integer >= 0")
    if method["h"] is not None and not (isinstance(method["h"], (int, float)) and method["h"] > 0):
        raise InputError(f"h = {method['h']!r}: must be > 0")
    if not (isinstance(method["eta"], (int, float)) and method["eta"] > 0):
        raise InputError(f"eta = {method['eta']!r}: must be > 0")
    if method["boundary"] not in SCENE_BOUNDARIES:
        raise InputError(f"boundary = {method['boundary']!r}: must be one of {', '.join(SCENE_BOUNDARIES)}")
    if method["precision"] not in PRECISIONS:
        raise InputError(f"precision = {method['precision']!r}: must be one of {', '.join(PRECISIONS)}")
    if method["domain"] not in DOMAINS:
        raise InputError(f"domain = {method['domain']!r}: must be one of {', '.join(DOMAINS)}")
    if method["lattice"] not in LATTICES:
        raise InputError(f"lattice = {method['lattice']!r}: must be one of {', '.join(LATTICES)}")
    if method["domain"] == "auto" and method["boundary"] in ("periodic", "walls"):
        raise InputError(f"domain = 'auto': needs free or buffer ends, not boundary = {method['boundary']!r}")
    if not isinstance(method["terms"], list):
        raise InputError(f"terms = {method['terms']!r}: must be a list of term names")
    try:  # here, so that a study is refused before its first case, not at its first bad one
        check_terms(method["terms"])
    except SceneError as err:
        raise InputError(str(err)) from None


def build(problem, method, name=None):
    """The engine Scene for a problem and a method dict: the problem's lattice, its
    initial state on it, and the smoothing lengths and boundary the method asks for."""
    lat = problem.lattice(method)
    pos = lat.x[None, :] if lat.transverse is None else np.vstack([lat.x[None, :], lat.transverse])
    x = problem.coordinate(pos)
    rho, v, p = problem.initial_at(pos)
    e = problem.particle_energy(x, p / ((problem.gamma - 1.0) * rho), lat, method)
    if "adaptive-h" in method["terms"]:  # a first guess; the engine solves h with rho
        h = method["eta"] * lat.spacing
    else:
        h = np.full(x.size, float(method["h"]) if method["h"] else method["eta"] * float(lat.spacing.max()))
    boundary, domain = method["boundary"], problem.domain
    if boundary == "buffer" and lat.transverse is not None and not lat.frozen.any():
        boundary = "free"  # a radial problem's free edges: its gas is cold, nothing comes in
    if lat.held:  # held particles (a clamp among free ends, an obstacle in a tank)
        boundary = "free" if boundary == "buffer" else boundary
    elif lat.frozen.any():  # buffer ends: open boundaries at the fluid's initial extent
        half = 0.5 * lat.axis_spacing[~lat.frozen]
        boundary = "open"
        domain = (float(np.min(x[~lat.frozen] - half)), float(np.max(x[~lat.frozen] + half)))
    coefficients = {k: float(method[k]) for k in ("alpha", "beta", "eps", "cfl", "cfl_force", "alpha_u", "delta",
                                                  "alpha_min", "switch_sigma", "eta")}
    return Scene(pos=pos, vel=problem.velocity(pos, v), rho=rho, e=e, m=np.broadcast_to(np.asarray(lat.mass, float), x.shape).copy(), h=h,
                 gamma=problem.gamma, t_end=problem.t_end, domain=domain, terms=tuple(method["terms"]),
                 kernel=method["kernel"], boundary=boundary, precision=method["precision"],
                 frozen=None if lat.held else lat.frozen, held=lat.frozen if lat.held else None,
                 name=name or problem.name, full_domain_particles=lat.full, box=lat.box,
                 transverse=lat.modes, dp=float(lat.spacing.max()), **coefficients, **problem.constants())
