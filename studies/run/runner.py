"""Run a study: every canonical case once, each result stored as it finishes (so an
interrupted study resumes), then one dataset over the sweep axes.

The store is `OUT/cases/<key>.nc`, one small netCDF per case (its final profile and
its metrics as attrs), written atomically; the key hashes problem, method and code
version, so changed code or a changed method never reuses an old result."""
import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

from studies.run import mesh, particles, study as S
from studies.io import norms
from studies import scenes
from studies.io.describe import code_version
from studies.io.solution import FIELDS, make_solution, sample, volumes, write_netcdf

PROFILE_POINTS = 40000  # a 3D case's profile beyond this is a sample: 128^3 whole is 80 MB
SHORT_S = 1.0  # cases whose time loop is shorter than this are timed as a median of repeats


def run_case(study, case, backend="auto"):
    """One case: its Solution with the metrics in attrs (status ok), or an empty
    Solution with status failed and the message. Never raises for a solver failure."""
    from sph.engine import SimulationError

    solver, method = S.method_of(study, S.canonical(study, case), backend)
    problem = study.problem
    try:
        walls = []
        for _ in range(study.repeats):
            if solver == "sph":
                sol, _ = particles.run_sph(problem, {k: v for k, v in method.items() if k != "backend"},
                                           backend=method["backend"])
            else:
                sol = mesh.run_reference(problem, solver, method["cells"], flux=method.get("flux", "hllc"),
                                         limiter=method.get("limiter", "mc"), cfl=method.get("cfl", 0.9))
            walls.append(sol.attrs["wall_s"])
            if sol.attrs["wall_s"] >= SHORT_S:
                break
        sol.attrs["wall_s"] = statistics.median(walls)
        sol.attrs["wall_repeats"] = len(walls)
        _with_metrics(study, sol, solver)
    except (SimulationError, FloatingPointError) as err:
        sol = _failed(solver, method, err)
    return sol


def _with_metrics(study, sol, solver):
    errs = norms.errors(sol, study.problem, study.window)
    metrics = {f"{n}_{q}": errs[n][q] for n in study.norms for q in FIELDS}
    if solver != "sph":
        metrics.update(_mesh_drifts(sol, study.problem))
    sol.attrs.update(metrics, status="ok", message="")
    return sol


def _failed(solver, method, err):
    return make_solution(np.zeros(0), {q: np.zeros(0) for q in FIELDS}, t=math.nan, solver=solver,
                         method=method, wall_s=math.nan, steps=0, status="failed", message=str(err))


def run_batched(study, todo, store, progress):
    """The SPH cases of `todo` that can share a CUDA batch (sph.batch), run together and
    stored one by one; returns the keys it did. A batched case's wall_s is the batch's
    time loop over its size (one run, no repeats): attrs batch_size and batch_wall_s say so."""
    from sph import batch
    from sph.engine import SimulationError
    keys, built = [], []
    for key, case in todo.items():
        solver, method = S.method_of(study, case, "cuda")
        if solver == "sph":
            keys.append(key)
            built.append((case, method, scenes.build(study.problem, {k: v for k, v in method.items()
                                                                     if k != "backend"})))
    groups, _ = batch.groups([b[2] for b in built])
    done = []
    for group in (g for g in groups if len(g) > 1):
        progress.running(f"a batch of {len(group)} SPH cases on the GPU")
        results = batch.run_batch([built[k][2] for k in group])
        for k, result in zip(group, results):
            case, method, scene = built[k]
            if isinstance(result, SimulationError):
                sol = _failed("sph", method, result)
            else:
                sol = _with_metrics(study, particles.to_solution(result, study.problem, method, scene), "sph")
                sol.attrs.update(batch_size=result["batch_size"], batch_wall_s=result["batch_wall_s"],
                                 wall_repeats=1)
            write_netcdf(sol, store / f"{keys[k]}.nc")
            progress.step(f"{S.label(case)}: {sol.attrs['status']} (batched)")
            done.append(keys[k])
    return done


