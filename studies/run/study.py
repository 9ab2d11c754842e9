"""Studies: a problem and a sweep over method axes, as TOML data; their cases; and the
one dataset a study produces (dims: the sweep axes).

An axis that does not apply to a solver (density for a mesh solver, limiter for SPH)
does not make new cases for it: such cases share one canonical case, whose result
fills every point of that axis.
"""
from dataclasses import dataclass
import hashlib
import itertools
import json
from pathlib import Path

from reference import finite_volume
from studies import problems, scenes
from studies.io.errors import InputError, read_toml

SOLVERS = ("sph", "exact", "godunov", "muscl", "pde")
MESH_KEYS = {"flux": ("godunov", "muscl"), "limiter": ("muscl",), "cfl": ("godunov", "muscl", "pde")}
SPH_KEYS = tuple(k for k in scenes.DEFAULTS if k not in ("n", "terms")) + ("density", "backend")
NORMS = ("L1", "L2", "Linf")
_TOP = {"description", "problem", "window", "norms", "metric", "repeats", "sweep", "sph", "mesh", "variants"}
METRICS = tuple(f"{norm}_{q}" for norm in NORMS for q in ("rho", "v", "p", "e"))


@dataclass(frozen=True)
class Study:
    name: str
    problem: object
    axes: dict           # axis name -> list of values, in sweep order
    sph: dict            # base scene: {"scene": name or file} and scene keys to override
    variants: dict       # named SPH variants the `variant` axis picks: scene keys (terms too)
    mesh: dict           # base mesh method: flux, limiter, cfl
    window: tuple
    norms: tuple
    repeats: int
    description: str = ""
    source: str = ""
    metric: str = "L1_rho"  # what the figures plot


def _axis_values(key, values):
    if not isinstance(values, list) or not values:
        raise InputError(f"sweep.{key} = {values!r}: must be a non-empty list")
    if len(set(map(json.dumps, values))) != len(values):
        raise InputError(f"sweep.{key} = {values!r}: repeated values")
    if key == "solver":
        for v in values:
            if v not in SOLVERS:
                raise InputError(f"sweep.solver = {v!r}: unknown solver (known: {', '.join(SOLVERS)})")
    if key == "resolution":
        for v in values:
            if isinstance(v, bool) or not isinstance(v, int) or v < 2:
                raise InputError(f"sweep.resolution = {v!r}: must be an integer >= 2")
    if key == "density":
        for v in values:
            if v not in ("summation", "continuity"):
                raise InputError(f"sweep.density = {v!r}: must be summation or continuity")
    if isinstance(scenes.DEFAULTS.get(key), float) or key in ("h", "cfl"):
        for v in values:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise InputError(f"sweep.{key} = {v!r}: must be a number")
    return list(values)


def parse(data, name="<study>", source=""):
    unknown = set(data) - _TOP
    if unknown:
        raise InputError(f"{sorted(unknown)[0]}: unknown study key (known: {', '.join(sorted(_TOP))})")
    if "problem" not in data:
        raise InputError("problem: missing")
    problem = problems.load(data["problem"])
    sweep = data.get("sweep")
    if not isinstance(sweep, dict) or not sweep:
        raise InputError("sweep: missing or empty; give at least solver and resolution")
    axes = {}
    for key, values in sweep.items():
        if key not in ("solver", "resolution", "variant") + SPH_KEYS + tuple(MESH_KEYS):
            raise InputError(f"sweep.{key}: unknown axis")
        axes[key] = _axis_values(key, values)
    variants = _variants(data.get("variants", {}), axes.get("variant"))
    for required in ("solver", "resolution"):
        if required not in axes:
            raise InputError(f"sweep.{required}: missing")
    window = data.get("window", list(problem.window))
    if (not isinstance(window, list) or len(window) != 2 or not window[0] < window[1]
            or window[0] < problem.domain[0] or window[1] > problem.domain[1]):
        raise InputError(f"window = {window!r}: must be [a, b] inside domain = {list(problem.domain)}")
    norms = tuple(data.get("norms", NORMS))
    for n in norms:
        if n not in NORMS:
            raise InputError(f"norms = {n!r}: unknown norm (known: {', '.join(NORMS)})")
    repeats = data.get("repeats", 3)
    if isinstance(repeats, bool) or not isinstance(repeats, int) or repeats < 1:
        raise InputError(f"repeats = {repeats!r}: must be an integer >= 1")
    sph = dict(data.get("sph", {}))
    unknown = set(sph) - {"scene"} - set(scenes.DEFAULTS)
    if unknown:
        raise InputError(f"sph.{sorted(unknown)[0]}: unknown key (known: scene, {', '.join(scenes.DEFAULTS)})")
    mesh = {"flux": "hllc", "limiter": "mc", "cfl": 0.9, **data.get("mesh", {})}
    unknown = set(mesh) - set(MESH_KEYS)
    if unknown:
        raise InputError(f"mesh.{sorted(unknown)[0]}: unknown key (known: {', '.join(MESH_KEYS)})")
    if mesh["flux"] not in finite_volume.FLUXES:
        raise InputError(f"mesh.flux = {mesh['flux']!r}: must be one of {', '.join(finite_volume.FLUXES)}")
    if mesh["limiter"] not in finite_volume.LIMITERS:
        raise InputError(f"mesh.limiter = {mesh['limiter']!r}: must be one of {', '.join(finite_volume.LIMITERS)}")
    metric = data.get("metric", "L1_rho")
    if metric not in METRICS:
        raise InputError(f"metric = {metric!r}: must be one of {', '.join(METRICS)}")
    study = Study(name=name, problem=problem, axes=axes, sph=sph, variants=variants, mesh=mesh,
                  window=(float(window[0]), float(window[1])), norms=norms, repeats=repeats,
                  description=str(data.get("description", "")), source=source, metric=metric)
    for case in cases(study):  # every case's method must validate before anything runs
        method_of(study, case)
    return study


