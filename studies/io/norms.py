"""The error norms, one definition for particles and cells (DESIGN.md):
L(q) over the points inside the analysis window, weighted by V_i. The window is on the
coordinate the problem's reference depends on: x, or the distance from the centre (a
radial shell) for a radial problem in 2D or 3D, where v is the radial velocity."""
import numpy as np

from studies.io.solution import FIELDS, positions, volumes


def errors(solution, problem, window=None):
    """{'L1': {...}, 'L2': {...}, 'Linf': {...}} of rho, v, p, e against the exact
    solution at the solution's time, over `window` (default: the problem's)."""
    lo, hi = window or problem.window
    x, fields = problem.profile(solution, cut=False)  # x: the distance from the centre for a radial problem
    inside = (x >= lo) & (x <= hi)
    if not inside.any():
        raise ValueError(f"window = [{lo}, {hi}]: contains no points of the solution")
    exact = problem.exact_at(positions(solution)[:, inside], solution.attrs["t"])
    vol = volumes(solution)[inside]
    out = {"L1": {}, "L2": {}, "Linf": {}}
    for q in FIELDS:
        diff = np.abs(fields[q][inside] - exact[q])
        out["L1"][q] = float(np.sum(diff * vol) / np.sum(vol))
        out["L2"][q] = float(np.sqrt(np.sum(diff**2 * vol) / np.sum(vol)))
        out["Linf"][q] = float(np.max(diff))
    return out


def format_l1(errs, window):
    cols = "  ".join(f"{q}={errs['L1'][q]:.4e}" for q in FIELDS)
    return f"L1 on [{window[0]:g}, {window[1]:g}]: {cols}"


def _contact(problem, t):
    from reference import riemann
    star = riemann.star_state(problem.left, problem.right, problem.gamma)
    return problem.x0 + star.v * t, star


def contact_pressure_blip(solution, problem, half_width=0.05):
    """Largest |p - p*| / p* over the points within half_width of the contact: the
    pressure blip standard SPH shows where the initial density jump was."""
    xc, star = _contact(problem, solution.attrs["t"])
    x = solution["x"].values
    near = np.abs(x - xc) <= half_width
    return float(np.max(np.abs(solution["p"].values[near] - star.p)) / star.p)


def contact_oscillation(solution, problem, half_width=0.1):
    """Excess total variation of rho around the contact: TV of the particle density in
    [x_c - w, x_c + w] minus that of the exact solution (the single contact jump), where
    x_c = x0 + v* t. Zero for a monotone profile; the seed's continuity-density spike
    shows as a large excess."""
    xc, _ = _contact(problem, solution.attrs["t"])
    x = solution["x"].values
    inside = (x >= xc - half_width) & (x <= xc + half_width)
    rho = solution["rho"].values[inside]
    exact = problem.exact(np.array([xc - half_width, xc + half_width]), solution.attrs["t"])["rho"]
    return float(np.sum(np.abs(np.diff(rho))) - abs(exact[1] - exact[0]))


def pressure_uniformity(solution, p0):
    """Largest |p / p0 - 1| over the solution: a contact in equilibrium must keep it 0."""
    return float(np.max(np.abs(solution["p"].values / p0 - 1.0)))


def noh_plateau(solution, problem):
    """Mean density between a quarter and three quarters of the way from the collision
    point to the shock (|x - x0| in [t/12, t/4] for gamma 5/3, shock at t/3): the
    post-shock plateau outside the wall-heating zone at the centre. Exact: 4."""
    from reference import riemann
    t = solution.attrs["t"]
    star = riemann.star_state(problem.left, problem.right, problem.gamma)
    rho_in, v_in = problem.right[0], problem.right[1]
    shock = abs(v_in) * rho_in / (star.rho_right - rho_in) * t  # mass balance across the shock
    r = np.abs(solution["x"].values - problem.x0)
    inside = (r >= 0.25 * shock) & (r <= 0.75 * shock)
    return float(np.mean(solution["rho"].values[inside]))


def shells(solution, problem):
    """A radial blast's density averaged in shells one lattice spacing (or one cell)
    wide: (the shells' centres, their means, the width), empty shells left out."""
    r, fields = problem.profile(solution, cut=False)
    rho0 = problem.blast["rho0"]
    if "m" in solution:  # particles: shells one lattice spacing wide
        width = float(np.mean(solution["m"].values / rho0)) ** (1.0 / problem.dim)
    else:  # a mesh: shells one cell wide
        width = float(solution.attrs["dx"])
    index = (r / width).astype(int)
    count = np.bincount(index)
    mean = np.bincount(index, weights=fields["rho"]) / np.maximum(count, 1)
    filled = count > 0
    return (np.arange(count.size) + 0.5)[filled] * width, mean[filled], width


def half_height(centres, means, rho0):
    """(radius, peak) of a blast's shell means: the radius outside the peak where they
    fall to halfway between the peak and the ambient rho0 (linear between shells)."""
    peak = int(np.argmax(means))
    half = 0.5 * (means[peak] + rho0)
    outside = np.nonzero(means[peak:] < half)[0]
    if not outside.size:
        raise ValueError("blast_front: the density never falls to half its peak outside it")
    k = peak + int(outside[0])
    frac = (means[k - 1] - half) / (means[k - 1] - means[k])
    return float(centres[k - 1] + frac * (centres[k] - centres[k - 1])), float(means[peak])