def _mesh_drifts(sol, problem):
    """Relative change of the cell totals of mass, momentum and energy."""
    x = sol["x"].values
    rho0, v0, p0 = problem.initial(x)
    vol = volumes(sol)

    def totals(rho, v, p):
        return rho.sum(), (rho * v).sum(), (p / (problem.gamma - 1.0) + 0.5 * rho * v * v).sum()

    before = np.array(totals(rho0, v0, p0)) * vol[0]
    after = np.array(totals(sol.rho.values, sol.v.values, sol.p.values)) * vol[0]
    scale = np.array([before[0], (rho0 * (np.abs(v0) + np.sqrt(problem.gamma * p0 / rho0))).sum() * vol[0],
                      before[2]])
    drift = (after - before) / scale
    return {"mass_drift": float(drift[0]), "momentum_drift": float(drift[1]), "energy_drift": float(drift[2])}


class Progress:
    """A text progress bar over cases on stderr, naming the current case, with the time
    so far and, once a case has been computed, the time left at the mean pace so far."""

    def __init__(self, total, stream=None):
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.stream = stream or sys.stderr  # the stream at the time, so that it can be redirected
        self.computed = 0

    def running(self, text):
        print(f"{'':26s} {self.done + 1}/{self.total} running  {text}", file=self.stream, flush=True)

    def step(self, text, skipped=False):
        self.done += 1
        width = 24
        fill = int(width * self.done / self.total)
        bar = "#" * fill + "." * (width - fill)
        elapsed = time.perf_counter() - self.start
        if skipped:
            state = "cached"
        else:
            self.computed += 1
            left = elapsed / self.computed * (self.total - self.done)
            state = f"{elapsed:6.1f} s, ETA {left:.0f} s"
        print(f"[{bar}] {self.done}/{self.total} {state}  {text}", file=self.stream, flush=True)


def _resolved(backend):
    from sph.engine import cuda_available
    return ("cuda" if cuda_available() else "cpu") if backend == "auto" else backend


def run(study, out, backend="auto", executor="local", scheduler=None, workers=None, batched=True):
    """Run every case not yet in the store; return (dataset, path). On the GPU, SPH cases
    that can share a batch run in one (unless batched is False)."""
    out = Path(out)
    store = out / "cases"
    store.mkdir(parents=True, exist_ok=True)
    code = code_version()
    todo, keys, stored = {}, {}, {}
    for case in S.cases(study):
        key = S.case_key(study, case, code, backend)
        keys[json.dumps(case, sort_keys=True)] = key
        (stored if (store / f"{key}.nc").exists() else todo).setdefault(key, S.canonical(study, case))
    progress = Progress(len(stored) + len(todo))
    for case in stored.values():
        progress.step(f"{S.label(case)}: in the store", skipped=True)
    if executor == "dask":
        from studies.run import dask_executor
        dask_executor.run(study, todo, store, backend, progress, scheduler=scheduler, workers=workers)
    else:
        if batched and _resolved(backend) == "cuda":
            for key in run_batched(study, todo, store, progress):
                del todo[key]
        for key, case in todo.items():
            progress.running(S.label(case))
            sol = run_case(study, case, backend)
            write_netcdf(sol, store / f"{key}.nc")
            progress.step(f"{S.label(case)}: {sol.attrs['status']}")
    ds = assemble(study, keys, store, backend)
    path = write_netcdf(ds, out / f"{study.name}.nc")
    return ds, path


def _metric_names(study):
    return [f"{n}_{q}" for n in study.norms for q in FIELDS] + [
        "wall_s", "steps", "mass_drift", "momentum_drift", "energy_drift"]


