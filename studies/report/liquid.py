"""A liquid run against its references: the hydrostatic tank's pressure and drift, the
dam break's surge front against Koshizuka & Oka and Martin & Moyce, its wall pressure
against Buchner's experiment; numbers and figures."""
import numpy as np

from reference import experiments
from studies.io.solution import positions
from studies.report import spheric

# the first impact at Buchner's P1: T = t sqrt(g / H) from the surge's arrival (2.3 in
# the experiment) to before the plunging jet's return (past 4.5)
FIRST_IMPACT = (2.0, 3.5)


def hydrostatic(sol):
    """Pressure error relative to rho0 g H, more than two spacings below the surface,
    against rho0 g (H - height): its largest and median; the largest drift in spacings,
    of all particles and of those that started more than two spacings below the surface."""
    height = positions(sol)[-1]
    rho0, g, H, dx = (sol.attrs[k] for k in ("rho0", "g", "H", "dx"))
    deep = height < H - 2.0 * dx
    signed = (sol["p"].values[deep] - rho0 * g * (H - height[deep])) / (rho0 * g * H)
    err = np.abs(signed)
    # the scatter about the error's own linear trend in height: particle noise, apart from
    # a smooth bias
    noise = signed - np.polyval(np.polyfit(height[deep], signed, 1), height[deep])
    return {"p_max": float(err.max()), "p_median": float(np.median(err)), "p_noise": float(np.std(noise)), "drift_max": float(sol.attrs["drift_max"]),
            "drift_max_deep": float(sol.attrs["drift_max_deep"])}


def front(sol):
    """(T, Z / L) of the run: T = t sqrt(2 g / L)."""
    L, g = sol.attrs["L"], sol.attrs["g"]
    return sol["time"].values * np.sqrt(2.0 * g / L), sol["front_x"].values / L


def front_errors(sol):
    """{experiment: (largest, mean) relative error of Z / L} over the measured times the
    run covers (T > 0: at T = 0 the front is the column's edge by construction)."""
    T, Z = front(sol)
    out = {}
    for label in experiments.EXPERIMENTS:
        t_exp, z_exp = experiments.surge_front()[label]
        keep = (t_exp > 0.0) & (t_exp <= T[-1])
        if keep.any():
            rel = np.abs(np.interp(t_exp[keep], T, Z) - z_exp[keep]) / z_exp[keep]
            out[label] = (float(rel.max()), float(rel.mean()))
    return out


def front_mps_error(sol):
    """The largest relative error of Z / L against Koshizuka & Oka's MPS run (numerical,
    inviscid as this one), over its times the run covers."""
    T, Z = front(sol)
    t_mps, z_mps = experiments.surge_front()["Koshizuka & Oka 1996 (MPS)"]
    keep = (t_mps > 0.0) & (t_mps <= T[-1])
    return float(np.max(np.abs(np.interp(t_mps[keep], T, Z) - z_mps[keep]) / z_mps[keep]))


def shallow_water(problem, count=200, cells=1600):
    """The shallow-water equations' answer for the column (reference.shallow_water,
    Godunov / HLL between the tank's walls): (T, Z / L of the front, {gauge: h / H}) at
    `count` times. It is a long-wave model: in the first instants the column falls more
    than it spreads, and its front, Ritter's 2 sqrt(g H), runs far ahead of the water's."""
    from reference import shallow_water as sw
    times = np.linspace(problem.t_end / count, problem.t_end, count)
    x, depths = sw.column(problem.H, problem.L, problem.domain[1], cells, times, g=problem.g)
    wet = depths > 1e-4 * problem.H
    front = np.array([x[np.flatnonzero(w)[-1]] + 0.5 * (x[1] - x[0]) for w in wet]) / problem.L
    gauges = {name: np.array([np.interp(where[0], x, d) for d in depths]) / problem.H
              for name, where in problem.gauges.items()}
    return times * np.sqrt(2.0 * problem.g / problem.L), front, gauges


def pressure(sol, probe):
    """(T, p / (rho0 g H)) at a probe: T = t sqrt(g / H)."""
    H, g, rho0 = sol.attrs["H"], sol.attrs["g"], sol.attrs["rho0"]
    return sol["time"].values * np.sqrt(g / H), sol[f"p_{probe}"].values / (rho0 * g * H)


