"""The mesh study's figures and summary, from its case records (studies.run.mesh_study):
the isentropic vortex's order, Sedov's shell profiles against the similarity solution,
the 2D Riemann problems' and Kelvin-Helmholtz's density maps, the mode amplitude against
time."""
from pathlib import Path

import numpy as np

from studies import problems
from studies.report import plots


def _runs(records, name):
    return sorted((n, rec) for (p, n), rec in records.items() if p == name)


def _card_name(device):
    """A device's name without its compute capability and number."""
    return device.split(" (")[0]


def _where(rec):
    """The card's name, or "CPU"."""
    return _card_name(rec.attrs.get("device", "card")) if rec.attrs["backend"] == "cuda" else "CPU"


def _error(rec, front):
    """A record's front against the exact one, in percent."""
    return f"{100 * (rec.attrs[front] / rec.attrs['exact_front'] - 1):+.2f}%"


def vortex_order(records, path):
    runs = _runs(records, "isentropic-vortex")
    n = np.array([k for k, _ in runs], dtype=float)
    err = np.array([rec.attrs["l1_rho"] for _, rec in runs])
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    ax.loglog(n, err, "o-", label="MUSCL-Hancock (split, MC, HLLC)")
    ax.loglog(n, err[0] * (n / n[0]) ** -2.0, "k--", lw=0.8, label="second order")
    ax.set_xticks(n, [f"{int(k)}" for k in n])
    ax.minorticks_off()
    ax.set_xlabel("cells along an axis")
    ax.set_ylabel("L1(rho) at t = 10")
    ax.set_title("isentropic vortex, once across the box")
    ax.legend()
    return plots.save(fig, path)


def sedov_profiles(records, path):
    from reference import sedov
    names = [name for name in ("sedov-2d", "sedov-3d") if _runs(records, name)]
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 4.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        problem = problems.load(name)
        b = problem.blast
        for n, rec in _runs(records, name):
            ax.plot(rec["shell_r"].values, rec["shell_rho"].values, lw=1.0,
                    label=f"{n}^{problem.dim} ({_where(rec)}), front {_error(rec, 'front')} (fitted {_error(rec, 'front_fit')})")
        r = np.linspace(0.0, problem.window[1], 600)
        exact = sedov.sample(r, problem.t_end, b["energy"], b["rho0"], b["p0"], problem.gamma, nu=problem.dim)
        ax.plot(r, exact["rho"], "k--", lw=1.0, label="similarity solution")
        ax.set_xlim(*problem.window)
        ax.set_xlabel("r")
        ax.set_ylabel("rho, shell mean")
        ax.set_title(f"{name} at t = {problem.t_end:g}")
        ax.legend(fontsize=8)
    return plots.save(fig, path)


def density_maps(records, name, path, which=None):
    """Density maps of a 2D problem's runs (`which`: their cell counts; default all)."""
    runs = [(n, rec) for n, rec in _runs(records, name) if which is None or n in which]
    problem = problems.load(name)
    a, b = problem.domain
    plt = plots.pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(5.2 * len(runs), 4.6), squeeze=False)
    lo = min(float(rec["rho_map"].min()) for _, rec in runs)
    hi = max(float(rec["rho_map"].max()) for _, rec in runs)
    for ax, (n, rec) in zip(axes[0], runs):
        grid = rec["rho_map"].values
        art = ax.imshow(grid, origin="lower", extent=(a, b, a, b), cmap="viridis", vmin=lo, vmax=hi,
                        interpolation="nearest")
        centres = a + (np.arange(grid.shape[0]) + 0.5) * (b - a) / grid.shape[0]
        ax.contour(centres, centres, grid, levels=np.linspace(lo, hi, 24)[1:-1], colors="white", linewidths=0.3)
        ax.set_title(f"{n}^2 cells ({_where(rec)}), t = {rec.attrs['t']:g}", fontsize=10)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        fig.colorbar(art, ax=ax, shrink=0.8, label="rho")
    fig.suptitle(f"{name}: density, MUSCL-Hancock")
    return plots.save(fig, path)


