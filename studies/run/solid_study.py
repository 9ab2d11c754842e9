"""The solid study: the elastic-plastic piston in 1D and in a laterally periodic 2D box at
several resolutions, each run's Solution kept in RUNS/<scene>-n<n>.nc (an interrupted
study resumes); then one table (solids.nc, summary.md) and the figures against the exact
solution."""
from pathlib import Path

import numpy as np
import xarray as xr

from studies import problems, scenes
from studies.io.atomic import replacing
from studies.io.errors import InputError
from studies.io.solution import write_netcdf
from studies.report import solid as report
from studies.run.resume import run_cases
from studies.run.solid import run_piston

# n across the 1 cm bar: the precursor's plateau between the waves is some 1.3 mm at
# t_end, 13 spacings at n = 100 and 420 at 3200
PLAN = {"piston-1d": (100, 200, 400, 800, 1600, 3200), "piston-2d": (200, 400, 800)}
METRICS = ("n_particles", "steps", "wall_s", "U1_error", "U2_error", "sigma1_error", "sigma2_error", "L1_sigma")


def run(out, plan=PLAN, backend="auto", stream=print):
    out = Path(out)
    runs = out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    todo = [((name, n), runs / f"{name}-n{n}.nc", f"{name} n = {n}") for name, ns in plan.items() for n in ns]

    def run_one(key):
        problem, method = scenes.method_for(key[0], {"n": key[1]})
        return run_piston(problem, method, backend=backend)[0]

    solutions = run_cases(todo, stream, run_one)
    table = summarize(solutions)
    write_netcdf(table, out / "solids.nc")
    with replacing(out / "summary.md") as tmp:
        Path(tmp).write_text(markdown(table))
    figures(solutions, table, out)
    return table


def summarize(solutions):
    rows = []
    for (name, n), sol in solutions.items():
        e = report.piston_measures(sol, problems.load(name))
        rows.append(((name, n), dict(e, n_particles=sol.attrs["n_fluid"], steps=sol.attrs["steps"],
                                     wall_s=sol.attrs["wall_s"])))
    data = {m: ("case", np.array([r[m] for _, r in rows], float)) for m in METRICS}
    return xr.Dataset(data, coords={"case": [f"{name} n={n}" for (name, n), _ in rows],
                                    "scene": ("case", [k[0] for k, _ in rows]), "n": ("case", [k[1] for k, _ in rows])},
                      attrs={"solver": "sph", "study": "solids",
                             "targets": f"wave speeds within {report.SPEED_TARGET:.0%}, plateau stresses within "
                                        f"{report.PLATEAU_TARGET:.0%} (issue 37)"})


def markdown(table):
    lines = ["| case | particles | steps | time loop (s) | precursor speed | plastic wave speed | HEL stress | "
             "plateau stress | L1(sigma) / abs(sigma_2) |", "|---|---|---|---|---|---|---|---|---|"]
    for k, case in enumerate(table["case"].values):
        r = {m: float(table[m].values[k]) for m in METRICS}
        lines.append(f"| {case} | {r['n_particles']:.0f} | {r['steps']:.0f} | {r['wall_s']:.2f} | "
                     f"{r['U1_error']:+.2%} | {r['U2_error']:+.2%} | {r['sigma1_error']:+.2%} | "
                     f"{r['sigma2_error']:+.3%} | {r['L1_sigma']:.2e} |")
    return "\n".join(lines) + "\n"


def figures(solutions, table, out):
    for name in sorted({k[0] for k in solutions}):
        chosen = {f"n = {n}": sol for (s, n), sol in sorted(solutions.items()) if s == name}
        report.piston_figure(chosen, problems.load(name), out / f"{name}.png")
    report.convergence_figure(table, out / "piston-convergence.png")


def parse_plan(ns):
    """--n for every scene: a list of counts, or None for the plan's own."""
    if ns is None:
        return PLAN
    if any(n < 2 for n in ns):
        raise InputError(f"--n = {ns}: every count must be >= 2")
    return {name: tuple(ns) for name in PLAN}
