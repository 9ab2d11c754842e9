"""The liquid study: the hydrostatic tank and the 2D dam breaks at several resolutions
(and with summation density beside continuity density), each run's Solution kept in
RUNS/<scene>-n<n>-<density>.nc, so an interrupted study resumes where it stopped (a run
cut off resumes from its last checkpoint, RUNS/<scene>-n<n>-<density>.keep); then
one table (liquids.nc, summary.md) and the figures against the references."""
from pathlib import Path

import numpy as np
import xarray as xr

from studies import scenes
from studies.io.atomic import replacing
from studies.io.solution import write_netcdf
from studies.report import liquid as report
from studies.report import spheric
from studies.run.liquid import run_liquid
from studies.run.resume import KEEP_EVERY, run_cases

# the resolutions of the targets: the dam break's spacing H/40, H/80, H/160 is
# n = 20, 40, 80 across Koshizuka & Oka's column (half as wide as high) and 40, 80, 160
# across Buchner's (twice as wide as high); the tank's n = 20, 40, 80 is 20 to 80 across 1 m
PLAN = {"hydrostatic-2d": (20, 40, 80), "dam-break-2d": (20, 40, 80), "dam-break-2d-buchner": (40, 80, 160)}
# the 3D dam break on a box, run when asked for (--scenes): 9,000 to 70,000 particles on
# a CPU; a card's 1.1 million is n = 145
MORE = {"spheric-test2": (29, 38, 58)}
# continuity density with Molteni & Colagrossi's diffusion, with Antuono et al.'s
# renormalised form of it, and summation density (no diffusion)
DENSITIES = ("continuity", "renormalised", "summation")


