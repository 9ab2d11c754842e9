"""What a solid's run is judged by: the piston's wave speeds, plateau stresses and L1 of the
stress profile against the exact two-wave solution, and the figures.

Wave positions are where the axial stress, averaged in bins of one initial spacing along
x (2D and 3D: across the periodic rows), first reaches the middle of a jump coming from
the undisturbed bar; a speed is the change of position between the run's mid-time frame
and its end over the time between them, so the start-up transient and the wave's width
cancel as long as the wave is steady."""
import numpy as np

SPEED_TARGET = 0.01     # issue 37: precursor and plastic wave speeds within 1%
PLATEAU_TARGET = 0.02   # issue 37: the plateau stresses within 2%
PERIOD_TARGET = 0.03    # issue 37: the plate's period within 3% of the thin-plate value


def _save(fig, path):
    """Write a figure atomically and let it go."""
    import matplotlib.pyplot as plt
    from studies.io.atomic import replacing
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def binned(x, q, dx):
    """(centres, means) of q in bins of width dx along x, the empty ones left out."""
    k = np.floor(np.asarray(x) / dx).astype(np.int64)
    k -= k.min()
    count = np.bincount(k)
    total = np.bincount(k, weights=q)
    full = count > 0
    return (np.nonzero(full)[0] + 0.5) * dx + np.floor(np.min(x) / dx) * dx, total[full] / count[full]


def crossing(x, q, level):
    """The largest x at which the profile q(x) (x increasing) is at or below `level`,
    interpolated linearly to where it meets it."""
    below = np.nonzero(q <= level)[0]
    if below.size == 0 or below[-1] + 1 >= x.size:
        return np.nan
    k = below[-1]
    return float(x[k] + (x[k + 1] - x[k]) * (level - q[k]) / (q[k + 1] - q[k]))


def wave_positions(x, sigma, dx, exact):
    """(precursor, plastic wave) positions of an axial stress profile: the midpoints of
    the jumps 0 -> sigma_1 and sigma_1 -> sigma_2 of the exact solution `exact`."""
    xc, mean = binned(x, sigma, dx)
    s0, s1, s2 = exact.sigma
    return crossing(xc, mean, 0.5 * (s0 + s1)), crossing(xc, mean, 0.5 * (s1 + s2))


def piston_measures(sol, problem):
    """The piston's errors: the waves' speeds and the plateaus' stresses relative to the
    exact ones, and L1(sigma_xx) over the bar relative to |sigma_2|."""
    exact = problem.solution
    dx = float(sol.attrs["dx"])
    x, sigma = sol["x"].values, sol["sigma_xx"].values
    t, t_mid = float(sol.attrs["t"]), float(sol.attrs["t_mid"])
    xe, xp = wave_positions(x, sigma, dx, exact)
    up = problem.bar["speed"]
    u1 = (xe - float(sol.attrs["x_precursor_mid"])) / (t - t_mid) + up
    u2 = (xp - float(sol.attrs["x_plastic_mid"])) / (t - t_mid) + up
    xc, mean = binned(x, sigma, dx)
    plastic = (xc > 0.2 * xp) & (xc < 0.8 * xp)
    between = (xc > xp + 0.3 * (xe - xp)) & (xc < xp + 0.7 * (xe - xp))
    s1, s2 = float(np.median(mean[between])), float(np.median(mean[plastic]))
    ref = problem.exact(x, t)["sigma_xx"]
    vol = (sol["m"] / sol["rho"]).values
    l1 = float(np.sum(np.abs(sigma - ref) * vol) / np.sum(vol)) / abs(exact.sigma[2])
    return {"U1": u1, "U2": u2, "U1_error": u1 / exact.U1 - 1.0, "U2_error": u2 / exact.U2 - 1.0,
            "sigma1": s1, "sigma2": s2, "sigma1_error": s1 / exact.sigma[1] - 1.0,
            "sigma2_error": s2 / exact.sigma[2] - 1.0, "L1_sigma": l1, "x_precursor": xe, "x_plastic": xp}


