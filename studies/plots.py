"""Figures drawn from Solution datasets (never from the solvers)."""
from pathlib import Path

import numpy as np

from studies.solution import FIELDS

LABELS = {"rho": "density", "v": "velocity", "p": "pressure", "e": "internal energy"}


def profiles(solutions, problem, path, title=None):
    """rho, v, p, e of one or more Solutions against the exact solution (the seed's
    Figure 1). `solutions` maps a legend label to a Solution."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = next(iter(solutions.values())).attrs["t"]
    lo, hi = problem.domain
    x = np.linspace(lo, hi, 4001)
    exact = problem.exact(x, t)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for ax, q in zip(axes.flat, FIELDS):
        ax.plot(x, exact[q], color="crimson", lw=1.6, label="exact", zorder=3)
        for k, (label, sol) in enumerate(solutions.items()):
            ax.plot(sol["x"], sol[q], ".", ms=3, color=f"C{k}", label=label, alpha=0.8)
        ax.axvspan(*problem.window, color="0.93", zorder=0)
        # scale to what lies inside the domain: free-end particles can fly far beyond it
        shown = [exact[q]] + [s[q].values[(s["x"].values >= lo) & (s["x"].values <= hi)]
                              for s in solutions.values()]
        top, bottom = max(np.nanmax(a) for a in shown), min(np.nanmin(a) for a in shown)
        pad = 0.06 * (top - bottom) or 0.05 * abs(top) or 0.05
        ax.set_ylim(bottom - pad, top + pad)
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
