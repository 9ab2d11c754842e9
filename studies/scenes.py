"""Scenes: a problem plus an SPH method, as data (`studies/scenes/*.toml`), turned into
the engine's particle arrays.

Riemann problems get equal-mass particles on a regular lattice per side: the particle
mass is the total mass over `n`, spacing m / rho per side, left particles at
x0 - k dx_L and right ones at x0 + k dx_R (k = 1, 2, ...), exactly the seed article's
layout (`lattice = "seed"`), or with `lattice = "centred"` at x0 -+ (k - 1/2) dx, each
particle at the centre of its own volume m / rho so that the volumes tile the tube: at a
contact the seed layout leaves a gap of (dx_L + dx_R) / 2 that no particle covers, and
kernel sums across the jump come out short by up to a quarter (stationary contact). The
density wave gets equal masses placed by inverting its cumulative mass.
The smoothing length is uniform: the scene's `h`, or `eta` times the coarsest initial
spacing (the default 4/3 is the seed's h / dx on its coarse side). A per-particle h that
follows the local spacing is not offered: with equal masses h then jumps by the density
ratio at the contact, and without adaptive h and its grad-h terms the pressure there
does not balance (Sod at 720 particles: L1(rho) 3.3e-2 with h = 1.5 dx per side against
5.5e-3 with h = 1.5 dx_max).
Transmissive problem ends become `buffer` ends: frozen particles continuing the lattice
for two kernel supports plus the distance the side's flow covers by t_end, drifting with
that flow at their initial state, so the fluid sees the undisturbed state (exact as
long as no wave reaches the end, which the catalog's domains ensure).
"""
import math
from pathlib import Path
import tomllib

import numpy as np

from sph.engine import DENSITY_TERMS, PRECISIONS, Scene
from sph.kernels import SUPPORT
from studies import problems
from studies.errors import InputError

CATALOG = Path(__file__).parent / "scenes"
DEFAULTS = {"n": 400, "h": None, "eta": 4.0 / 3.0, "kernel": "cubic", "boundary": None,
            "terms": ["summation-density", "momentum", "energy", "monaghan-viscosity"],
            "alpha": 1.0, "beta": 1.0, "eps": 0.01, "cfl": 0.3, "cfl_force": 0.25, "alpha_u": 1.0,
            "delta": 0.1, "alpha_min": 0.1, "switch_sigma": 0.1, "domain": "full", "precision": "float64",
            "lattice": "seed"}
DOMAINS = ("full", "auto")
LATTICES = ("seed", "centred")
# domain = "auto": the particles kept are those that can influence the analysis window by
# t_end: the window widened by the fastest characteristic speed times t_end, times this
# factor, plus this many kernel supports. Measured on sod-seed and liu-liu: window L1
# errors change by < 1e-7 relative with these; even 0.6 and no support stays < 4e-4.
AUTO_MARGIN = 1.05
AUTO_SUPPORTS = 1
SCENE_BOUNDARIES = ("free", "buffer", "periodic", "walls")
MIN_PER_SIDE = 8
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
    return problem, method


def with_density(method, density):
    """The method with its density term replaced by `density` (summation|continuity)."""
    term = f"{density}-density"
    if term not in DENSITY_TERMS:
        raise InputError(f"density = {density!r}: must be summation or continuity")
    terms = [t for t in method["terms"] if t not in DENSITY_TERMS]
    return dict(method, terms=[term] + terms)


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
                out[key] = int(text) if key == "n" else float(text)
            except ValueError:
                raise InputError(f"{key} = {text!r}: must be a number") from None
    return out


