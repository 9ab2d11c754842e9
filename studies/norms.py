"""The error norms, one definition for particles and cells (DESIGN.md):
L(q) over the points inside the analysis window, weighted by V_i."""
import numpy as np

from studies.solution import FIELDS, volumes


def errors(solution, problem, window=None):
    """{'L1': {...}, 'L2': {...}, 'Linf': {...}} of rho, v, p, e against the exact
    solution at the solution's time, over `window` (default: the problem's)."""
    lo, hi = window or problem.window
    x = solution["x"].values
    inside = (x >= lo) & (x <= hi)
    if not inside.any():
        raise ValueError(f"window = [{lo}, {hi}]: contains no points of the solution")
    exact = problem.exact(x[inside], solution.attrs["t"])
    vol = volumes(solution)[inside]
    out = {"L1": {}, "L2": {}, "Linf": {}}
    for q in FIELDS:
        diff = np.abs(solution[q].values[inside] - exact[q])
        out["L1"][q] = float(np.sum(diff * vol) / np.sum(vol))
        out["L2"][q] = float(np.sqrt(np.sum(diff**2 * vol) / np.sum(vol)))
        out["Linf"][q] = float(np.max(diff))
    return out


def format_l1(errs, window):
    cols = "  ".join(f"{q}={errs['L1'][q]:.4e}" for q in FIELDS)
    return f"L1 on [{window[0]:g}, {window[1]:g}]: {cols}"
