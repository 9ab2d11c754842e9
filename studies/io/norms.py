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


def blast_front(solution, problem):
    """(shock radius, peak density) of a radial blast from its particles or its radial
    mesh: the density averaged in shells one lattice spacing (or one cell) wide, its peak, and the radius outside the peak
    where the shell average falls to halfway between the peak and the ambient density
    (linear between shells). A smoothed shock is spread over a few h either side of the
    true front; its half-height point sits on it."""
    r, fields = problem.profile(solution)
    rho0 = problem.blast["rho0"]
    if "m" in solution:  # particles: shells one lattice spacing wide
        width = float(np.mean(solution["m"].values / rho0)) ** (1.0 / problem.dim)
    else:  # a radial mesh: its own shells
        width = float(solution.attrs["dx"])
    edges = np.arange(0.0, float(r.max()) + width, width)
    index = np.digitize(r, edges) - 1
    count = np.bincount(index, minlength=edges.size)
    mean = np.bincount(index, weights=fields["rho"], minlength=edges.size) / np.maximum(count, 1)
    centres = edges + 0.5 * width
    filled = count > 0
    centres, mean = centres[filled], mean[filled]
    peak = int(np.argmax(mean))
    half = 0.5 * (mean[peak] + rho0)
    outside = np.nonzero(mean[peak:] < half)[0]
    if not outside.size:
        raise ValueError("blast_front: the density never falls to half its peak outside it")
    k = peak + int(outside[0])
    frac = (mean[k - 1] - half) / (mean[k - 1] - mean[k])
    return float(centres[k - 1] + frac * (centres[k] - centres[k - 1])), float(mean[peak])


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
        front, peak = blast_front(solution, problem)
        return f"shock front r = {front:.4g} (exact {exact:.4g}, {100 * (front / exact - 1):+.2f}%), peak rho {peak:.4g}"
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