def piston_figure(solutions, problem, path):
    """The axial and deviatoric stress of runs at several resolutions against the exact
    profile (binned across rows in 2D and 3D), with a close view of the precursor."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    exact = problem.solution
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    t = None
    for label, sol in solutions.items():
        dx = float(sol.attrs["dx"])
        t = float(sol.attrs["t"])
        x, mean = binned(sol["x"].values, sol["sigma_xx"].values, dx)
        _, dev = binned(sol["x"].values, sol["s_xx"].values, dx)
        for ax in axes[:2]:
            ax.plot(x * 1e3, mean / 1e9, lw=1.2, label=label)
        axes[2].plot(x * 1e3, dev / 1e9, lw=1.2, label=label)
    xs = np.linspace(0.0, problem.bar["length"], 4001)
    ref = problem.exact(xs, t)
    for ax in axes[:2]:
        ax.plot(xs * 1e3, ref["sigma_xx"] / 1e9, "k--", lw=1.0, label="exact")
        ax.set_ylabel("axial stress sigma_xx (GPa)")
    axes[2].plot(xs * 1e3, ref["s_xx"] / 1e9, "k--", lw=1.0, label="exact")
    axes[2].set_ylabel("deviatoric stress S_xx (GPa)")
    xp, xe = (exact.U2 - exact.up) * t, (exact.U1 - exact.up) * t
    axes[1].set_xlim((xp - 0.3 * (xe - xp)) * 1e3, (xe + 0.6 * (xe - xp)) * 1e3)
    axes[1].set_ylim(1.4 * exact.sigma[1] / 1e9, -0.15 * exact.sigma[1] / 1e9)
    axes[1].set_title("the elastic precursor, closer")
    for ax in axes:
        ax.set_xlabel("x (mm)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{problem.name} at t = {t * 1e6:.2f} us: {problem.bar['speed']:g} m/s piston, "
                 f"HEL {-exact.sigma[1] / 1e9:.3f} GPa, plateau {-exact.sigma[2] / 1e9:.3f} GPa")
    fig.tight_layout()
    _save(fig, path)


def convergence_figure(table, path):
    """The piston's errors against particles per bar length (the speeds' and plateaus' with
    their targets) and L1(sigma) against the time loop's wall time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    for scene in sorted(set(table["scene"].values)):
        rows = table.where(table["scene"] == scene, drop=True)
        n = rows["n"].values
        for metric, marker in (("U1_error", "o"), ("U2_error", "s"), ("sigma1_error", "^"), ("sigma2_error", "v")):
            axes[0].loglog(n, np.maximum(np.abs(rows[metric].values), 1e-6), marker=marker, lw=1,
                           label=f"{scene}: {metric.replace('_error', '')}")
        axes[1].loglog(rows["wall_s"].values, rows["L1_sigma"].values, "o-", label=scene)
    for target, style in ((SPEED_TARGET, ":"), (PLATEAU_TARGET, "--")):
        axes[0].axhline(target, color="grey", ls=style, lw=1)
    axes[0].set_xlabel("particles along the bar, n")
    axes[0].set_ylabel("|relative error| (dotted: 1%, dashed: 2%)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].set_xlabel("time loop wall time (s)")
    axes[1].set_ylabel("L1(sigma_xx) / |sigma_2|")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    fig.suptitle("elastic-plastic piston: U1, U2 the precursor's and plastic wave's speeds; sigma1, sigma2 their "
                 "plateaus")
    fig.tight_layout()
    _save(fig, path)


def zero_crossings(t, y):
    """The times where y changes sign, linearly interpolated, t = 0 first (the tip starts
    at rest height, moving)."""
    k = np.nonzero(np.sign(y[1:]) * np.sign(y[:-1]) < 0)[0]
    return np.concatenate([[t[0]], t[k] + (t[k + 1] - t[k]) * y[k] / (y[k] - y[k + 1])])


def plate_measures(sol):
    """The plate's period (twice the mean time between the tip's zero crossings) against
    the thin-plate one, and how its swing decays: the last full swing's peak over the
    first's (NaN where the run holds fewer than two half periods)."""
    t, y = sol["time"].values, sol["tip_y"].values
    zeros = zero_crossings(t, y)
    period = 2.0 * float(np.mean(np.diff(zeros))) if zeros.size >= 3 else np.nan
    peaks = [float(np.max(np.abs(y[(t >= a) & (t <= b)]))) for a, b in zip(zeros[:-1], zeros[1:])]
    thin = float(sol.attrs["period_thin_plate"])
    return {"period": period, "period_ratio": period / thin, "half_periods": zeros.size - 1,
            "first_peak": peaks[0] if peaks else np.nan,
            "decay": peaks[-1] / peaks[0] if len(peaks) >= 2 else np.nan}


def plate_figure(solutions, problem, path, references=(), scene=None):
    """The tip's deflection against time for runs at several resolutions, beside the
    thin-plate swing (amplitude tip speed / omega at the thin-plate period) and the
    periods of `references` ((label, period) pairs) marked on the time axis; titled by
    the scene's name where it is not the problem's."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(12.5, 4.6))
    for label, sol in solutions.items():
        e = plate_measures(sol)
        ax.plot(sol["time"].values, sol["tip_y"].values * 1e3, lw=1.3,
                label=f"{label}: T = {e['period']:.4f} s ({e['period_ratio']:.3f} T_thin)")
    t = np.linspace(0.0, problem.t_end, 600)
    omega = 2.0 * np.pi / problem.period
    ax.plot(t, problem.tip_speed / omega * np.sin(omega * t) * 1e3, "k--", lw=1.0,
            label=f"thin plate, T_thin = {problem.period:.4f} s")
    for k, (label, period) in enumerate(references):
        ax.axvline(period, color=f"C{k + 6}", ls=":", lw=1.2, label=f"{label}: T = {period:.4f} s")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tip deflection (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"{scene or problem.name}: Gray's plate, tip speed {problem.tip_speed:.3f} m/s; n particles across its "
                 f"{problem.plate['thickness']} m")
    fig.tight_layout()
    _save(fig, path)


def timoshenko(problem):
    """The plate's first period by Timoshenko's beam (reference.beam)."""
    from reference.beam import timoshenko_period
    young, nu = problem.young_poisson
    return timoshenko_period(young, nu, problem.material["rho0"], problem.plate["length"], problem.plate["thickness"])


def period_limit(n, period, plate):
    """T_inf, c, p of a least-squares fit T(n) = T_inf + c n^-p to the periods of the plate
    problem at resolutions n (at least three), and T_inf against its thin-plate and
    Timoshenko periods."""
    from scipy.optimize import curve_fit
    n, period = np.asarray(n, float), np.asarray(period, float)

    def model(x, t_inf, c, p):
        return t_inf + c * x ** -p

    (t_inf, c, p), _ = curve_fit(model, n, period, p0=(period[-1], (period[0] - period[-1]) * n[0], 1.0),
                                 maxfev=20000)
    return {"limit": float(t_inf), "coefficient": float(c), "order": float(p), "n": [int(k) for k in n],
            "thin": plate.period, "limit_ratio": float(t_inf) / plate.period, "timoshenko": timoshenko(plate)}


def rings_figure(solutions, problem, path):
    """The rings at the run's instants (one row a run), coloured by von Mises' stress on
    one scale, with each run's rebound and pieces in its row's title."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = len(solutions)
    views = max(sol.sizes["view"] for sol in solutions.values())
    fig, axes = plt.subplots(rows, views, figsize=(3.0 * views + 1.2, 1.45 * rows + 0.7), squeeze=False,
                             layout="constrained")
    top = max(float(np.percentile(sol["view_q"].values, 99)) for sol in solutions.values())
    span = 2.0 * problem.rings["centre"] + problem.rings["outer"]
    for r, (label, sol) in enumerate(solutions.items()):
        e = rings_measures(sol)
        for k in range(views):
            ax = axes[r, k]
            ax.set_aspect("equal")
            ax.set_xlim(-span, span)
            ax.set_ylim(-1.15 * problem.rings["outer"], 1.15 * problem.rings["outer"])
            ax.set_xticks([])
            ax.set_yticks([])
            if k >= sol.sizes["view"]:
                continue
            dots = ax.scatter(sol["view_x"].values[k], sol["view_y"].values[k], c=sol["view_q"].values[k] / 1e6,
                              s=0.6, cmap="viridis", vmin=0.0, vmax=top / 1e6, rasterized=True)
            ax.set_title(f"t = {float(sol['view_t'].values[k]) * 1e6:.0f} us", fontsize=9)
        axes[r, 0].set_ylabel(f"{label}\nu_end / u_0 = {e['rebound']:.2f}\n{e['fragments']} pieces", fontsize=8)
    fig.colorbar(dots, ax=axes, shrink=0.9, label="von Mises (MPa)")
    fig.suptitle(f"{problem.name}: two rings at {problem.speed:.0f} m/s each (0.059 c0)")
    _save(fig, path)


def rings_measures(sol):
    """The rings' rebound (the left ring's final mean x velocity over its initial one;
    -1 an elastic rebound, 0 stuck), pieces at the end and the least share of a ring its
    largest piece holds, and the total energy's change."""
    u = sol["u_left"].values
    return {"rebound": float(u[-1] / u[0]), "fragments": int(sol.attrs["fragments"]),
            "whole": float(sol.attrs["whole"]),
            "energy_change": float(sol.attrs["energy_change"])}


TAYLOR_LENGTH_TARGET = 0.03  # issue 37: the final length ratio within 3% of the shot's
TAYLOR_FOOT_TARGET = 0.05    # and the foot within 5% of Johnson & Cook's


def taylor_shots(speed):
    """The measured copper shots at this impact speed (reference.experiments)."""
    from reference.experiments import taylor_bar
    return [r for r in taylor_bar() if abs(r["speed"] - speed) < 0.5]


def taylor_measures(sol, problem):
    """The run's final length and foot ratios, each against every shot at its speed
    (the relative differences; NaN where a shot gives no foot), and the kinetic energy
    left."""
    out = {"length_ratio": float(sol.attrs["length_ratio"]), "foot_ratio": float(sol.attrs["foot_ratio"]),
           "kinetic_left": float(sol.attrs["kinetic_left"]), "shots": []}
    for shot in taylor_shots(problem.bar["speed"]):
        out["shots"].append(dict(shot, length_error=out["length_ratio"] / shot["length_ratio"] - 1.0,
                                 foot_error=out["foot_ratio"] / shot["foot_ratio"] - 1.0))
    return out


OUTLINE_HALF_WIDTH = 1.2  # the outline panel's half-width, in bar diameters


def taylor_outline(sol):
    """(height, radius) of a Taylor run's final outline: in layers one spacing high, the
    farthest particle from the axis plus half a spacing, as the bar's side profile."""
    dx = float(sol.attrs["dx"])
    x, r = sol["x"].values, np.hypot(sol["y"].values, sol["z"].values)
    layer = np.floor(x / dx).astype(int)
    layers = np.unique(layer)
    return (layers + 0.5) * dx, np.array([r[layer == k].max() for k in layers]) + 0.5 * dx


def taylor_figure(solutions, problem, path):
    """The length and foot ratios against time for each run, the shots' final values
    beside them, and each run's final outline from the side (height against distance
    from the axis) with the shots' final length and foot."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, side) = plt.subplots(1, 2, figsize=(13.0, 5.2), gridspec_kw={"width_ratios": [1.6, 1.0]})
    for k, (label, sol) in enumerate(solutions.items()):
        t = sol["time"].values * 1e6
        ax.plot(t, sol["length"].values / sol["length"].values[0], color=f"C{k}", label=f"{label}: L / L0")
        ax.plot(t, sol["foot_radius"].values / sol["foot_radius"].values[0], color=f"C{k}", ls="--",
                label=f"{label}: foot D / D0")
    for shot in taylor_shots(problem.bar["speed"]):
        name = shot["dataset"].replace("_", " ")
        ax.axhline(shot["length_ratio"], color="k", lw=0.9, label=f"{name}: Lf / L0 = {shot['length_ratio']:.3f}")
        if np.isfinite(shot["foot_ratio"]):
            ax.axhline(shot["foot_ratio"], color="k", ls="--", lw=0.9,
                       label=f"{name}: Dfoot / D0 = {shot['foot_ratio']:.3f}")
    ax.set_xlabel("t (us)")
    ax.set_ylabel("ratio to the bar at rest")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    for k, (label, sol) in enumerate(solutions.items()):
        height, radius = taylor_outline(sol)
        top = height[-1] + 0.5 * float(sol.attrs["dx"])
        side.plot(np.concatenate([-radius[::-1], [-radius[-1], radius[-1]], radius]) * 1e3,
                  np.concatenate([height[::-1], [top, top], height]) * 1e3, color=f"C{k}", label=label)
    for shot in taylor_shots(problem.bar["speed"]):
        lf = shot["length_ratio"] * problem.bar["length"]
        side.axhline(lf * 1e3, color="k", lw=0.9, label=f"{shot['dataset'].replace('_', ' ')}: Lf")
        if np.isfinite(shot["foot_ratio"]):
            foot = 0.5e3 * shot["foot_ratio"] * problem.bar["diameter"]
            side.plot([-foot, foot], [0.0, 0.0], "kv", ms=7, label="their foot")
    side.set_aspect("equal")
    half = OUTLINE_HALF_WIDTH * problem.bar["diameter"] * 1e3
    side.set_xlim(-half, half)
    side.set_ylim(0.0, None)
    side.set_xlabel("across the bar (mm)")
    side.set_ylabel("height above the anvil (mm)")
    side.set_title(f"the final outline, t = {float(sol['time'].values[-1]) * 1e6:.0f} us", fontsize=9)
    side.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.suptitle(f"{problem.name}: copper at {problem.bar['speed']:g} m/s on a rigid anvil")
    fig.tight_layout()
    _save(fig, path)


def taylor_speed_figure(table, path):
    """Lf / L0 and Dfoot / D0 against the impact speed: the study's Taylor runs at one
    resolution (the `table` rows of solid_study with a speed) beside every shot."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from reference.experiments import taylor_bar

    fig, (length, foot) = plt.subplots(1, 2, figsize=(11.0, 4.4))
    for ax, key in ((length, "length_ratio"), (foot, "foot_ratio")):
        for k, name in enumerate(sorted({s["dataset"] for s in taylor_bar()})):
            shots = [s for s in taylor_bar() if s["dataset"] == name and np.isfinite(s[key])]
            ax.plot([s["speed"] for s in shots], [s[key] for s in shots], ("s", "^")[k % 2], color="k", ls="none",
                    ms=7, mfc="none", label=name.replace("_", " "))
        for n in np.unique(table["n"].values):
            rows = table.where(table["n"] == n, drop=True)
            order = np.argsort(rows["speed"].values)
            ax.plot(rows["speed"].values[order], rows[key].values[order], "o-", label=f"SPH, n = {n}")
        ax.set_xlabel("impact speed (m/s)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    length.set_ylabel("final length over initial, Lf / L0")
    foot.set_ylabel("foot diameter over initial, Dfoot / D0")
    fig.suptitle("copper Taylor bars on a rigid anvil: SPH against the shots")
    fig.tight_layout()
    _save(fig, path)