def cases(plan, densities):
    """(scene, n, density) of the study: every resolution with the first density, the
    coarsest but one (the middle) with each other density too."""
    out = []
    for name, ns in plan.items():
        out += [(name, n, densities[0]) for n in ns]
        out += [(name, ns[len(ns) // 2], d) for d in densities[1:]]
    return out


def run(out, plan=PLAN, densities=DENSITIES, backend="auto", stream=print, keep_every=KEEP_EVERY):
    out = Path(out)
    runs = out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    todo = [((name, n, density), runs / f"{name}-n{n}-{density}.nc", f"{name} n = {n}, {density} density")
            for name, n, density in cases(plan, densities)]

    def run_one(key, pace, keep):
        name, n, density = key
        problem, method = scenes.method_for(name, {"n": n})
        if density == "renormalised":
            method = dict(method, terms=list(method["terms"]) + ["renormalised-diffusion"])
        elif density != "continuity":  # diffusion acts on continuity density alone
            method = dict(method, terms=[t for t in method["terms"] if t != "density-diffusion"])
        density_term = "continuity" if density == "renormalised" else density
        return run_liquid(problem, scenes.with_density(method, density_term), backend=backend, pace=pace,
                          keep=keep)[0]

    solutions = run_cases(todo, stream, run_one, keep_every)
    table = summarize(solutions)
    write_netcdf(table, out / "liquids.nc")
    with replacing(out / "summary.md") as tmp:
        Path(tmp).write_text(markdown(table))
    figures(solutions, out)
    return table


METRICS = ("n_particles", "steps", "wall_s", "mass_drift", "escaped", "p_max", "p_median", "p_noise",
           "drift_max", "drift_max_deep", "front_ko", "front_ko_mean", "front_mps", "front_mm_mean",
           "peak_T", "peak_p", "peak_T_error", "peak_p_error", "settled_error", "h2_rms", "h4_rms", "in_obstacle")


def summarize(solutions):
    """One row a run: cost and the errors its problem has (NaN where it has none)."""
    rows = []
    for (name, n, density), sol in solutions.items():
        row = dict.fromkeys(METRICS, np.nan)
        row.update(n_particles=sol.attrs["n_fluid"], steps=sol.attrs["steps"], wall_s=sol.attrs["wall_s"],
                   mass_drift=sol.attrs["mass_drift"], escaped=sol.attrs["escaped"])
        if name.startswith("hydrostatic"):
            e = report.hydrostatic(sol)
            row.update(p_max=e["p_max"], p_median=e["p_median"], p_noise=e["p_noise"], drift_max=e["drift_max"],
                       drift_max_deep=e["drift_max_deep"])
        elif name in spheric.SCENES:
            e = spheric.impact_peak(sol, "P1")
            row.update(peak_T=e["run"][0], peak_p=e["run"][1], peak_T_error=e["time_error"],
                       peak_p_error=e["value_error"], h2_rms=spheric.gauge_error(sol, "H2"),
                       h4_rms=spheric.gauge_error(sol, "H4"), in_obstacle=sol.attrs["in_obstacle"])
        elif "p_P1" in sol:
            e = report.peak_errors(sol, "P1")
            row.update(peak_T=e["run"][0], peak_p=e["run"][1], peak_T_error=e["time_error"],
                       peak_p_error=e["value_error"],
                       settled_error=max((rel for _, _, rel in report.settled_errors(sol).values()), default=np.nan))
        else:
            errors = report.front_errors(sol)
            ko = errors["Koshizuka & Oka 1996"]
            mm = [errors[k][1] for k in errors if k.startswith("Martin")]
            row.update(front_ko=ko[0], front_ko_mean=ko[1], front_mm_mean=float(np.mean(mm)),
                       front_mps=report.front_mps_error(sol))
        rows.append(((name, n, density), row))
    index = [f"{name} n={n} {density}" for (name, n, density), _ in rows]
    data = {m: ("case", np.array([r[m] for _, r in rows], float)) for m in METRICS}
    return xr.Dataset(data, coords={"case": index,
                                    "scene": ("case", [k[0] for k, _ in rows]),
                                    "n": ("case", [k[1] for k, _ in rows]),
                                    "density": ("case", [k[2] for k, _ in rows])},
                      attrs={"solver": "sph", "study": "liquids"})


def markdown(table):
    lines = ["| case | particles | steps | time loop (s) | result |", "|---|---|---|---|---|"]
    for k, case in enumerate(table["case"].values):
        r = {m: float(table[m].values[k]) for m in METRICS}
        if case.startswith("hydrostatic"):
            result = (f"p error (deeper than 2 dx): largest {r['p_max']:.2%}, median {r['p_median']:.2%}, "
                      f"noise {r['p_noise']:.2%} of rho0 g H; drift {r['drift_max']:.3f} dx "
                      f"({r['drift_max_deep']:.3f} deep)")
        elif np.isfinite(r["h2_rms"]):
            result = (f"H2, H4 RMS {r['h2_rms']:.1%}, {r['h4_rms']:.1%} of the measured over 2 s; P1 first peak "
                      f"{r['peak_p']:.0f} Pa at {r['peak_T']:.3f} s: peak {r['peak_p_error']:.1%}, time "
                      f"{r['peak_T_error']:.1%} from Kleefsman; past the box's outer layer {r['in_obstacle']:.0f}")
        elif np.isfinite(r["peak_T"]):
            result = (f"P1 first peak T = {r['peak_T']:.3f}, p/(rho g H) = {r['peak_p']:.3f}: "
                      f"time {r['peak_T_error']:.1%}, peak {r['peak_p_error']:.1%} from Buchner; wall pressure's "
                      f"mean over T = 3-4.5 at most {r['settled_error']:.1%} off De Courcy's H/400 at four heights")
        else:
            result = (f"front vs K&O experiment: largest {r['front_ko']:.1%}, mean {r['front_ko_mean']:.1%}; "
                      f"vs Martin & Moyce mean {r['front_mm_mean']:.1%}; vs K&O's MPS largest {r['front_mps']:.1%}")
        lines.append(f"| {case} | {r['n_particles']:.0f} | {r['steps']:.0f} | {r['wall_s']:.1f} | {result}; "
                     f"escaped {r['escaped']:.0f}, mass drift {r['mass_drift']:.0e} |")
    return "\n".join(lines) + "\n"


def figures(solutions, out):
    from studies import problems
    for name in sorted({k[0] for k in solutions}):
        chosen = {f"n = {n}, {density}": sol for (s, n, density), sol in sorted(solutions.items(), key=lambda kv: kv[0][1])
                  if s == name}
        report.figure(chosen, problems.load(name), out / f"{name}.png")
