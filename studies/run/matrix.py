"""The stability matrix: every hard problem under every method, each cell one of
completed within its error bound, completed with a large error, or failed (named).

A matrix file (`studies/hard_cases.toml`) lists problems, named SPH variants (terms and
scene keys), mesh solvers, a resolution (particles or cells; per problem if need be)
and the bound: L1(rho) over the window relative to the mean exact density there.
Cases are stored as they finish (`OUT/cases/<key>.nc`, keyed by problem, method and
code version), so an interrupted matrix resumes; the dataset has dims (problem, method)."""
import hashlib
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from studies.run import mesh, particles
from studies.io import norms
from studies.report import plots
from studies import problems, scenes
from studies.io.errors import InputError, read_toml
from studies.io.describe import code_version
from studies.io.solution import FIELDS, make_solution, positions, volumes, write_netcdf

STATUSES = ("ok", "large-error", "failed", "skipped")
MESH = ("godunov", "muscl")
_TOP = {"description", "problems", "resolution", "resolution_for", "bound", "bounds", "variants", "mesh", "skip"}


def parse(data, name="<matrix>"):
    unknown = set(data) - _TOP
    if unknown:
        raise InputError(f"{sorted(unknown)[0]}: unknown matrix key (known: {', '.join(sorted(_TOP))})")
    names = data.get("problems")
    if not isinstance(names, list) or not names:
        raise InputError(f"problems = {names!r}: must be a non-empty list of catalog problems")
    probs = {n: problems.load(n) for n in names}
    resolution = data.get("resolution", 400)
    per = dict(data.get("resolution_for", {}))
    for key, value in [("resolution", resolution)] + [(f"resolution_for.{k}", v) for k, v in per.items()]:
        if isinstance(value, bool) or not isinstance(value, int) or value < 2:
            raise InputError(f"{key} = {value!r}: must be an integer >= 2")
    for k in per:
        if k not in probs:
            raise InputError(f"resolution_for.{k}: not one of the matrix's problems")
    bound = data.get("bound", 0.05)
    bounds = dict(data.get("bounds", {}))
    for key, value in [("bound", bound)] + [(f"bounds.{k}", v) for k, v in bounds.items()]:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise InputError(f"{key} = {value!r}: must be a number > 0")
    variants = data.get("variants", {})
    if not isinstance(variants, dict):
        raise InputError("variants: must be a table of named SPH variants")
    methods = {}
    for vname, over in variants.items():
        if not isinstance(over, dict) or "terms" not in over:
            raise InputError(f"variants.{vname}: needs a terms list")
        for pname in probs:  # every variant must build for every problem before anything runs
            scenes.method_for(pname, dict(over, n=per.get(pname, resolution)))
        methods[vname] = ("sph", dict(over))
    for solver in data.get("mesh", []):
        if solver not in MESH:
            raise InputError(f"mesh = {solver!r}: must be among {', '.join(MESH)}")
        methods[solver] = (solver, {})
    if not methods:
        raise InputError("variants, mesh: the matrix has no methods")
    skip = {}
    for k, item in enumerate(data.get("skip", [])):
        if not isinstance(item, dict) or set(item) != {"problem", "method", "why"}:
            raise InputError(f"skip[{k}] = {item!r}: must be {{problem, method, why}}")
        if item["problem"] not in probs or item["method"] not in methods:
            raise InputError(f"skip[{k}]: {item['problem']!r} / {item['method']!r} is not a cell of the matrix")
        skip[(item["problem"], item["method"])] = str(item["why"])
    for pname, problem in probs.items():
        for solver in data.get("mesh", []):
            if problem.dim > 1:
                skip.setdefault((pname, solver), f"the {solver} solver is 1D; {pname} has dim = {problem.dim}")
    return {"name": name, "problems": probs, "methods": methods,
            "resolution": {p: per.get(p, resolution) for p in probs},
            "bound": {p: float(bounds.get(p, bound)) for p in probs}, "skip": skip,
            "description": str(data.get("description", ""))}


def load(path):
    data, _ = read_toml(path, "matrix")
    return parse(data, name=Path(path).stem)