def assemble(study, keys, store, backend):
    """The study dataset from the stored cases: metrics over the sweep dims; profiles
    ragged along `point`, each case's slice given by profile_start and profile_count
    (at most PROFILE_POINTS a case, drawn at random with a fixed seed from the
    profile_total it had).
    Each computation is stored once, at its canonical point: the other points along an
    axis that does not apply to its solver (density for a mesh solver) have status n/a,
    no metrics and no profile."""
    dims = list(study.axes)
    shape = tuple(len(v) for v in study.axes.values())
    metrics = {m: np.full(shape, np.nan) for m in _metric_names(study)}
    status = np.empty(shape, dtype=object)
    message = np.empty(shape, dtype=object)
    start = np.zeros(shape, dtype=np.int64)
    count = np.zeros(shape, dtype=np.int64)
    total = np.zeros(shape, dtype=np.int64)
    chunks = {q: [] for q in ("x",) + FIELDS}
    offset = 0
    devices = set()
    for index in np.ndindex(*shape):
        case = {d: study.axes[d][i] for d, i in zip(dims, index)}
        canonical = S.canonical(study, case)
        if case != canonical:
            status[index] = "n/a"
            message[index] = f"{', '.join(d for d in dims if case[d] != canonical[d])} does not apply " \
                             f"to {case['solver']}: its result is at {S.label(canonical)}"
            start[index] = offset
            continue
        with xr.open_dataset(store / f"{keys[json.dumps(case, sort_keys=True)]}.nc", engine="h5netcdf") as sol:
            sol = sol.load()
        for m in metrics:
            if m in sol.attrs:
                metrics[m][index] = float(sol.attrs[m])
        status[index], message[index] = sol.attrs["status"], sol.attrs["message"]
        if "device" in sol.attrs:
            devices.add(sol.attrs["device"])
        coordinate, fields = study.problem.profile(sol)  # distances and radial v for a radial problem; a cut
        total[index] = coordinate.size
        pick = sample(coordinate.size, PROFILE_POINTS)
        if pick is not None:
            coordinate, fields = coordinate[pick], {q: a[pick] for q, a in fields.items()}
        start[index], count[index] = offset, coordinate.size
        offset += coordinate.size
        chunks["x"].append(coordinate)
        for q in FIELDS:
            chunks[q].append(fields[q])
    data = {m: (dims, v) for m, v in metrics.items()}
    data["status"] = (dims, status.astype(str))
    data["message"] = (dims, message.astype(str))
    data["profile_start"] = (dims, start)
    data["profile_count"] = (dims, count)
    data["profile_total"] = (dims, total)
    for q, parts in chunks.items():
        data[f"profile_{q}"] = ("point", np.concatenate(parts) if parts else np.zeros(0))
    coords = {d: np.array(v) for d, v in study.axes.items()}
    return xr.Dataset(data, coords=coords, attrs=_provenance(study, backend, devices))


def _provenance(study, backend, devices):
    from studies.io.describe import provenance
    return {"study": study.name, "study_file": study.source, "problem": study.problem.name,
            "window": list(study.window), "metric": study.metric, **provenance(), "backend": backend,
            "devices": "; ".join(sorted(devices)) or "cpu", "description": study.description}


def summary(ds):
    """The end-of-study table: one line per computation. An axis that does not apply to a
    row's solver (density for a mesh solver) shows "-"; the dataset's n/a points along it
    are not shown."""
    dims = [d for d in ds.status.dims]
    metric = ds.attrs.get("metric", "L1_rho")
    lines = [" ".join(f"{d:>11s}" for d in dims) + f" {'status':>7s} {metric.replace('_', ' '):>10s} {'wall s':>9s} "
             f"{'steps':>6s}"]
    first = {d: ds[d].values[0] for d in dims}
    for index in np.ndindex(*ds.status.shape):
        row = ds.isel({d: i for d, i in zip(dims, index)})
        if not S.computed({d: row[d].values for d in dims}, first):
            continue
        solver = str(row["solver"].values)  # every study sweeps solver (study.parse requires it)
        cells = tuple(str(row[d].values) if S.applies(d, solver) else "-" for d in dims)
        values = " ".join(f"{c:>11s}" for c in cells)
        l1 = float(row[metric]) if metric in ds else math.nan
        lines.append(f"{values} {str(row.status.values):>7s} {l1:10.3e} {float(row.wall_s):9.4f} "
                     f"{int(np.nan_to_num(row.steps.values)):6d}")
    return "\n".join(lines)
