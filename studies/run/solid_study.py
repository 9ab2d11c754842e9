"""The solid study: the elastic-plastic piston in 1D and in a laterally periodic 2D box,
Gray's oscillating plate and colliding rings, and the copper Taylor bar in 3D, at several
resolutions, each run's Solution kept in
RUNS/<scene>-n<n>.nc (an interrupted study resumes, a run cut off from its last
checkpoint, RUNS/<scene>-n<n>.keep); then one table (solids.nc,
summary.md) and the figures against the exact solution and the plate's periods."""
from pathlib import Path

import numpy as np
import xarray as xr

from studies import problems, scenes
from studies.io.atomic import replacing
from studies.io.solution import write_netcdf
from studies.report import solid as report
from studies.run.resume import KEEP_EVERY, run_cases
from studies.run.solid import run_piston, run_plate, run_rings, run_taylor

# n across the 1 cm bar: the precursor's plateau between the waves is some 1.3 mm at
# t_end, 13 spacings at n = 100 and 420 at 3200; the plate's n across its thickness, 6 to
# 12 (some 450 to 2800 particles; 12 takes some 7 minutes on two cores), and by
# total-Lagrangian SPH 6 to 20 (360 to 4,000 particles, 20 some 8 minutes), with the
# quadratic fit 6 to 16; the rings' n
# across a ring's width, with Monaghan's artificial stress and without it; the Taylor
# bar's n across its diameter (1,404 to 11,024 particles, 10 s to some 3 minutes on two
# cores)
PLAN = {"piston-1d": (100, 200, 400, 800, 1600, 3200), "piston-2d": (200, 400, 800), "plate-2d": (6, 8, 10, 12),
        "plate-2d-tl": (6, 8, 10, 12, 16, 20), "plate-2d-tl-quadratic": (6, 8, 10, 12, 16),
        "rings-2d": (10, 14), "rings-2d-plain": (10,), "taylor-bar-3d": (8, 12, 16)}
PISTON = ("U1_error", "U2_error", "sigma1_error", "sigma2_error", "L1_sigma")
PLATE = ("period", "period_ratio", "decay")
RINGS = ("rebound", "fragments", "whole", "energy_change")
TAYLOR = ("length_ratio", "foot_ratio", "length_error", "foot_error", "kinetic_left")
METRICS = ("n_particles", "steps", "wall_s") + PISTON + PLATE + RINGS + TAYLOR
MEASURES = {"piston": PISTON, "plate": PLATE, "rings": RINGS, "taylor": TAYLOR}
RUNNERS = {"plate": run_plate, "rings": run_rings, "piston": run_piston, "taylor": run_taylor}
# the Taylor bar at every measured shot's speed (Wilkins & Guinan's six, Johnson & Cook's
# other two; 146 m/s is the scene's own), at SPEED_N across; its errors are taken against
# the shot of its speed, Johnson & Cook's where both measured one
SPEEDS = {"taylor-bar-3d": (89.0, 123.0, 130.0, 153.0, 183.0, 190.0, 204.0, 210.0)}
SPEED_N = 12
# the plate scenes whose periods are fitted against n, and the prefix of each fit's attrs
PLATE_FITS = {"plate-2d": "plate", "plate-2d-tl": "plate_tl", "plate-2d-tl-quadratic": "plate_tlq"}


def run(out, plan=PLAN, backend="auto", stream=print, keep_every=KEEP_EVERY):
    out = Path(out)
    runs = out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    todo = [((name, n, None), runs / f"{name}-n{n}.nc", f"{name} n = {n}") for name, ns in plan.items() for n in ns]
    todo += [((name, SPEED_N, v), runs / f"{name}-n{SPEED_N}-v{v:g}.nc", f"{name} n = {SPEED_N} at {v:g} m/s")
             for name, speeds in SPEEDS.items() if name in plan for v in speeds]

    def run_one(key, pace, keep):
        name, n, v = key
        problem, method = scenes.method_for(name, {"n": n} if v is None else {"n": n, "v": v})
        return RUNNERS[problem.kind](problem, method, backend=backend, pace=pace, keep=keep)[0]

    solutions = run_cases(todo, stream, run_one, keep_every)
    table = summarize(solutions)
    write_netcdf(table, out / "solids.nc")
    with replacing(out / "summary.md") as tmp:
        Path(tmp).write_text(markdown(table))
    figures(solutions, table, out)
    return table


