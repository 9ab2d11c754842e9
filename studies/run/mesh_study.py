"""`sph-verify meshes --out DIR`: the 2D/3D mesh on the issue's problems. Each case (a
problem at a cell count) runs once and keeps a record in DIR/runs/ (its scalars, a
mapped problem's density on at most MAP_CELLS^2 cells, in float32, a blast's shell profile, a shear
flow's mode amplitude against time), so that an interrupted study resumes and a 2048^2
run leaves kilobytes, not its cells. From the records: DIR/meshes.nc, summary.md and
the figures (studies.report.mesh_figures)."""
from pathlib import Path
import time

import numpy as np
import xarray as xr

from studies import problems
from studies.io import norms
from studies.io.errors import InputError
from studies.io.image_data import field_grid
from studies.io.solution import write_netcdf
from studies.run import mesh

MAP_CELLS = 512  # the stored density map's cells along an axis at most (block means)
MAPPED = ("riemann-2d", "kelvin-helmholtz")  # the kinds whose density the figures map
PLANS = {
    # the 2-core CPU: minutes
    "cpu": {"isentropic-vortex": (32, 64, 128, 256), "sedov-2d": (128, 256), "sedov-3d": (64,),
            "riemann-2d-3": (400,), "riemann-2d-6": (400,), "kelvin-helmholtz": (128, 256)},
    # a card: the sizes
    "card": {"isentropic-vortex": (32, 64, 128, 256, 512), "sedov-2d": (256, 512, 1024),
             "sedov-3d": (64, 128, 256), "riemann-2d-3": (1024,), "riemann-2d-6": (1024,),
             "kelvin-helmholtz": (256, 512, 1024, 2048, 4096)},
}


def record(sol, problem, backend):
    """A case's record: what the summary and the figures read of its Solution."""
    attrs = {"problem": problem.name, "cells": int(round(sol.sizes["x"] ** (1.0 / problem.dim))),
             "steps": int(sol.attrs["steps"]), "wall_s": float(sol.attrs["wall_s"]), "backend": backend,
             "t": float(sol.attrs["t"]), "dim": problem.dim}
    data = {}
    if problem.kind in MAPPED:
        data["rho_map"] = (("map_y", "map_x"), field_grid(sol, "rho", MAP_CELLS).astype(np.float32))
    if problem.has_exact:
        attrs["l1_rho"] = norms.errors(sol, problem)["L1"]["rho"]
    if problem.kind == "sedov":
        f = norms.fronts(sol, problem)
        attrs.update(front=f["front"], peak_rho=f["peak"], front_fit=f["fitted"], front_spread_cells=f["spread"],
                     exact_front=norms.exact_front(problem, sol.attrs["t"]))
        data["shell_rho"] = ("shell_r", f["means"])
        coords = {"shell_r": f["centres"]}
    else:
        coords = {}
    if "mode_amplitude" in sol:
        data["mode_amplitude"] = ("series_t", sol["mode_amplitude"].values)
        coords["series_t"] = sol["series_t"].values
    return xr.Dataset(data, coords=coords, attrs=attrs)


def run(out, plan, backend="cpu", stream=print):
    """Run (or keep) every case of `plan` ({problem: cell counts}); returns the records."""
    for name, cells in plan.items():
        if any(isinstance(n, bool) or not isinstance(n, int) or n < 2 for n in cells):
            raise InputError(f"cells = {list(cells)}: every count must be an integer >= 2")
        problems.load(name)
    runs = Path(out) / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    todo = [(name, n) for name, cells in plan.items() for n in cells]
    records = {}
    for k, (name, n) in enumerate(todo, start=1):
        path = runs / f"{name}-{n}.nc"
        label = f"[{k}/{len(todo)}] {name} at {n} cells"
        if path.exists():
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                records[name, n] = ds.load()
            stream(f"{label}: kept from {path}")
            continue
        start = time.perf_counter()
        problem = problems.load(name)
        rec = record(mesh.run_reference(problem, "muscl", n, backend=backend), problem, backend)
        if backend == "cuda":
            from sph.cuda import device_label
            rec.attrs["device"] = device_label()
        write_netcdf(rec, path)
        records[name, n] = rec
        stream(f"{label}: {rec.attrs['steps']} steps, {time.perf_counter() - start:.0f} s")
    return records


