"""Gray's plate by total-Lagrangian SPH, a numpy prototype beside the engine's updated
Lagrangian one: is the long period a property of the formulation?

Each particle's neighbours and kernel gradients are those of the undeformed lattice.
The deformation gradient F_i = sum_j V_j (x_j - x_i) (x) G_ij is exact at every particle
(surface rows included) for linear fields with order 1, G_ij = L_i^-T grad_i W(X_i - X_j),
L_i = sum_j V_j (X_j - X_i) (x) grad_i W; for quadratic fields with order 2, G_ij the
linear part of a kernel-weighted least-squares fit of x_j - x_i on X_j - X_i and its
quadratic monomials (a bending's displacement is quadratic). Saint Venant-Kirchhoff's
stress (plane strain: the 3D lambda and mu, as the thin-plate formula's 1 - nu^2 assumes),
P = F S, and the forces from the discrete strain energy's variation, so momentum and
energy are conserved by construction: f_i = V_i sum_j V_j (P_i G_ij - P_j G_ji). No
artificial viscosity, stress or hourglass term; the clamp's particles held. The problem
(geometry, material, mode, periods) is the catalogue's plate-2d.

    PYTHONPATH=. python3 -m probes.plate_tlsph [--n 6 8 10 12] [--order 1 2] [--eta H ...] [--length L] [--t-end T] [--out DIR]

prints, for each order and n, the period from the tip's zero crossings against the thin-plate and
Timoshenko periods, the tip's first peak against the thin-plate swing, and the energy
drift; the limit of a fit T_inf + c n^-p where there are three resolutions or more; with
--out, the rows as JSON and a figure of the periods against n."""
import argparse
import dataclasses
import json
import math
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from studies import problems
from studies.io.atomic import check_writable, replacing, write_text
from studies.io.errors import InputError, script
from studies.report.solid import period_limit, timoshenko, zero_crossings

SIGMA_2D = 7.0 / (4.0 * math.pi)  # Wendland C2's normalisation in 2D, support 2h
# h / dx by order: PySPH's 1.3 for this plate; the quadratic fit's 5 unknowns want more
# neighbours at a corner than 1.3 gives (a corner particle has 7 within 2 h = 2.6 dx, 8
# with a nonzero weight within 3 dx)
ETA = {1: 1.3, 2: 1.5}


def kernel_gradient(dx_vec, r, h):
    """grad_i W(X_i - X_j) of Wendland C2 (2D), dx_vec = X_i - X_j (2, pairs)."""
    q = r / h
    dwdr = SIGMA_2D / h**3 * (-5.0 * q * (1.0 - 0.5 * q) ** 3)
    return dwdr / np.where(r > 0, r, 1.0) * dx_vec