def _key(problem, method_name, method, n, code, backend):
    text = json.dumps([problem.name, repr(problem), method_name, method, n, code, backend], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def extra_metrics(sol, problem):
    """The problem-specific checks: the pressure of a contact in equilibrium (the 1D
    stationary contact, the Saitoh-Makino square), Noh's plateau (planar, or 2D and 3D)."""
    out = {}
    if problem.name == "stationary-contact":
        out["p_uniformity"] = norms.pressure_uniformity(sol, problem.left[2])
    if problem.kind == "square":
        out["p_uniformity"] = norms.pressure_uniformity(sol, problem.square["p0"])
    if problem.name == "noh":
        out["noh_plateau_rho"] = norms.noh_plateau(sol, problem)
    if problem.kind == "implosion":
        out["noh_plateau_rho"] = norms.implosion_plateau(sol, problem)
    return out


def plateau_exact(problem):
    """Noh's post-shock density, ((gamma + 1) / (gamma - 1))^dim (4 planar for gamma
    5/3); nan for the other problems."""
    from studies.problems.implosion import post_shock_density
    if problem.name != "noh" and problem.kind != "implosion":
        return math.nan
    return post_shock_density(problem.gamma, problem.dim)


def run_case(matrix, pname, mname, backend):
    """One cell of the matrix as a Solution whose attrs carry status and metrics."""
    from sph.engine import SimulationError
    problem = matrix["problems"][pname]
    solver, over = matrix["methods"][mname]
    n = matrix["resolution"][pname]
    try:
        if solver == "sph":
            _, method = scenes.method_for(pname, dict(over, n=n))
            sol, _ = particles.run_sph(problem, method, backend=backend)
        else:
            sol = mesh.run_reference(problem, solver, n)
        finite = all(np.all(np.isfinite(sol[q].values)) for q in FIELDS)
        if not finite:
            raise FloatingPointError("non-finite values in the output")
    except (SimulationError, FloatingPointError) as err:
        return make_solution(np.zeros(0), {q: np.zeros(0) for q in FIELDS}, t=math.nan, solver=solver,
                             method=over, wall_s=math.nan, steps=0, status="failed", message=str(err))
    errs = norms.errors(sol, problem)
    lo, hi = problem.window
    x, _ = problem.profile(sol, cut=False)  # the distance from the centre for a radial problem
    inside = (x >= lo) & (x <= hi)
    exact = problem.exact_at(positions(sol)[:, inside], sol.attrs["t"])["rho"]
    scale = float(np.sum(exact * volumes(sol)[inside]) / np.sum(volumes(sol)[inside]))
    rel = errs["L1"]["rho"] / scale
    status = "ok" if rel <= matrix["bound"][pname] else "large-error"
    sol.attrs.update(status=status, message="", L1_rho=errs["L1"]["rho"], rel_L1_rho=rel,
                     **extra_metrics(sol, problem))
    return sol


METRICS = ("L1_rho", "rel_L1_rho", "wall_s", "steps", "p_uniformity", "noh_plateau_rho")


def run(matrix, out, backend="auto"):
    """Run every cell not yet in the store; return (dataset, path)."""
    from studies.run.runner import Progress
    out = Path(out)
    store = out / "cases"
    store.mkdir(parents=True, exist_ok=True)
    code = code_version()
    pnames, mnames = list(matrix["problems"]), list(matrix["methods"])
    progress = Progress(len(pnames) * len(mnames))
    shape = (len(pnames), len(mnames))
    metrics = {m: np.full(shape, np.nan) for m in METRICS}
    status = np.full(shape, "", dtype=object)
    message = np.full(shape, "", dtype=object)
    for i, pname in enumerate(pnames):
        for j, mname in enumerate(mnames):
            _, over = matrix["methods"][mname]
            if (pname, mname) in matrix["skip"]:
                status[i, j], message[i, j] = "skipped", matrix["skip"][(pname, mname)]
                progress.step(f"{pname} / {mname}: skipped ({message[i, j]})", skipped=True)
                continue
            path = store / f"{_key(matrix['problems'][pname], mname, over, matrix['resolution'][pname], code, backend)}.nc"
            if path.exists():
                progress.step(f"{pname} / {mname}: already in the store", skipped=True)
            else:
                progress.running(f"{pname} / {mname}")
                sol = run_case(matrix, pname, mname, backend)
                write_netcdf(sol, path)
                progress.step(f"{pname} / {mname}: {sol.attrs['status']}")
            with xr.open_dataset(path, engine="h5netcdf") as sol:
                attrs = dict(sol.attrs)
            for m in METRICS:
                if m in attrs:
                    metrics[m][i, j] = float(attrs[m])
            status[i, j], message[i, j] = attrs["status"], attrs["message"]
    data = {m: (("problem", "method"), v) for m, v in metrics.items()}
    data["status"] = (("problem", "method"), status.astype(str))
    data["message"] = (("problem", "method"), message.astype(str))
    data["bound"] = ("problem", np.array([matrix["bound"][p] for p in pnames]))
    data["resolution"] = ("problem", np.array([matrix["resolution"][p] for p in pnames]))
    data["plateau_exact"] = ("problem", np.array([plateau_exact(matrix["problems"][p]) for p in pnames]))
    ds = xr.Dataset(data, coords={"problem": pnames, "method": mnames},
                    attrs={"matrix": matrix["name"], "description": matrix["description"],
                           "code_version": code, "backend": backend,
                           "terms": json.dumps({m: v[1].get("terms", v[0]) for m, v in matrix["methods"].items()}),
                           "bound_meaning": "L1(rho) over the window / mean exact rho there"})
    return ds, write_netcdf(ds, out / f"{matrix['name']}.nc")


def table(ds):
    """The matrix as text: one row per problem, relative L1(rho) or the failure."""
    methods = [str(m) for m in ds.method.values]
    width = max(12, *(len(m) for m in methods))
    lines = [f"{'problem':20s} " + " ".join(f"{m:>{width}s}" for m in methods)]
    marks = {"ok": "", "large-error": "!"}
    for i, p in enumerate(ds.problem.values):
        cells = []
        for j in range(len(methods)):
            st = str(ds.status.values[i, j])
            if st in ("failed", "skipped"):
                cells.append(st.upper())
            else:
                cells.append(f"{ds.rel_L1_rho.values[i, j]:.2e}{marks[st]}")
        lines.append(f"{str(p):20s} " + " ".join(f"{c:>{width}s}" for c in cells))
    lines.append("relative L1(rho); '!' above the problem's bound; FAILED: stopped with a named error; "
                 "SKIPPED: not run, for the reason given")
    for metric, label in (("p_uniformity", "max |p/p0 - 1|"), ("noh_plateau_rho", "plateau rho")):
        for i, p in enumerate(ds.problem.values):
            row = ds[metric].values[i]
            if np.isfinite(row).any():
                cells = " ".join(f"{v:>{width}.2e}" if np.isfinite(v) else f"{'-':>{width}s}" for v in row)
                exact = f", exact {float(ds.plateau_exact.values[i]):g}" if metric == "noh_plateau_rho" else ""
                lines.append(f"{label:20s} {cells}  ({p}{exact})")
    for i, p in enumerate(ds.problem.values):
        for j, m in enumerate(methods):
            if str(ds.status.values[i, j]) in ("failed", "skipped"):
                lines.append(f"  {p} / {m}: {ds.message.values[i, j]}")
    return "\n".join(lines)


def _short(message):
    if "time step collapsed" in message:
        return "dt collapsed"
    if "non-finite or non-positive" in message:
        field = message.split("non-positive ")[1].split(" ")[0]
        return f"bad {field}"
    return "failed"


def plot(ds, path):
    """The grid: green within the bound, amber above it, red failed, each cell
    labelled with its relative L1(rho) or the failure's short name."""
    plt = plots.pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    colours = ["#7fc97f", "#fdc086", "#f0027f", "#d9d9d9"]
    code = np.vectorize(STATUSES.index)(ds.status.values)
    np_, nm = code.shape
    fig, ax = plt.subplots(figsize=(max(1.25 * nm + 2.5, 9.0), 0.55 * np_ + 2.6))
    ax.imshow(code, cmap=ListedColormap(colours), vmin=0, vmax=3, aspect="auto")
    for i in range(np_):
        for j in range(nm):
            text = {2: _short(str(ds.message.values[i, j])), 3: "not run"}.get(
                code[i, j], f"{ds.rel_L1_rho.values[i, j]:.1e}")
            ax.text(j, i, text, ha="center", va="center", fontsize=8)
    ax.set_xticks(range(nm), [str(m) for m in ds.method.values], rotation=30, ha="right")
    ax.set_yticks(range(np_), [f"{p} ({int(r)}; {b:g})" for p, r, b in
                               zip(ds.problem.values, ds.resolution.values, ds.bound.values)])
    ax.set_title("Stability matrix: relative L1(rho) over the window; rows: problem (resolution; bound)",
                 fontsize=9)
    keys = ["within the bound", "above the bound", "stopped with a named failure", "not run"]
    # below the rotated method names, which take some 1.6 inches whatever the rows' count
    below = -1.6 / (0.55 * np_)
    ax.legend([Patch(facecolor=c) for c in colours], keys, loc="upper center", bbox_to_anchor=(0.5, below),
              ncol=4, fontsize=8, frameon=False,
              title="cell: L1(rho) / mean exact rho in the window, or why the run stopped: 'bad rho', 'bad e'\n"
                    "a non-finite or non-positive density or energy, 'dt collapsed' a vanishing time step",
              title_fontsize=7)
    return plots.save(fig, path, dpi=110)