def amplitude_spread(records, until, name="kelvin-helmholtz"):
    """The largest relative difference of each run's mode amplitude from the finest
    run's over t <= until, by cell count (the finest's own left out)."""
    runs = sorted((n, rec) for (p, n), rec in records.items() if p == name)
    if len(runs) < 2:
        return {}
    finest = runs[-1][1]
    phase = finest["series_t"].values <= until + 1e-9
    ref = finest["mode_amplitude"].values[phase]
    return {n: float(np.max(np.abs(rec["mode_amplitude"].values[phase] / ref - 1.0))) for n, rec in runs[:-1]}


def table(records):
    """The cases' scalars as one dataset (dim `case`)."""
    keys = sorted(records)
    def column(attr):
        return np.array([float(records[k].attrs.get(attr, np.nan)) for k in keys])
    front = column("front") / column("exact_front") - 1.0
    fitted = column("front_fit") / column("exact_front") - 1.0
    data = {"cells": ("case", np.array([n for _, n in keys])), "steps": ("case", column("steps")),
            "wall_s": ("case", column("wall_s")), "l1_rho": ("case", column("l1_rho")),
            "front_error": ("case", front), "front_fit_error": ("case", fitted),
            "backend": ("case", np.array([records[k].attrs["backend"] for k in keys]))}
    return xr.Dataset(data, coords={"case": [f"{p}-{n}" for p, n in keys],
                                    "problem": ("case", [p for p, _ in keys])})