def summarize(solutions):
    rows = []
    for (name, n, v), sol in solutions.items():
        row = dict.fromkeys(METRICS, np.nan)
        problem = scenes.method_for(name, None if v is None else {"v": v})[0]
        e = {"plate": lambda: report.plate_measures(sol), "rings": lambda: report.rings_measures(sol),
             "piston": lambda: report.piston_measures(sol, problem),
             "taylor": lambda: _taylor_row(sol, problem)}[problem.kind]()
        row.update({k: e[k] for k in MEASURES[problem.kind]})
        row.update(n_particles=sol.attrs["n_fluid"], steps=sol.attrs["steps"], wall_s=sol.attrs["wall_s"])
        row["speed"] = problem.bar["speed"] if problem.kind == "taylor" else np.nan
        row["shot"] = e.get("shot", "")
        rows.append(((name, n, v), row))
    data = {m: ("case", np.array([r[m] for _, r in rows], float)) for m in METRICS + ("speed",)}
    table = xr.Dataset(data, coords={"case": [f"{name} n={n}" + ("" if v is None else f" v={v:g}")
                                              for (name, n, v), _ in rows],
                                     "scene": ("case", [k[0] for k, _ in rows]),
                                     "n": ("case", [k[1] for k, _ in rows]),
                                     "shot": ("case", np.array([r["shot"] for _, r in rows], dtype=object))},
                       attrs={"solver": "sph", "study": "solids",
                              "targets": f"piston: wave speeds within {report.SPEED_TARGET:.0%}, plateau stresses "
                                         f"within {report.PLATEAU_TARGET:.0%}; plate: period within "
                                         f"{report.PERIOD_TARGET:.0%} of the thin-plate one; Taylor bar: Lf / L0 "
                                         f"within {report.TAYLOR_LENGTH_TARGET:.0%}, the foot within "
                                         f"{report.TAYLOR_FOOT_TARGET:.0%} of the shot's (issue 37)"})
    for name, prefix in PLATE_FITS.items():
        plate = table.where(table["scene"] == name, drop=True)
        if plate.sizes["case"] >= 3:
            fit = report.period_limit(plate["n"].values, plate["period"].values, problems.load("plate-2d"))
            table.attrs.update({f"{prefix}_{k}": v for k, v in fit.items()})
    return table


def _taylor_row(sol, problem):
    e = report.taylor_measures(sol, problem)
    shots = sorted(e["shots"], key=lambda s: s["dataset"] != "Johnson_Cook_1983")
    shot = shots[0] if shots else {"length_error": np.nan, "foot_error": np.nan, "dataset": ""}
    return dict(e, length_error=shot["length_error"], foot_error=shot["foot_error"], shot=shot["dataset"])