def _variants(tables, names):
    """The named variants a `variant` axis picks, each a table of scene keys."""
    if not isinstance(tables, dict):
        raise InputError("variants: must be a table of named SPH variants")
    for vname, over in tables.items():
        if not isinstance(over, dict):
            raise InputError(f"variants.{vname}: must be a table of scene keys")
        unknown = set(over) - (set(scenes.DEFAULTS) - {"n"})
        if unknown:
            raise InputError(f"variants.{vname}.{sorted(unknown)[0]}: unknown scene key")
    for vname in names or []:
        if vname not in tables:
            raise InputError(f"sweep.variant = {vname!r}: no [variants.{vname}] table"
                             f"{' (defined: ' + ', '.join(tables) + ')' if tables else ''}")
    if tables and names is None:
        raise InputError(f"variants: {', '.join(tables)} defined, but no sweep.variant axis picks them")
    return {k: dict(v) for k, v in tables.items()}


def load(path):
    data, text = read_toml(path, "study")
    return parse(data, name=Path(path).stem, source=text)


def applies(axis, solver):
    if axis in ("solver", "resolution"):
        return True
    if axis == "cfl":  # both families have a CFL number; the exact solution has none
        return solver != "exact"
    if axis in MESH_KEYS:
        return solver in MESH_KEYS[axis]
    return solver == "sph"


def computed(case, first):
    """Whether a point of a study's grid is a computation of its own: every axis that does
    not apply to its solver is at its first value (`first`: axis -> first value)."""
    return "solver" not in case or all(applies(d, case["solver"]) or v == first[d] for d, v in case.items())


def cases(study):
    """Every point of the sweep grid, as dicts axis -> value."""
    names = list(study.axes)
    for values in itertools.product(*study.axes.values()):
        yield dict(zip(names, values))


def canonical(study, case):
    """The case with every axis that does not apply to its solver set to that axis's
    first value: cases equal here are one computation."""
    return {k: (v if applies(k, case["solver"]) else study.axes[k][0]) for k, v in case.items()}


def method_of(study, case, backend="auto"):
    """(solver, method dict) of a case. SPH methods are scene dicts plus `backend`;
    mesh methods are cells, flux, limiter, cfl."""
    solver = case["solver"]
    if solver == "sph":
        over = {k: v for k, v in study.sph.items() if k != "scene"}
        over.update(study.variants.get(case.get("variant"), {}))
        over.update({k: v for k, v in case.items() if k in scenes.DEFAULTS and k not in ("n", "terms")})
        over["n"] = case["resolution"]
        _, method = scenes.method_for(study.sph.get("scene", study.problem.name), over)
        if "density" in case:
            method = scenes.with_density(method, case["density"])
        method["backend"] = case.get("backend", backend)
        return solver, method
    method = {"cells": case["resolution"]}
    for key, solvers in MESH_KEYS.items():
        if solver in solvers:
            method[key] = case.get(key, study.mesh[key])
    return solver, method


def case_key(study, case, code_version, backend="auto"):
    """Hash of problem, solver, method and code version: the case's name in the store."""
    solver, method = method_of(study, canonical(study, case), backend)
    blob = json.dumps({"problem": repr(study.problem), "solver": solver,
                       "method": method, "window": study.window, "code": code_version},
                      sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:20]


def label(case):
    """The case as its solver sees it: the axes that do not apply to it (density for a
    mesh case) are left out."""
    return " ".join(f"{k}={v}" for k, v in case.items() if k == "solver" or applies(k, case["solver"]))