def setup(plate, n, eta, order):
    """The lattice X (clamp included), the clamp's particles, dx, a particle's volume, the directed pairs (i, j)
    within the support in X, and the gradient weights G_ij with F_i = sum_j V (x_j - x_i)
    (x) G_ij: order 1, the kernel gradient corrected to be exact for linear fields; order
    2, the linear part of a least-squares fit of x_j - x_i on X_j - X_i and its quadratic
    monomials, kernel-weighted (exact for quadratic fields, a bending's among them)."""
    lattice = plate.lattice({"n": n, "domain": None})
    X, dx = np.vstack([lattice.x, lattice.transverse]), plate.spacing(n)
    h, vol = eta * dx, dx * dx
    pairs = cKDTree(X.T).query_pairs(2.0 * h, output_type="ndarray")
    i = np.concatenate([pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([pairs[:, 1], pairs[:, 0]])
    # directed pair k's reverse (j, i): the other half of the list
    reverse = np.concatenate([np.arange(len(pairs)) + len(pairs), np.arange(len(pairs))])
    d = X[:, i] - X[:, j]
    r = np.sqrt((d * d).sum(0))
    if order == 1:
        grad = kernel_gradient(d, r, h)
        # L_i[a, b] = sum_j V (X_j - X_i)_a grad_b
        L = np.zeros((X.shape[1], 2, 2))
        np.add.at(L, i, vol * np.einsum("ap,bp->pab", -d, grad))
        G = np.einsum("pba,bp->ap", np.linalg.inv(L)[i], grad)  # L_i^-T grad
    else:
        q = r / h
        w = SIGMA_2D / h**2 * (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)
        e = -d / h  # (X_j - X_i) / h: the fit's monomials scaled to order one
        basis = np.array([e[0], e[1], e[0] ** 2, e[0] * e[1], e[1] ** 2])
        M = np.zeros((X.shape[1], 5, 5))
        np.add.at(M, i, vol * w[:, None, None] * np.einsum("ap,bp->pab", basis, basis))
        coef = np.einsum("pab,bp->ap", np.linalg.inv(M)[i], basis) * w  # M_i^-1 p_ij w_ij
        G = coef[:2] / h
    return X, lattice.frozen, dx, vol, i, j, G, G[:, reverse]


def run(plate, n, eta, order, t_end, cfl=0.3):
    young, nu = plate.young_poisson
    rho0 = plate.material["rho0"]
    lam, mu = young * nu / ((1 + nu) * (1 - 2 * nu)), young / (2 * (1 + nu))
    X, held, dx, vol, i, j, G, G_back = setup(plate, n, eta, order)
    count = X.shape[1]
    x = X.copy()
    v = np.vstack([np.zeros(count), plate.tip_speed * plate.mode(X[0])])
    v[:, held] = 0.0
    tip = X[0] > plate.plate["length"] - dx
    mass = rho0 * vol
    dt = cfl * dx / math.sqrt((lam + 2 * mu) / rho0)
    eye = np.eye(2)

    def strain(x):
        """F, Green-Lagrange's E and its trace at each particle."""
        F = np.zeros((count, 2, 2))
        np.add.at(F, i, vol * np.einsum("ap,bp->pab", x[:, j] - x[:, i], G))
        E = 0.5 * (np.einsum("pca,pcb->pab", F, F) - eye)
        return F, E, E[:, 0, 0] + E[:, 1, 1]

    def forces(x):
        F, E, tr = strain(x)
        P = np.einsum("pac,pcb->pab", F, lam * tr[:, None, None] * eye + 2 * mu * E)
        pair = vol * vol * (np.einsum("pab,bp->ap", P[i], G) - np.einsum("pab,bp->ap", P[j], G_back))
        f = np.zeros((2, count))
        np.add.at(f.T, i, pair.T)
        return f

    def energy(x, v):
        _, E, tr = strain(x)
        return 0.5 * mass * float(np.sum(v * v)) + vol * float(
            np.sum(0.5 * lam * tr**2 + mu * np.einsum("pab,pab->p", E, E)))

    times, heights = [0.0], [float(np.mean(x[1, tip]))]
    f = forces(x)
    start_energy = energy(x, v)
    steps = int(math.ceil(t_end / dt))
    wall = time.perf_counter()
    for step in range(1, steps + 1):
        v[:, ~held] += 0.5 * dt * f[:, ~held] / mass
        x[:, ~held] += dt * v[:, ~held]
        f = forces(x)
        v[:, ~held] += 0.5 * dt * f[:, ~held] / mass
        if step % 20 == 0 or step == steps:
            times.append(step * dt)
            heights.append(float(np.mean(x[1, tip])))
    end_energy = energy(x, v)
    t, y = np.array(times), np.array(heights) - heights[0]
    zeros = zero_crossings(t, y)
    period = 2.0 * float(np.mean(np.diff(zeros))) if zeros.size >= 3 else math.nan
    first = zeros[1] if zeros.size >= 2 else t[-1]
    return {"n": n, "particles": count, "steps": steps, "wall_s": time.perf_counter() - wall, "period": period,
            "half_periods": zeros.size - 1, "peak": float(np.max(np.abs(y[t <= first]))),
            "energy_drift": (end_energy - start_energy) / start_energy}


def figure(rows, plate, timo, path):
    """T / T_thin against n, a line for each order, beside Timoshenko's period and the
    issue's 3% band."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 4.4))
    thin = plate.period
    for order in sorted({r["order"] for r in rows}):
        mine = [r for r in rows if r["order"] == order]
        ax.plot([r["n"] for r in mine], [r["period"] / thin for r in mine], "o-",
                label=f"total-Lagrangian SPH, F exact for {'linear' if order == 1 else 'quadratic'} fields, "
                      f"h = {mine[0]['eta']} dx")
    ax.axhline(timo / thin, color="k", ls="--", lw=1.0, label=f"Timoshenko, {timo / thin:.4f} T_thin")
    ax.axhspan(0.97, 1.03, color="0.85", zorder=0, label="within 3% of the thin-plate period")
    ax.set_xlabel("particles across the thickness, n")
    ax.set_ylabel("period / thin-plate period")
    ax.set_title(f"Gray's plate (plate-2d, {plate.plate['length']} m long) by total-Lagrangian SPH: "
                 "the first period", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with replacing(path) as tmp:
        fig.savefig(tmp, dpi=130)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(prog="python -m probes.plate_tlsph", description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, nargs="+", default=[6, 8, 10, 12], help="particles across the thickness")
    parser.add_argument("--eta", type=float, nargs="+", default=None,
                        help="h / dx, one for each order (default 1.3 for order 1, 1.5 for order 2)")
    parser.add_argument("--order", type=int, nargs="+", choices=(1, 2), default=[1],
                        help="the deformation gradient exact for linear (1) or quadratic (2) fields")
    parser.add_argument("--t-end", type=float, default=None,
                        help="simulated time, s (default 1.2 thin-plate periods, 0.305 s for the scene's plate)")
    parser.add_argument("--length", type=float, default=None,
                        help="the free length, m (default the scene's 0.2; the clamp and thickness stay)")
    parser.add_argument("--out", help="a folder for plate-tlsph.json and plate-tlsph.png")
    args = parser.parse_args(argv)
    for n in args.n:
        if n < 2:
            raise InputError(f"--n {n}: the plate needs at least 2 particles across")
    etas = args.eta or [ETA[order] for order in args.order]
    if len(etas) != len(args.order):
        raise InputError(f"--eta {etas}: give one h / dx for each of --order {args.order}")
    for eta in etas:
        if not 1.0 <= eta <= 2.0:
            raise InputError(f"--eta {eta}: h / dx must be in [1, 2]")
    if args.out:
        check_writable(Path(args.out) / "plate-tlsph.json", "--out")
    plate = problems.load("plate-2d")
    if args.length is not None:
        if args.length <= 0:
            raise InputError(f"--length {args.length}: must be positive")
        plate = dataclasses.replace(plate, plate={**plate.plate, "length": args.length})
    for n in args.n:  # the lattice's own checks, before the first run
        plate.lattice({"n": n, "domain": None})
    t_end = args.t_end if args.t_end is not None else 1.2 * plate.period
    if t_end <= 0:
        raise InputError(f"--t-end {t_end}: must be positive")
    thin, timo = plate.period, timoshenko(plate)
    swing = plate.tip_speed * plate.period / (2 * math.pi)
    print(f"plate-2d ({plate.plate['length']} m long) by total-Lagrangian SPH: T_thin {thin:.5f} s, Timoshenko {timo:.5f} s "
          f"({timo / thin:.4f} T_thin); thin-plate swing {swing * 1e3:.3f} mm")
    print(f"{'order':>5} {'h/dx':>5} {'n':>3} {'particles':>9} {'steps':>7} {'wall s':>7} {'T / T_thin':>10} "
          f"{'T / T_Tim':>9} {'peak / swing':>12} {'energy drift':>12}")
    rows, fits = [], []
    for order, eta in zip(args.order, etas):
        mine = []
        for n in args.n:
            r = dict(run(plate, n, eta, order, t_end), order=order, eta=eta)
            mine.append(r)
            print(f"{order:5d} {eta:5.2f} {n:3d} {r['particles']:9d} {r['steps']:7d} {r['wall_s']:7.1f} "
                  f"{r['period'] / thin:10.4f} {r['period'] / timo:9.4f} {r['peak'] / swing:12.4f} "
                  f"{r['energy_drift']:12.2e}", flush=True)
        rows += mine
        good = [r for r in mine if math.isfinite(r["period"])]
        if len(good) >= 3:
            fit = dict(period_limit([r["n"] for r in good], [r["period"] for r in good], plate),
                       gradient_order=order, eta=eta)
            fits.append(fit)
            print(f"order {order}: fit T_inf + c n^-p: T_inf = {fit['limit']:.5f} s = {fit['limit_ratio']:.4f} "
                  f"T_thin = {fit['limit'] / timo:.4f} T_Tim, p = {fit['order']:.2f}")
    if args.out:
        out = Path(args.out)
        write_text(out / "plate-tlsph.json", json.dumps({"thin_plate": thin, "timoshenko": timo,
                                                         "t_end": t_end, "length": plate.plate["length"], "runs": rows, "fits": fits}, indent=1))
        figure(rows, plate, timo, out / "plate-tlsph.png")
        print(f"wrote {out / 'plate-tlsph.json'} and {out / 'plate-tlsph.png'}")


if __name__ == "__main__":
    script(main)
