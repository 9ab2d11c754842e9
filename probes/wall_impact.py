"""A 2D dam break against its far wall, frame by frame: the liquid's kinetic and potential
energy (their sum against the start: what the scheme loses), and near the wall the median
pressure at a probe's height and along the floor, and how far the liquid there stands off
the wall, in spacings.

    python -m probes.wall_impact SCENE N [--probe NAME] [--frames K] [--from T]

SCENE is a liquid scene with probes (dam-break-2d-buchner); T = t sqrt(g / H)."""
import argparse

import numpy as np

from studies import scenes
from studies.run.liquid import run_liquid


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("n", type=int)
    ap.add_argument("--probe", default="P1")
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--from", dest="start", type=float, default=0.0, help="first T to print")
    args = ap.parse_args(argv)
    problem, method = scenes.method_for(args.scene, {"n": args.n})
    probes = getattr(problem, "probes", None) or {}
    if args.probe not in probes:
        ap.error(f"--probe {args.probe!r}: {args.scene} has " + (f"probes {sorted(probes)}" if probes else "no probes"))
    g, H, dx = problem.g, problem.H, problem.spacing(args.n)
    rgh, wall, height = problem.rho0 * g * H, problem.domain[1], problem.probes[args.probe][-1]
    scale = np.sqrt(g / H)
    rows = []

    def frame(f):
        liquid = f["kind"] == 0
        m, v, (x, y), p = f["m"][liquid], f["vel"][:, liquid], f["pos"][:, liquid], f["p"][liquid]
        near = x > wall - 3.0 * dx
        band = near & (np.abs(y - height) < 2.0 * dx)
        floor = near & (y < 0.1 * H)
        rows.append((f["t"] * scale, 0.5 * np.sum(m * np.sum(v * v, axis=0)), g * np.sum(m * y),
                     np.median(p[band]) / rgh if band.any() else np.nan,
                     np.median(p[floor]) / rgh if floor.any() else np.nan,
                     (wall - x[band]).min() / dx if band.any() else np.nan))

    run_liquid(problem, method, backend="cpu", frames=args.frames, on_frame=frame)
    potential0 = rows[0][2]
    print(f"{args.scene}, n = {args.n}: energies relative to the start's potential energy above the floor; "
          f"pressures over rho0 g H within 3 spacings of the wall")
    print(f"{'T':>6} {'kinetic':>8} {'lost':>8} {'p at ' + args.probe:>9} {'p floor':>8} {'off wall':>9}")
    for T, kinetic, potential, p_probe, p_floor, off in rows:
        if T >= args.start:
            lost = (kinetic + potential - potential0) / potential0
            print(f"{T:6.2f} {kinetic / potential0:8.3f} {lost:+8.2%} {p_probe:9.2f} {p_floor:8.2f} {off:9.2f}")


if __name__ == "__main__":
    main()
