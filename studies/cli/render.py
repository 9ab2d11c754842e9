"""`sph-verify render RUN.nc --field rho --out frame.png`: a 2D or 3D run's particles
drawn with pyvista, off screen (studies.report.render)."""
from pathlib import Path
import sys

from studies.io.errors import InputError


def add_parser(sub):
    rp = sub.add_parser("render", help="draw a 2D or 3D run's particles coloured by a field (pyvista)")
    rp.add_argument("run", help="a run's Solution (netCDF, sph-verify run --out)")
    rp.add_argument("--field", default="rho", help="rho, p, e, speed, v, vy, vz, h or m (default: %(default)s)")
    rp.add_argument("--out", help="the PNG (default: beside the run, NAME_FIELD.png)")
    rp.add_argument("--beside", metavar="REF.nc", help="draw this reference of the same problem and time (a mesh "
                    "run: sph-verify reference --out) beside the run, on one colour scale")
    rp.set_defaults(func=_render)


def open_run(path):
    """A run's Solution and its problem from a netCDF file; InputError if it is not one."""
    from studies import problems
    from studies.io.solution import read_dataset
    sol = read_dataset(path, "run")
    if "problem" not in sol.attrs or "solver" not in sol.attrs:
        raise InputError(f"run = {str(path)!r}: not a run's Solution (no solver and problem attributes)")
    return sol, problems.load(sol.attrs["problem"])


def draw(sol, problem, field, out, reference=None):
    """Render (with `reference`, the run beside it), or say in one line why this machine
    cannot (exit 1)."""
    from studies.report import render
    try:
        if reference is None:
            path = render.render(sol, problem, out, field)
        else:
            path = render.beside(sol, reference, problem, out, field)
    except render.Unavailable as err:
        print(f"sph-verify: cannot render: {err}", file=sys.stderr)
        return 1
    print(f"wrote {path}")
    return 0


def _render(args):
    sol, problem = open_run(args.run)
    out = args.out or str(Path(args.run).with_name(f"{Path(args.run).stem}_{args.field}.png"))
    return draw(sol, problem, args.field, out, open_run(args.beside)[0] if args.beside else None)
