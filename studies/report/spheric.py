"""SPHERIC test 2 (the 3D dam break on a box) against Kleefsman et al.'s measurements:
the water heights' RMS difference over the issue's window, relative to the measured
heights' RMS, and the first impact's peak pressure on the box's face; numbers and a
figure. Times and positions are the measurement's (the scene is mirrored along x, which
moves positions but not times)."""
import numpy as np

from reference import experiments

SCENES = ("spheric-test2",)
# the water heights over the first 2 s: the window (the surge, its run-up on the
# far wall and the start of the returning wave)
GAUGE_WINDOW = (0.0, 2.0)
# the first impact on the box's face: the measured P1-P4 peaks fall at 0.41-0.46 s, the
# returning wave reaches the box after 1.5 s
IMPACT_WINDOW = (0.0, 1.0)
FACE = ("P1", "P2", "P3", "P4")


def covers(problem):
    return problem.name in SCENES


def gauge_error(sol, gauge, window=GAUGE_WINDOW):
    """RMS of (run - measured) water height at the measured times in the window the run
    covers, relative to the measured heights' RMS there."""
    t_exp, h_exp = experiments.spheric_test2()[gauge]
    t = sol["time"].values
    keep = (t_exp >= window[0]) & (t_exp <= min(window[1], t[-1]))
    diff = np.interp(t_exp[keep], t, sol[f"h_{gauge}"].values) - h_exp[keep]
    return float(np.sqrt(np.mean(diff**2)) / np.sqrt(np.mean(h_exp[keep] ** 2)))


def impact_peak(sol, probe, window=IMPACT_WINDOW):
    """The run's largest pressure at a probe in the window against the measured largest
    sample: (t, p) of each and the relative errors of the time and the value."""
    t = sol["time"].values
    p = np.where((t >= window[0]) & (t <= window[1]), sol[f"p_{probe}"].values, -np.inf)
    k = int(np.argmax(p))
    measured = experiments.spheric_test2_peaks()[probe]
    return {"run": (float(t[k]), float(p[k])), "measured": measured,
            "time_error": abs(t[k] - measured[0]) / measured[0], "value_error": abs(p[k] - measured[1]) / measured[1]}


def summary_lines(sol, problem):
    lines = [f"water height {g} (x = {problem.domain[1] - problem.gauges[g][0]:.3f} m in the experiment's frame): RMS "
             f"difference {gauge_error(sol, g):.1%} of the measured over t <= {GAUGE_WINDOW[1]:g} s"
             for g in problem.gauges]
    for probe in FACE:
        e = impact_peak(sol, probe)
        lines.append(f"{probe} first impact: {e['run'][1]:.0f} Pa at t = {e['run'][0]:.3f} s; measured "
                     f"{e['measured'][1]:.0f} Pa at {e['measured'][0]:.3f} s (peak {e['value_error']:.1%}, time "
                     f"{e['time_error']:.1%} off)")
    lines.append(f"liquid particles past the box's outer layer (most in a frame): {sol.attrs['in_obstacle']}")
    return lines


def figure(solutions, problem, path):
    """Water heights H1-H4 and pressures P1 and P3 against the measured series, one
    curve per labelled Solution."""
    from studies.report import plots

    plt = plots.pyplot()
    measured = experiments.spheric_test2()
    panels = list(problem.gauges) + ["P1", "P3"]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for ax, name in zip(axes.ravel(), panels):
        t_exp, v_exp = measured[name]
        keep = t_exp <= problem.t_end
        gauge = name in problem.gauges
        ax.plot(t_exp[keep], v_exp[keep], "k-", lw=0.8, label=f"{experiments.KLEEFSMAN} (experiment)")
        for label, sol in solutions.items():
            ax.plot(sol["time"].values, sol[f"{'h' if gauge else 'p'}_{name}"].values, lw=1.3, label=label)
        if gauge:
            x = problem.domain[1] - problem.gauges[name][0]
            ax.set(ylabel="water height (m)", title=f"{problem.name}: gauge {name} (x = {x:.3f} m)")
        else:
            peak = experiments.spheric_test2_peaks()[name]
            ax.plot(*peak, "kv", ms=6, label=f"measured peak {peak[1]:.0f} Pa (full record)")
            ax.set(ylabel="pressure (Pa)", title=f"{problem.name}: {name} on the box, z = "
                   f"{problem.probes[name][-1]:g} m", ylim=(-1500, 1.3 * max(peak[1], 3000)))
        ax.set(xlabel="t (s)", xlim=(0.0, problem.t_end))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return plots.save(fig, path)