def _check(method):
    n = method["n"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise InputError(f"n = {n!r}: must be an integer >= 2")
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


def reach(problem, h):
    """Half-width added to the window by domain = "auto": the fastest characteristic
    speed |v| + c of the exact solution (or a faster wave front) times t_end, with the
    AUTO_MARGIN factor, plus AUTO_SUPPORTS kernel supports."""
    from reference import riemann
    x = np.linspace(*problem.domain, 20001)
    s = problem.exact(x, problem.t_end)
    ok = s["rho"] > 0
    c_max = np.max(np.abs(s["v"][ok]) + np.sqrt(problem.gamma * s["p"][ok] / s["rho"][ok]))
    c_max = max(c_max, riemann.max_signal_speed(problem.left, problem.right, problem.gamma))
    return AUTO_MARGIN * c_max * problem.t_end + AUTO_SUPPORTS * SUPPORT * h


def _lattice(problem, method):
    """Positions, spacings and frozen flags for a Riemann problem, and the particle
    count of the full domain (the resolution n refers to the full domain, also when
    domain = "auto" keeps only the particles that matter)."""
    (a, b), x0 = problem.domain, problem.x0
    rl, rr = problem.left[0], problem.right[0]
    mass = (rl * (x0 - a) + rr * (b - x0)) / method["n"]
    dxl, dxr = mass / rl, mass / rr
    nl, nr = round((x0 - a) / dxl), round((b - x0) / dxr)
    if min(nl, nr) < MIN_PER_SIDE:
        need = math.ceil(method["n"] * MIN_PER_SIDE / min(nl, nr, MIN_PER_SIDE - 0.5))
        raise InputError(f"n = {method['n']}: gives {nl} + {nr} particles; equal masses need "
                         f"n >= about {need} for {MIN_PER_SIDE} on each side of the jump")
    h = method["h"] or method["eta"] * max(dxl, dxr)
    full = nl + nr
    buffer = method["boundary"] == "buffer"
    if method["domain"] == "auto":
        r = reach(problem, h)
        nl = min(nl, math.floor((x0 - (problem.window[0] - r)) / dxl))
        nr = min(nr, math.floor((problem.window[1] + r - x0) / dxr))
        buffer = True  # the cut ends see the undisturbed state, as the waves never get there
    # a buffer is two kernel supports, plus the distance its side's flow covers by t_end:
    # it drifts with that flow, so an inflow end stays fed and an outflow end stays covered
    drift_l, drift_r = abs(problem.left[1]) * problem.t_end, abs(problem.right[1]) * problem.t_end
    extra_l = math.ceil((2 * SUPPORT * h + drift_l) / dxl) if buffer else 0
    extra_r = math.ceil((2 * SUPPORT * h + drift_r) / dxr) if buffer else 0
    kl = np.arange(nl + extra_l, 0, -1)
    kr = np.arange(1, nr + extra_r + 1)
    off = 0.5 if method["lattice"] == "centred" else 0.0
    x = np.concatenate([x0 - (kl - off) * dxl, x0 + (kr - off) * dxr])
    spacing = np.concatenate([np.full(kl.size, dxl), np.full(kr.size, dxr)])
    frozen = np.concatenate([kl > nl, kr > nr])
    return x, spacing, frozen, mass, full


def _wave_positions(problem, n):
    """Equal-mass positions of the density wave: M(x_k) = (k + 1/2) m, by Newton."""
    (a, b), w = problem.domain, problem.wave
    length = b - a
    kk = 2 * math.pi * w["wavenumber"] / length
    total = w["rho0"] * length  # the sine integrates to zero over whole wavelengths
    target = (np.arange(n) + 0.5) * total / n
    x = a + target / w["rho0"]
    for _ in range(50):
        cum = w["rho0"] * ((x - a) + w["amplitude"] * (1 - np.cos(kk * (x - a))) / kk)
        x = x - (cum - target) / problem.initial(x)[0]
    return x, total / n


def _piecewise_positions(problem, method):
    """Equal masses placed by inverting the cumulative mass of the initial density (so a
    region's spacing is m / rho there), with buffer ends like the Riemann lattice's:
    frozen continuations of the end states, two supports plus the end flow's drift."""
    a, b = problem.domain
    grid = np.linspace(a, b, 400 * method["n"] + 1)
    rho = problem.initial(grid)[0]
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(grid))])
    mass = cum[-1] / method["n"]
    x = np.interp((np.arange(method["n"]) + 0.5) * mass, cum, grid)
    spacing = mass / problem.initial(x)[0]
    frozen = np.zeros(x.size, bool)
    if method["boundary"] == "buffer":
        h = method["h"] or method["eta"] * float(spacing.max())
        ends = []
        for edge, sign in ((a, -1.0), (b, 1.0)):
            rho_e, v_e, _ = problem.initial(np.array([edge]))[:, 0]
            dx = mass / rho_e
            k = np.arange(1, math.ceil((2 * SUPPORT * h + abs(v_e) * problem.t_end) / dx) + 1)
            ends.append(edge + sign * (k - 0.5) * dx)
        x = np.concatenate([ends[0][::-1], x, ends[1]])
        frozen = np.concatenate([np.ones(ends[0].size, bool), frozen, np.ones(ends[1].size, bool)])
        spacing = mass / problem.initial(x)[0]
    return x, spacing, frozen, mass