def markdown(table):
    pistons, plate, rings, taylor = [], [], [], []
    for k, case in enumerate(table["case"].values):
        r = {m: float(table[m].values[k]) for m in METRICS}
        head = f"| {case} | {r['n_particles']:.0f} | {r['steps']:.0f} | {r['wall_s']:.2f} | "
        if np.isfinite(r["period"]):
            plate.append(head + f"{r['period']:.4f} | {r['period_ratio']:.3f} | {r['decay']:.3f} |")
        elif np.isfinite(r["rebound"]):
            rings.append(head + f"{r['rebound']:+.3f} | {r['fragments']:.0f} | {r['whole']:.4f} | "
                         f"{r['energy_change']:+.1%} |")
        elif np.isfinite(r["length_ratio"]):
            shot = str(table["shot"].values[k]).replace("_", " ")
            foot = f"{r['foot_error']:+.1%}" if np.isfinite(r["foot_error"]) else "-"
            taylor.append(head + f"{table['speed'].values[k]:g} | {r['length_ratio']:.3f} | {shot} | "
                          f"{r['length_error']:+.1%} | {r['foot_ratio']:.3f} | {foot} | {r['kinetic_left']:.1e} |")
        elif np.isfinite(r["U1_error"]):
            pistons.append(head + f"{r['U1_error']:+.2%} | {r['U2_error']:+.2%} | {r['sigma1_error']:+.2%} | "
                           f"{r['sigma2_error']:+.3%} | {r['L1_sigma']:.2e} |")
    lines = []
    if pistons:
        lines += ["| case | particles | steps | time loop (s) | precursor speed | plastic wave speed | HEL stress | "
                  "plateau stress | L1(sigma) / abs(sigma_2) |", "|---|---|---|---|---|---|---|---|---|"] + pistons
    if plate:
        lines += ["", "| case | particles | steps | time loop (s) | period (s) | over thin-plate | "
                  "last swing over first |", "|---|---|---|---|---|---|---|"] + plate
        a = table.attrs
        for name, prefix in PLATE_FITS.items():
            if f"{prefix}_limit" in a:
                fit = {k: a[f"{prefix}_{k}"] for k in ("n", "limit", "limit_ratio", "thin", "timoshenko", "order")}
                lines += ["", f"{name} period fitted as T_inf + c n^-p over n = {fit['n']}: T_inf = "
                          f"{fit['limit']:.4f} s ({fit['limit_ratio']:.3f} of the thin-plate {fit['thin']:.4f} s, "
                          f"{fit['limit'] / fit['timoshenko']:.3f} of Timoshenko's {fit['timoshenko']:.4f} s), "
                          f"order p = {fit['order']:.2f}."]
    if rings:
        lines += ["", "| case | particles | steps | time loop (s) | left ring's u at the end / at the start | "
                  "pieces | least share of a ring in its largest piece | total energy change |",
                  "|---|---|---|---|---|---|---|---|"] + rings
    if taylor:
        lines += ["", "| case | particles | steps | time loop (s) | speed (m/s) | Lf / L0 | shot | length from "
                  "the shot's | Dfoot / D0 | foot from the shot's | kinetic energy left |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"] + taylor
    return "\n".join(lines).lstrip("\n") + "\n"


def figures(solutions, table, out):
    ring_runs = {}
    for name in sorted({k[0] for k in solutions}):
        chosen = {f"n = {n}": sol for (s, n, v), sol in sorted(solutions.items(), key=lambda kv: kv[0][:2])
                  if s == name and v is None}
        problem = problems.load(scenes.method_for(name)[0].name)
        if problem.kind == "rings":
            ring_runs.update({f"{name}, {label}": sol for label, sol in chosen.items()})
        elif problem.kind == "taylor":
            report.taylor_figure(chosen, problem, out / f"{name}.png")
        elif problem.kind == "plate":
            refs = [("Timoshenko", report.timoshenko(problem))]
            limit = f"{PLATE_FITS.get(name, '')}_limit"
            if limit in table.attrs:
                refs.append(("SPH, fitted n -> inf", table.attrs[limit]))
            report.plate_figure(chosen, problem, out / f"{name}.png", refs, scene=name)
        else:
            report.piston_figure(chosen, problem, out / f"{name}.png")
    if ring_runs:
        report.rings_figure(ring_runs, problems.load("rings-2d"), out / "rings-2d.png")
    bars = table.where(np.isfinite(table["speed"]) & (table["n"] == SPEED_N), drop=True)
    if bars.sizes["case"] >= 2:
        report.taylor_speed_figure(bars, out / "taylor-bar-speeds.png")
    pistons = table.where(table["scene"].str.startswith("piston"), drop=True)
    if pistons.sizes["case"]:
        report.convergence_figure(pistons, out / "piston-convergence.png")
