"""Profile figures: rho, v, p, e of one or more runs against the exact solution (the
seed's Figure 1). Drawn from data, never from the solvers."""
from pathlib import Path

import numpy as np

from studies.io.atomic import replacing
from studies.io.solution import FIELDS

LABELS = {"rho": "density", "v": "velocity", "p": "pressure", "e": "internal energy"}
# tab10 without its red, which the exact solution uses
COLOURS = ("C0", "C1", "C2", "C4", "C5", "C6", "C7", "C8", "C9")
# a shape a run, open or thin, so that runs lying on each other both show
MARKERS = ("o", "x", "+", "^", "s", "v", "D", "1", "2")


def label_of(q, problem):
    """A field's name on a figure: v as the problem's reference takes it."""
    return problem.velocity_label if q == "v" else LABELS[q]


def solution_profile(sol, problem):
    """(coordinate, fields) of a Solution as the problem's reference sees it (distances and
    radial velocities for a radial problem in 2D or 3D)."""
    return problem.profile(sol)


def _range(shown, exact):
    """The runs' range and the exact solution's together where that is at most five
    times the runs' span (a run far off a bounded exact profile, as a vortex that lost
    its speed, shows how far); otherwise the runs' range widened by one span a side: an
    exact solution that diverges (Sedov's e at the blast centre) must not flatten the
    runs into a line."""
    shown = [a for a in shown if a.size]
    if not shown:
        return float(np.nanmin(exact)), float(np.nanmax(exact))
    top = max(float(np.nanmax(a)) for a in shown)
    bottom = min(float(np.nanmin(a)) for a in shown)
    span = (top - bottom) or abs(top) or 1.0
    finite = exact[np.isfinite(exact)]
    low, high = min(bottom, float(finite.min())), max(top, float(finite.max()))
    if high - low <= 5.0 * span:
        return low, high
    return (min(bottom, max(float(finite.min()), bottom - span)),
            max(top, min(float(finite.max()), top + span)))


def pyplot():
    """matplotlib's pyplot on the file-only backend (no display on a CI or GPU machine)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path, dpi=120):
    """Lay the figure out, write it atomically, close it; returns the path."""
    fig.tight_layout()
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    pyplot().close(fig)
    return Path(path)


def profiles(runs, problem, t, window, path, title=None):
    """`runs` maps a legend label to (x, {field: values}); x is the distance from the
    centre for a radial problem (one point a particle: the scatter is the run's spread)."""
    plt = pyplot()
    lo, hi = (0.0, problem.domain[1]) if problem.radial else problem.domain
    x = np.linspace(lo, hi, 4001)
    exact = problem.exact(x, t)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for ax, q in zip(axes.flat, FIELDS):
        ax.plot(x, exact[q], color="crimson", lw=1.6, label="exact", zorder=3)
        shown = []
        for k, (label, (px, fields)) in enumerate(runs.items()):
            colour = COLOURS[k % len(COLOURS)]
            ax.plot(px, fields[q], MARKERS[k % len(MARKERS)], ms=3, mew=0.7, mfc="none", color=colour,
                    label=label, alpha=0.8)
            # scale to what lies inside the domain: free-end particles can fly far beyond it
            shown.append(fields[q][(px >= lo) & (px <= hi)])
        bottom, top = _range(shown, exact[q])
        pad = 0.06 * (top - bottom) or 0.05 * abs(top) or 0.05
        ax.set_ylim(bottom - pad, top + pad)
        ax.axvspan(*window, color="0.93", zorder=0)
        ax.set_ylabel(label_of(q, problem))
        ax.set_xlim(lo, hi)
    for ax in axes[1]:
        ax.set_xlabel("distance from the centre" if problem.radial else "x")
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle(title or f"{problem.name} at t = {t:g} (shaded: analysis window)")
    return save(fig, path)