def markdown(records):
    """summary.md: a table a problem."""
    def where(rec):
        return rec.attrs.get("device", "card") if rec.attrs["backend"] == "cuda" else "CPU"
    lines = ["# The 2D/3D mesh: split MUSCL-Hancock (MC limiter, HLLC, CFL 0.9)", ""]
    vortex = sorted((n, r) for (p, n), r in records.items() if p == "isentropic-vortex")
    if vortex:
        lines += ["## Isentropic vortex (once across the box, t = 10): L1(rho) and its order", "",
                  "| cells | L1(rho) | order | steps | time loop | where |", "|---|---|---|---|---|---|"]
        for k, (n, r) in enumerate(vortex):
            order = "" if k == 0 else f"{np.log(vortex[k - 1][1].attrs['l1_rho'] / r.attrs['l1_rho']) / np.log(n / vortex[k - 1][0]):.2f}"
            lines.append(f"| {n}^2 | {r.attrs['l1_rho']:.3e} | {order} | {r.attrs['steps']} | {r.attrs['wall_s']:.2f} s | {where(r)} |")
        lines.append("")
    sedov = sorted((p, n, r) for (p, n), r in records.items() if p.startswith("sedov"))
    if sedov:
        lines += ["## Sedov blast: the front against the similarity solution", "",
                  "The half-height of the shell-mean density, and the front of the similarity profile, "
                  "smoothed by a Gaussian, fitted to the shells (with the Gaussian's spread in cells; "
                  "docs/results.md says why both).", "",
                  "| problem | cells | half-height front | error | fitted front | error | spread | exact | peak rho | time loop | where |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for p, n, r in sedov:
            a = r.attrs
            lines.append(f"| {p} | {n}^{a['dim']} | {a['front']:.4f} | {100 * (a['front'] / a['exact_front'] - 1):+.2f}% | "
                         f"{a['front_fit']:.4f} | {100 * (a['front_fit'] / a['exact_front'] - 1):+.2f}% | "
                         f"{a['front_spread_cells']:.2f} | "
                         f"{a['exact_front']:.4f} | {a['peak_rho']:.3f} | {a['wall_s']:.2f} s | {where(r)} |")
        lines.append("")
    quads = sorted((p, n, r) for (p, n), r in records.items() if p.startswith("riemann-2d"))
    if quads:
        lines += ["## 2D Riemann problems (density maps in the figures; no exact solution)", "",
                  "| problem | cells | steps | time loop | where |", "|---|---|---|---|---|"]
        lines += [f"| {p} | {n}^2 | {r.attrs['steps']} | {r.attrs['wall_s']:.2f} s | {where(r)} |" for p, n, r in quads]
        lines.append("")
    kh = sorted((n, r) for (p, n), r in records.items() if p == "kelvin-helmholtz")
    if kh:
        spread_1, spread_end = amplitude_spread(records, 1.0), amplitude_spread(records, kh[-1][1].attrs["t"])
        lines += ["## Kelvin-Helmholtz (McNally, Lyra & Passy 2012): the seeded mode's amplitude M", "",
                  f"Largest relative difference of M(t) from the finest run ({kh[-1][0]}^2) over t <= 1 "
                  "and over the whole run.", "",
                  "| cells | M(0.5) | M(1) | M(1.5) | vs finest, t <= 1 | vs finest, t <= 1.5 | steps | time loop | where |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for n, r in kh:
            t, m = r["series_t"].values, r["mode_amplitude"].values
            at = {q: f"{m[np.argmin(np.abs(t - q))]:.4e}" for q in (0.5, 1.0, 1.5)}
            s1 = f"{100 * spread_1[n]:.2f}%" if n in spread_1 else "(finest)"
            s2 = f"{100 * spread_end[n]:.2f}%" if n in spread_end else "(finest)"
            lines.append(f"| {n}^2 | {at[0.5]} | {at[1.0]} | {at[1.5]} | {s1} | {s2} | {r.attrs['steps']} | "
                         f"{r.attrs['wall_s']:.2f} s | {where(r)} |")
        lines.append("")
    return "\n".join(lines)


def report(out, records, sph=None):
    """meshes.nc, summary.md and the figures in `out` (with `sph`, an SPH study dataset
    of one of the problems, its cost against error beside the mesh's); returns their paths."""
    from studies.io.atomic import replacing
    from studies.report import mesh_figures
    out = Path(out)
    paths = [write_netcdf(table(records), out / "meshes.nc")]
    with replacing(out / "summary.md") as tmp:
        Path(tmp).write_text(markdown(records) + (cost_markdown(records, sph) if sph is not None else ""))
    paths.append(out / "summary.md")
    return paths + mesh_figures.write_all(records, out, sph)


def cost_markdown(records, sph):
    """The SPH study's cases and the mesh's runs of its problem: L1(rho) and time loop."""
    name = sph.attrs["problem"]
    device = sph.attrs.get("devices", sph.attrs.get("backend", ""))
    lines = [f"## {name}: error against cost, SPH beside the mesh", "",
             "Each on the device it ran on (the SPH study's dataset names its own); the time loop alone.", "",
             "| solver | resolution | L1(rho) | time loop | where |", "|---|---|---|---|---|"]
    for n, rec in sorted((n, r) for (p, n), r in records.items() if p == name):
        where = rec.attrs.get("device", "card") if rec.attrs["backend"] == "cuda" else "CPU"
        lines.append(f"| MUSCL-Hancock | {n}^{rec.attrs['dim']} | {rec.attrs['l1_rho']:.4f} | "
                     f"{rec.attrs['wall_s']:.3f} s | {where} |")
    for density in sph["density"].values:
        for n in sph["resolution"].values:
            cut = sph.sel(solver="sph", density=density, resolution=n)
            lines.append(f"| SPH, {density} density | {n}^3 | {float(cut['L1_rho']):.4f} | "
                         f"{float(cut['wall_s']):.2f} s | {device} |")
    return "\n".join(lines + [""])