def mode_amplitude(records, path):
    """M(t) of every run, and below it each run's relative difference from the finest."""
    runs = _runs(records, "kelvin-helmholtz")
    finest_n, finest = runs[-1]
    plt = plots.pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 6.4), sharex=True, height_ratios=(3, 2))
    for n, rec in runs:
        t, m = rec["series_t"].values, rec["mode_amplitude"].values
        top.semilogy(t, m, lw=1.2, label=f"{n}^2")
        if n != finest_n:
            bottom.plot(t, m / finest["mode_amplitude"].values - 1.0, lw=1.2, label=f"{n}^2")
    top.set_ylabel("mode amplitude M (McNally et al. 2012)")
    top.set_title("Kelvin-Helmholtz: the seeded mode's growth")
    top.legend(title=_where(finest), fontsize=9, title_fontsize=9)
    bottom.axhline(0.0, color="k", lw=0.6)
    bottom.set_xlabel("t")
    bottom.set_ylabel(f"M / M({finest_n}^2) - 1")
    if len(runs) > 1:  # a single run has no finer one to differ from
        bottom.legend(fontsize=8)
    return plots.save(fig, path)


def cost_against_error(records, sph, path):
    """L1(rho) against the time loop's wall time: the mesh's runs of the SPH study's
    problem beside the SPH study's cases (`sph`: a study dataset with L1_rho and wall_s
    over resolution and density), each on the device it ran on."""
    name = sph.attrs["problem"]
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    runs = _runs(records, name)
    if runs:
        wall = [rec.attrs["wall_s"] for _, rec in runs]
        err = [rec.attrs["l1_rho"] for _, rec in runs]
        ax.loglog(wall, err, "s-", label=f"MUSCL-Hancock mesh ({_where(runs[0][1])})")
        for (n, _), w, e in zip(runs, wall, err):
            ax.annotate(f"{n}^{problems.load(name).dim}", (w, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
    device = _card_name(sph.attrs.get("devices", sph.attrs.get("backend", "")))
    dim = problems.load(name).dim
    for k, density in enumerate(sph["density"].values):
        cut = sph.sel(solver="sph", density=density)
        ax.loglog(cut["wall_s"].values, cut["L1_rho"].values, "o-", label=f"SPH, {density} density ({device})")
        for n, w, e in zip(sph["resolution"].values, cut["wall_s"].values, cut["L1_rho"].values):
            if k == 0:  # the densities' points nearly coincide: one set of labels
                ax.annotate(f"{n}^{dim}", (w, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_xlabel("time loop (s)")
    lo, hi = problems.load(name).window
    ax.set_ylabel(f"L1(rho) over r in [{lo:g}, {hi:g}] at t_end")
    ax.set_title(f"{name}: error against cost")
    ax.legend(fontsize=8)
    return plots.save(fig, path)


def write_all(records, out, sph=None):
    """Every figure whose runs are in `records` (and with `sph`, an SPH study dataset of
    one of their problems, the cost against error of both); returns their paths."""
    out = Path(out)
    names = {p for p, _ in records}
    paths = []
    if "isentropic-vortex" in names:
        paths.append(vortex_order(records, out / "isentropic-vortex-order.png"))
    if names & {"sedov-2d", "sedov-3d"}:
        paths.append(sedov_profiles(records, out / "sedov-profiles.png"))
    for name in ("riemann-2d-3", "riemann-2d-6"):
        if name in names:
            finest = max(n for p, n in records if p == name)
            paths.append(density_maps(records, name, out / f"{name}.png", which=(finest,)))
    if "kelvin-helmholtz" in names:
        counts = sorted(n for p, n in records if p == "kelvin-helmholtz")
        paths.append(density_maps(records, "kelvin-helmholtz", out / "kelvin-helmholtz.png", which=counts[-2:]))
        paths.append(mode_amplitude(records, out / "kelvin-helmholtz-amplitude.png"))
    if sph is not None:
        paths.append(cost_against_error(records, sph, out / f"{sph.attrs['problem']}-cost.png"))
    return paths
