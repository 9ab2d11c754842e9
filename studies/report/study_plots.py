"""Figures of a study dataset, drawn from the netCDF alone: convergence (L1 against
resolution with fitted orders), speed against error (a Pareto chart), and the final
profiles against the exact solution."""
from pathlib import Path

import numpy as np
import xarray as xr

from studies.report import plots
from studies import problems
from studies.io.solution import FIELDS


def lines(ds):
    """(label, selection) for every method line: each point of the non-resolution
    axes, one line per solver, mesh solvers once (the axes that do not apply to them
    repeat their result)."""
    others = [d for d in ds.status.dims if d not in ("solver", "resolution")]
    out = []
    for solver in ds.solver.values:
        solver = str(solver)
        if solver == "exact":
            continue
        values = [ds[d].values if solver == "sph" or d in ("flux", "limiter", "cfl") else ds[d].values[:1]
                  for d in others]
        for combo in _product(values):
            sel = {"solver": solver, **dict(zip(others, combo))}
            shown = [f"{v}" for d, v in zip(others, combo) if solver == "sph" or d in ("flux", "limiter", "cfl")]
            out.append((" ".join([solver] + shown), sel))
    return out


def _product(values):
    if not values:
        return [()]
    import itertools
    return list(itertools.product(*values))


def fit_order(resolution, error):
    """Observed order p in error ~ N^-p by least squares in log-log, and its standard
    error; nan where fewer than 3 finite points."""
    ok = np.isfinite(error) & (error > 0)
    x, y = np.log(np.asarray(resolution, float)[ok]), np.log(np.asarray(error)[ok])
    if x.size < 3:
        return np.nan, np.nan
    (slope, icept), cov = np.polyfit(x, y, 1, cov=True)
    return -slope, float(np.sqrt(cov[0, 0]))


def convergence(ds, path, metric="L1_rho"):
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    res = ds.resolution.values
    for k, (label, sel) in enumerate(lines(ds)):
        err = ds[metric].sel(sel).values
        order, se = fit_order(res, err)
        text = f"{label}: order {order:.2f} ± {se:.2f}" if np.isfinite(order) else label
        ax.loglog(res, err, "o-", color=plots.COLOURS[k % len(plots.COLOURS)], label=text, ms=4)
    _slopes(ax, res, ds[metric].values)
    per_axis = problems.load(ds.attrs["problem"]).dim > 1
    ax.set_xlabel(f"resolution (particles{' per axis' if per_axis else ' or cells'})")
    ax.set_ylabel(f"{metric.replace('_', '(')}) on [{ds.attrs['window'][0]:g}, {ds.attrs['window'][1]:g}]")
    ax.set_title(f"{ds.attrs['study']}: convergence ({ds.attrs['problem']})")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return plots.save(fig, path)


def _slopes(ax, res, errors):
    """Dashed reference lines of orders 1 and 2 from above the largest error at the
    coarsest resolution, to read the measured orders against."""
    finite = errors[np.isfinite(errors) & (errors > 0)]
    if len(res) < 2 or not finite.size:
        return
    top, floor = 1.5 * finite.max(), 0.5 * finite.min()
    for order, style in ((1, "--"), (2, ":")):
        end = min(float(res.max()), float(res.min()) * (top / floor) ** (1.0 / order))  # not below the data
        r = np.array([float(res.min()), end])
        ax.loglog(r, top * (r / r[0]) ** -order, style, color="0.45", lw=1, label=f"order {order}")


def _label_every_tick(ax):
    """Numbers on the minor ticks of the error axis where it spans under a decade: it
    then has no major tick to read the points against."""
    from matplotlib.ticker import LogFormatterSciNotation
    low, high = ax.get_ylim()
    if high / low < 10:
        ax.yaxis.set_minor_formatter(LogFormatterSciNotation(labelOnlyBase=False, minor_thresholds=(2, 0.5)))


def pareto(ds, path, metric="L1_rho"):
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    for k, (label, sel) in enumerate(lines(ds)):
        err = ds[metric].sel(sel).values
        wall = ds.wall_s.sel(sel).values
        colour = plots.COLOURS[k % len(plots.COLOURS)]
        ax.loglog(wall, err, "o-", color=colour, label=label, ms=4)
        # labels above right and below left by turns: lines may meet at a point
        offset, align = ((3, 2), "left") if k % 2 == 0 else ((-3, -8), "right")
        single = ds.resolution.size == 1  # one point a line: say what it is, not its resolution
        for n, w, e in zip(ds.resolution.values, wall, err):
            if np.isfinite(w) and np.isfinite(e):
                text = f"{e:.3e} in {w:.3g} s" if single else str(n)
                ax.annotate(text, (w, e), fontsize=7 if single else 6, color=colour, xytext=offset, ha=align,
                            textcoords="offset points")
    ax.set_xlabel(f"time loop wall seconds (median; {ds.attrs['devices']})")
    ax.set_ylabel(metric.replace("_", "(") + ")")
    ax.margins(0.12)  # room for the points' labels
    _label_every_tick(ax)
    at = f" at resolution {int(ds.resolution.values[0])}" if ds.resolution.size == 1 else ""
    ax.set_title(f"{ds.attrs['study']}: error against cost{at}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return plots.save(fig, path)


def profile(ds, index):
    """(x, {field: values}) of the case at positional index (a dict dim -> position)."""
    row = ds.isel(index)
    s, n = int(row.profile_start), int(row.profile_count)
    return ds.profile_x.values[s:s + n], {q: ds[f"profile_{q}"].values[s:s + n] for q in FIELDS}


def profiles(ds, path, resolution=None):
    """Final profiles of every method line at one resolution (default the finest),
    against the exact solution."""
    problem = problems.load(ds.attrs["problem"])
    res = resolution or int(ds.resolution.values[-1])
    runs = {}
    for label, sel in lines(ds):
        index = {d: int(np.where(ds[d].values == v)[0][0]) for d, v in sel.items()}
        index["resolution"] = int(np.where(ds.resolution.values == res)[0][0])
        if str(ds.status.isel(index).values) == "ok":
            runs[label] = profile(ds, index)
    return plots.profiles(runs, problem, problem.t_end, tuple(ds.attrs["window"]), path,
                          title=f"{ds.attrs['study']}: profiles at resolution {res}, t = {problem.t_end:g} "
                                "(shaded: window)")


def plot_all(dataset_path, out_dir=None):
    dataset_path = Path(dataset_path)
    with xr.open_dataset(dataset_path, engine="h5netcdf") as ds:
        ds = ds.load()
    out = Path(out_dir or dataset_path.parent)
    stem = dataset_path.stem
    metric = ds.attrs.get("metric", "L1_rho")
    paths = [profiles(ds, out / f"{stem}_profiles.png")]
    if ds.sizes["resolution"] > 1:
        paths.append(convergence(ds, out / f"{stem}_convergence.png", metric))
    paths.append(pareto(ds, out / f"{stem}_pareto.png", metric))
    return paths