def blast_front(solution, problem):
    """(shock radius, peak density) of a radial blast from its particles or its radial
    mesh: the half-height point of its shell means (`half_height`). It needs no model of
    the profile, but reads a smoothed front outside the true one: behind Sedov's shock the
    density falls steeply, so smoothing lowers the peak more than the foot, and the
    half-height of a lower peak lies further out (the similarity solution smoothed by a
    Gaussian of one cell reads +1.05% at 1/128, two cells +2.8%; docs/results.md).
    `fitted_front` takes that smoothing out."""
    centres, means, _ = shells(solution, problem)
    return half_height(centres, means, problem.blast["rho0"])


FIT_WINDOW = (0.7, 1.3)  # the shells fitted, as fractions of the half-height radius


def fitted_front(centres, means, width, problem, t):
    """(shock radius, spread) of a Sedov blast's shell means (shells `width` wide): the
    similarity profile, stretched to a front at `radius` and smoothed by a Gaussian of
    standard deviation `spread`, fitted by least squares to the shells within FIT_WINDOW of the half-height
    radius. Smoothing moves the fitted radius by < 0.05% where it moves the half-height
    point by percents (tests/unit/test_fitted_front.py); what it cannot take out is a
    front whose shape is not the similarity solution's."""
    from scipy.ndimage import gaussian_filter1d
    from scipy.optimize import least_squares
    from reference import sedov
    b = problem.blast
    exact = sedov.shock_radius(t, b["energy"], b["rho0"], problem.gamma, nu=problem.dim)
    guess, _ = half_height(centres, means, b["rho0"])
    fit = (centres > FIT_WINDOW[0] * guess) & (centres < FIT_WINDOW[1] * guess)
    # the similarity density on a fine grid of r / exact; the Gaussian is planar, which its
    # widths (a few shells at a radius of tens) allow
    step = 1e-4
    lam = np.arange(0.0, 2.0, step)
    profile = sedov.sample(lam * exact, t, b["energy"], b["rho0"], b["p0"], problem.gamma, nu=problem.dim)["rho"]

    def misfit(q):
        radius, spread = q
        smooth = gaussian_filter1d(profile, spread / radius / step, mode="nearest")
        return np.interp(centres[fit] / radius, lam, smooth) - means[fit]

    q = least_squares(misfit, [guess, width], bounds=([0.5 * guess, 1e-3 * width], [1.5 * guess, 0.2 * guess])).x
    return float(q[0]), float(q[1])


def fronts(solution, problem):
    """A Sedov blast's front by both measures, from its shell means (`shells`): a dict of
    the half-height radius `front` and `peak` density (`half_height`), the `fitted`
    radius and its Gaussian's `spread` in shells (`fitted_front`), and the shells'
    `centres`, `means` and `width`."""
    centres, means, width = shells(solution, problem)
    front, peak = half_height(centres, means, problem.blast["rho0"])
    fitted, spread = fitted_front(centres, means, width, problem, solution.attrs["t"])
    return {"front": front, "peak": peak, "fitted": fitted, "spread": spread / width, "centres": centres,
            "means": means, "width": width}


def exact_front(problem, t):
    """The exact shock radius at t of a 2D or 3D radial problem (Sedov's blast front,
    Noh's shock), or None for a problem without one."""
    if problem.kind == "sedov" and problem.dim > 1:
        from reference import sedov
        b = problem.blast
        return float(sedov.shock_radius(t, b["energy"], b["rho0"], problem.gamma, nu=problem.dim))
    if problem.kind == "implosion" and problem.dim > 1:
        return float(problem.shock_radius(t))
    return None


def radial_summary(solution, problem):
    """One line on a 2D or 3D blast's front or an implosion's plateau against the exact
    values, or a shear flow's mode amplitude; None for other problems."""
    if problem.kind == "sedov" and problem.dim > 1:
        exact = exact_front(problem, solution.attrs["t"])
        f = fronts(solution, problem)
        return (f"shock front r = {f['front']:.4g} (exact {exact:.4g}, {100 * (f['front'] / exact - 1):+.2f}%; "
                f"fitted {f['fitted']:.4g}, {100 * (f['fitted'] / exact - 1):+.2f}%, spread over "
                f"{f['spread']:.2f} shells), peak rho {f['peak']:.4g}")
    if problem.kind == "kelvin-helmholtz":
        return f"mode amplitude {problem.mode_amplitude(solution):.4e} (seeded {problem.layers['amplitude']:g})"
    if problem.kind == "implosion":
        from studies.problems.implosion import post_shock_density
        exact = post_shock_density(problem.gamma, problem.dim, problem.stream["rho0"])
        return f"post-shock plateau rho = {implosion_plateau(solution, problem):.4g} (exact {exact:g})"
    return None


def implosion_plateau(solution, problem):
    """Mean density of the particles between a quarter and three quarters of the way from
    the centre to Noh's shock in 2D or 3D: the post-shock plateau outside the wall-heating
    zone at the centre. Exact: ((gamma + 1) / (gamma - 1))^dim, 16 and 64 for gamma 5/3."""
    r, fields = problem.profile(solution)
    shock = problem.shock_radius(solution.attrs["t"])
    inside = (r >= 0.25 * shock) & (r <= 0.75 * shock)
    return float(np.mean(fields["rho"][inside]))
