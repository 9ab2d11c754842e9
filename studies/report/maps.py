"""Field maps of a particle Solution in 2D or 3D: rho, v, p and e over the plane (in 3D
the slice |z| <= one particle spacing), and under each its difference from the exact
solution, where a person would rather look than read (a vortex's ring of lost speed, the
pressure blip round a dense square). v is the velocity the problem's reference gives:
along x for a planar problem, along `Problem.direction` for a radial one."""
import numpy as np

from studies.io.solution import FIELDS, positions, volumes
from studies.report import plots


def field_map(sol, problem, path, title=None):
    _, fields = problem.profile(sol, cut=False)
    exact = problem.exact_at(positions(sol), sol.attrs["t"])
    x, y = sol["x"].values, sol["y"].values
    keep = np.ones(x.size, bool)
    if "z" in sol:
        spacing = float(np.median(volumes(sol))) ** (1.0 / 3.0)
        keep = np.abs(sol["z"].values) <= spacing
    plt = plots.pyplot()
    fig, axes = plt.subplots(2, len(FIELDS), figsize=(4.2 * len(FIELDS), 7.6), sharex=True, sharey=True)
    for col, q in enumerate(FIELDS):
        value, diff = fields[q][keep], (fields[q] - exact[q])[keep]
        label = plots.label_of(q, problem)
        _panel(fig, axes[0, col], x[keep], y[keep], value, "viridis", None, label)
        bound = float(np.nanmax(np.abs(diff))) or 1.0
        _panel(fig, axes[1, col], x[keep], y[keep], diff, "RdBu_r", (-bound, bound), f"{label} - exact")
    for ax in axes[1]:
        ax.set_xlabel("x")
    for ax in axes[:, 0]:
        ax.set_ylabel("y")
    where = " (slice |z| <= one spacing)" if "z" in sol else ""
    fig.suptitle(title or f"{problem.name} at t = {sol.attrs['t']:g}{where}: fields and their error")
    return plots.save(fig, path)


def _panel(fig, ax, x, y, value, cmap, limits, label):
    """One field over the plane: the particles' values interpolated linearly over their
    Delaunay triangles (no marker size to choose: the map covers the plane as the
    particles do)."""
    lo, hi = limits or (float(np.nanmin(value)), float(np.nanmax(value)))
    art = ax.tripcolor(x, y, value, shading="gouraud", cmap=cmap, vmin=lo, vmax=hi if hi > lo else lo + 1e-12)
    ax.set_aspect("equal")
    ax.set_title(label, fontsize=10)
    fig.colorbar(art, ax=ax, shrink=0.8)


def state_map(sol, problem, path):
    """A 2D or 3D mesh Solution's density and pressure over the plane (in 3D the cells
    nearest z = 0), for a problem without an exact solution to set them against."""
    from studies.io.image_data import field_grid
    a, b = problem.domain
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10.4, 4.6))
    for ax, q in zip(axes, ("rho", "p")):
        art = ax.imshow(field_grid(sol, q), origin="lower", extent=(a, b, a, b), cmap="viridis",
                        interpolation="nearest")
        ax.set_title(plots.label_of(q, problem), fontsize=10)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        fig.colorbar(art, ax=ax, shrink=0.8)
    fig.suptitle(f"{problem.name} at t = {sol.attrs['t']:g}, {sol.attrs['solver']}")
    return plots.save(fig, path)