# the wall pressure against De Courcy et al.'s run: from after the first impact's
# acoustic ringing (a weakly compressible run's lasts to T ~ 3 at H/dx = 40) to the
# run's end, the run-up's slowly changing pressure
SETTLED = (3.0, 4.5)


def settled_errors(sol):
    """{probe: (the run's mean p / (rho g H) over SETTLED, De Courcy et al.'s, the
    relative difference)} at each probe their run has; both means of the series
    interpolated on one uniform grid of T."""
    grid = np.linspace(*SETTLED, 301)
    out = {}
    for probe, series in experiments.wall_pressure().items():
        if experiments.DE_COURCY in series and f"p_{probe}" in sol:
            run = float(np.mean(np.interp(grid, *pressure(sol, probe))))
            ref = float(np.mean(np.interp(grid, *series[experiments.DE_COURCY])))
            out[probe] = (run, ref, abs(run - ref) / ref)
    return out


def first_peak(T, p):
    """(T, value) of the largest pressure over FIRST_IMPACT."""
    keep = (T >= FIRST_IMPACT[0]) & (T <= FIRST_IMPACT[1])
    k = int(np.argmax(np.where(keep, p, -np.inf)))
    return float(T[k]), float(p[k])


def peak_errors(sol, probe="P1"):
    """The run's first impact peak at a probe against Buchner's: (T, value) of each and
    the relative errors of the time and the value."""
    run = first_peak(*pressure(sol, probe))
    measured = first_peak(*experiments.wall_pressure()[probe][experiments.MEASURED])
    return {"run": run, "measured": measured, "time_error": abs(run[0] - measured[0]) / measured[0],
            "value_error": abs(run[1] - measured[1]) / measured[1]}


def summary(sol, problem):
    """Lines a person reads after a run."""
    lines = []
    if problem.at_rest:
        e = hydrostatic(sol)
        lines.append(f"pressure against rho0 g (H - height), deeper than 2 spacings: largest {e['p_max']:.2%}, "
                     f"median {e['p_median']:.2%}, noise {e['p_noise']:.2%} of rho0 g H; largest drift {e['drift_max']:.3f} spacings "
                     f"({e['drift_max_deep']:.3f} deeper than 2 spacings)")
    elif spheric.covers(problem):
        lines += spheric.summary_lines(sol, problem)
    elif "p_P1" in sol:
        measured = experiments.wall_pressure()
        for probe in problem.probes:
            if experiments.MEASURED not in measured.get(probe, {}):
                continue
            e = peak_errors(sol, probe)
            lines.append(f"{probe} first impact: T = {e['run'][0]:.3f}, p / (rho g H) = {e['run'][1]:.3f}; Buchner "
                         f"T = {e['measured'][0]:.3f}, {e['measured'][1]:.3f} (time {e['time_error']:.1%}, "
                         f"peak {e['value_error']:.1%} off)")
        for probe, (run, ref, rel) in settled_errors(sol).items():
            lines.append(f"{probe} ({problem.probes[probe][-1] * 1e3:.0f} mm up) mean over T = {SETTLED[0]:g}-"
                         f"{SETTLED[1]:g}: p / (rho g H) = {run:.3f}; De Courcy et al.'s H/400 run {ref:.3f} "
                         f"({rel:.1%} off)")
    else:
        for label, (worst, mean) in front_errors(sol).items():
            lines.append(f"surge front against {label}: largest {worst:.1%}, mean {mean:.1%} off")
        lines.append(f"surge front against Koshizuka & Oka's MPS run: largest {front_mps_error(sol):.1%} off")
    lines.append(f"mass drift {sol.attrs['mass_drift']:.1e}; particles outside the tank: {sol.attrs['escaped']}")
    return "\n".join(lines)


