"""Profile figures: rho, v, p, e of one or more runs against the exact solution (the
seed's Figure 1). Drawn from data, never from the solvers."""
from pathlib import Path

import numpy as np

from studies.solution import FIELDS

LABELS = {"rho": "density", "v": "velocity", "p": "pressure", "e": "internal energy"}
# tab10 without its red, which the exact solution uses
COLOURS = ("C0", "C1", "C2", "C4", "C5", "C6", "C7", "C8", "C9")


def solution_profile(sol):
    return sol["x"].values, {q: sol[q].values for q in FIELDS}


def profiles(runs, problem, t, window, path, title=None):
    """`runs` maps a legend label to (x, {field: values})."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lo, hi = problem.domain
    x = np.linspace(lo, hi, 4001)
    exact = problem.exact(x, t)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for ax, q in zip(axes.flat, FIELDS):
        ax.plot(x, exact[q], color="crimson", lw=1.6, label="exact", zorder=3)
        shown = [exact[q]]
        for k, (label, (px, fields)) in enumerate(runs.items()):
            ax.plot(px, fields[q], ".", ms=3, color=COLOURS[k % len(COLOURS)], label=label, alpha=0.8)
            # scale to what lies inside the domain: free-end particles can fly far beyond it
            shown.append(fields[q][(px >= lo) & (px <= hi)])
        top = max(np.nanmax(a) for a in shown if a.size)
        bottom = min(np.nanmin(a) for a in shown if a.size)
        pad = 0.06 * (top - bottom) or 0.05 * abs(top) or 0.05
        ax.set_ylim(bottom - pad, top + pad)
        ax.axvspan(*window, color="0.93", zorder=0)
        ax.set_ylabel(LABELS[q])
        ax.set_xlim(lo, hi)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle(title or f"{problem.name} at t = {t:g} (shaded: analysis window)")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