def _blast_energy(problem, method, x, e, mass, frozen):
    """sedov: the core particles' energy set so that they carry exactly the blast energy
    above the ambient (the lattice samples the core's width only to a spacing)."""
    b = problem.blast
    core = (np.abs(x - b["x0"]) < b["width"]) & ~frozen
    if core.sum() < 2:
        raise InputError(f"n = {method['n']}: the blast core (width {b['width']}) holds {int(core.sum())} "
                         "particles; raise n or blast.width so it holds at least 2")
    e0 = b["p0"] / ((problem.gamma - 1.0) * b["rho0"])
    return np.where(core, e0 + b["energy"] / (mass * core.sum()), e)


def build(problem, method, name=None):
    """The engine Scene for a problem and a method dict."""
    if problem.kind == "riemann":
        x, spacing, frozen, mass, full = _lattice(problem, method)
    elif problem.kind in ("piecewise", "sedov"):
        if method["domain"] == "auto":
            raise InputError("domain = 'auto': only for Riemann problems")
        x, spacing, frozen, mass = _piecewise_positions(problem, method)
        full = int((~frozen).sum())
    else:
        if method["domain"] == "auto":
            raise InputError("domain = 'auto': only for Riemann problems (a periodic wave fills its box)")
        x, mass = _wave_positions(problem, method["n"])
        full = x.size
        frozen = np.zeros(x.size, bool)
        spacing = mass / problem.initial(x)[0]
    rho, v, p = problem.initial(x)
    if problem.kind == "riemann":  # the jump sits between lattice points: assign by side
        left = x < problem.x0
        for q, k in ((rho, 0), (v, 1), (p, 2)):
            q[:] = np.where(left, problem.left[k], problem.right[k])
    e = p / ((problem.gamma - 1.0) * rho)
    if problem.kind == "sedov":
        e = _blast_energy(problem, method, x, e, mass, frozen)
    if "adaptive-h" in method["terms"]:  # a first guess; the engine solves h with rho
        h = method["eta"] * spacing
    else:
        h = np.full(x.size, float(method["h"]) if method["h"] else method["eta"] * float(spacing.max()))
    boundary, domain = method["boundary"], problem.domain
    if frozen.any():  # buffer ends: open boundaries at the fluid's initial extent
        half = 0.5 * spacing[~frozen]
        boundary = "open"
        domain = (float(np.min(x[~frozen] - half)), float(np.max(x[~frozen] + half)))
    return Scene(pos=x[None, :], vel=v[None, :], rho=rho, e=e,
                 m=np.full(x.size, mass), h=h, gamma=problem.gamma, t_end=problem.t_end,
                 domain=domain, terms=tuple(method["terms"]), kernel=method["kernel"],
                 boundary=boundary, alpha=float(method["alpha"]), beta=float(method["beta"]),
                 eps=float(method["eps"]), cfl=float(method["cfl"]),
                 cfl_force=float(method["cfl_force"]), alpha_u=float(method["alpha_u"]),
                 delta=float(method["delta"]), alpha_min=float(method["alpha_min"]),
                 switch_sigma=float(method["switch_sigma"]), eta=float(method["eta"]),
                 precision=method["precision"], frozen=frozen, name=name or problem.name,
                 full_domain_particles=full)