def figure(solutions, problem, path):
    """The figure of a liquid problem, one curve per labelled Solution: hydrostatic
    pressure against height, the surge front against the experiments, or the pressure at
    each probe against Buchner's and Marrone's (SPHERIC test 2: studies.report.spheric)."""
    if spheric.covers(problem):
        return spheric.figure(solutions, problem, path)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from studies.io.atomic import replacing

    probes = list(problem.probes) if not problem.at_rest and problem.probes else []
    gauges = list(problem.gauges) if not problem.at_rest and not probes else []
    # at rest: the pressure and, beside it, its error, where continuity density's is visible
    panels = 2 if problem.at_rest else max(1, len(probes)) + len(gauges)
    across = min(panels, 3)
    down = -(-panels // across)
    fig, axes = plt.subplots(down, across, figsize=(6.4 * across, 4.4 * down), squeeze=False)
    for ax in axes.ravel()[panels:]:
        ax.set_visible(False)
    axes = axes.ravel()[:panels]
    # a run keeps its colour in every panel, clear of the reference series' first four
    colour = {label: f"C{4 + k % 6}" for k, label in enumerate(solutions)}
    if problem.at_rest:
        ax = axes[0]
        for label, sol in solutions.items():
            height = positions(sol)[-1]
            ax.plot(sol["p"] / (problem.rho0 * problem.g * problem.H), height / problem.H, ".", ms=2, color=colour[label],
                    label=label)
        z = np.linspace(0.0, 1.0, 50)
        ax.plot(1.0 - z, z, "k-", lw=1, label="rho0 g (H - height)")
        ax.set(xlabel="p / (rho0 g H)", ylabel="height / H", title=f"{problem.name} at t sqrt(g/H) = "
               f"{problem.t_end * np.sqrt(problem.g / problem.H):.0f}")
        ax = axes[1]
        for label, sol in solutions.items():
            height = positions(sol)[-1]
            error = (sol["p"] - problem.rho0 * problem.g * (problem.H - height)) / (problem.rho0 * problem.g * problem.H)
            ax.plot(100.0 * error, height / problem.H, ".", ms=2, color=colour[label], label=label)
        ax.axvline(0.0, color="k", lw=1)
        ax.set(xlabel="(p - rho0 g (H - height)) / (rho0 g H), % (clipped)", ylabel="height / H",
               title="pressure error", xlim=(-2.0, 2.0))
    elif probes:
        measured = experiments.wall_pressure()
        for ax, probe in zip(axes, probes):
            # the references over the runs: a coarse run's impact spikes would hide them
            for label, (T, p) in measured[probe].items():
                if label == "Buchner 2002":
                    ax.plot(T, p, "k.", ms=3, label=label, zorder=3)
                elif label.startswith("Buchner"):
                    ax.plot(T, p, "k-", lw=1, label=label, zorder=3)
                elif label == experiments.DE_COURCY:
                    ax.plot(T, p, "k-.", lw=1.3, label=label, zorder=3)
                else:
                    ax.plot(T, p, "--", lw=0.8, alpha=0.8, label=label, zorder=3)
            for label, sol in solutions.items():
                ax.plot(*pressure(sol, probe), lw=1.1, color=colour[label], label=label, zorder=2)
            # the references' range and a little more: a coarse run's impact spikes reach far past it
            top = max(1.5, 1.1 * max(float(np.max(p)) for _, p in measured[probe].values()))
            ax.set(xlabel="T = t sqrt(g / H)", ylabel="p / (rho g H)",
                   title=f"{problem.name}: {probe}, {problem.probes[probe][-1] * 1e3:.0f} mm up (clipped)",
                   xlim=(0.0, problem.t_end * np.sqrt(problem.g / problem.H)), ylim=(-0.5, top))
    else:
        ax = axes[0]
        for label, (T, Z) in experiments.surge_front().items():
            ax.plot(T, Z, "o" if "MPS" not in label else "x", ms=4, mfc="none", label=label)
        for label, sol in solutions.items():
            ax.plot(*front(sol), lw=1.4, color=colour[label], label=label)
        T_sw, front_sw, gauges_sw = shallow_water(problem)
        ax.plot(T_sw, front_sw, "k--", lw=1, label="shallow water (Godunov)")
        ax.set(xlabel="T = t sqrt(2 g / L)", ylabel="Z / L (surge front)", title=f"{problem.name}: surge front",
               xlim=(0.0, problem.t_end * np.sqrt(2.0 * problem.g / problem.L) * 1.05), ylim=(0.9, 4.2))
        for ax, gauge in zip(axes[1:], gauges):
            for label, sol in solutions.items():
                T, _ = front(sol)
                ax.plot(T, sol[f"h_{gauge}"].values / problem.H, lw=1.4, color=colour[label], label=label)
            ax.plot(T_sw, gauges_sw[gauge], "k--", lw=1, label="shallow water (Godunov)")
            ax.set(xlabel="T = t sqrt(2 g / L)", ylabel="water height / H",
                   title=f"{problem.name}: gauge {gauge} at x = {problem.gauges[gauge][0]:g}")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=130, format="png")
    plt.close(fig)
    return path
