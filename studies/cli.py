"""The `sph-verify` command."""
import argparse
import sys

from studies import norms, problems
from studies.atomic import check_writable
from studies.errors import InputError


def _problems(args):
    for name in problems.names():
        p = problems.load(name)
        print(f"{name:20s} {p.kind:13s} t_end={p.t_end:<8g} {p.description}")


def _report_solution(sol, problem, args, label):
    errs = norms.errors(sol, problem)
    print(f"{problem.name}: {label}, steps={sol.attrs['steps']}, time loop {sol.attrs['wall_s']:.4f} s")
    print(norms.format_l1(errs, problem.window))
    if args.plot:
        from studies import plots
        path = plots.profiles({label: plots.solution_profile(sol)}, problem, sol.attrs["t"],
                              problem.window, args.plot)
        print(f"wrote {path}")
    if args.out:
        from studies.solution import write_netcdf
        print(f"wrote {write_netcdf(sol, args.out)}")


def _reference(args):
    from studies import mesh
    problem = problems.load(args.problem)
    if args.backend == "cuda":
        from sph.engine import cuda_available
        if not cuda_available():
            raise InputError("backend = 'cuda': no CUDA GPU is available on this machine")
    sol = mesh.run_reference(problem, args.solver, args.cells, flux=args.flux, limiter=args.limiter,
                             cfl=args.cfl, backend=args.backend)
    where = f", cuda, {sol.attrs['loop']} loop" if "loop" in sol.attrs else ""
    _report_solution(sol, problem, args, f"{args.solver}, {args.cells} cells{where}")


def _bench_mesh(args):
    from studies import bench_mesh
    if any(bench_mesh.RUNS.get(r, ("",))[0] == "cuda" for r in args.run):  # a bad name: bench_mesh says so
        from sph.engine import cuda_available
        if not cuda_available():
            raise InputError(f"run = {args.run!r}: no CUDA GPU is available on this machine")
    ds = bench_mesh.run(args.problem, cells=tuple(args.cells), repeats=args.repeats, runs=tuple(args.run))
    where = ds.attrs["cpu"] + (f", {ds.attrs['device']}" if "device" in ds.attrs else "")
    print(f"{args.problem} to t_end, {args.repeats} repeats, median time loop, {where}")
    print(bench_mesh.table(ds))
    if args.out:
        from studies.solution import write_netcdf
        print(f"wrote {write_netcdf(ds, args.out)}")


def _output_args(parser):
    parser.add_argument("--out", help="write the Solution dataset here (netCDF)")
    parser.add_argument("--plot", metavar="PNG", help="draw rho, v, p, e against the exact solution")


def build_parser():
    parser = argparse.ArgumentParser(prog="sph-verify", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("problems", help="list the problem catalog").set_defaults(func=_problems)
    ref = sub.add_parser("reference", help="run a reference solver on a problem")
    ref.add_argument("problem", help="catalog name or TOML file")
    ref.add_argument("--solver", choices=("exact", "godunov", "muscl", "pde"), default="muscl")
    ref.add_argument("--cells", type=int, default=400)
    ref.add_argument("--flux", choices=("hllc", "exact"), default="hllc")
    ref.add_argument("--limiter", choices=("minmod", "vanleer", "mc"), default="mc")
    ref.add_argument("--cfl", type=float, default=0.9)
    ref.add_argument("--backend", choices=("cpu", "cuda"), default="cpu",
                     help="where Godunov / MUSCL-Hancock run")
    _output_args(ref)
    ref.set_defaults(func=_reference)
    from studies import bench, report, run_cli, seed, study_cli
    run_cli.add_parser(sub, _output_args, _report_solution)
    seed.add_parser(sub)
    study_cli.add_parsers(sub)
    report.add_parser(sub)
    bench.add_parser(sub)
    bm = sub.add_parser("bench-mesh", help="benchmark the finite-volume solver")
    bm.add_argument("problem", nargs="?", default="sod")
    bm.add_argument("--cells", type=int, nargs="+", default=[400, 3200])
    bm.add_argument("--repeats", type=int, default=5)
    bm.add_argument("--run", nargs="+", default=["cpu"], metavar="RUN",
                    help="cpu, cuda (one block up to 16384 cells), cuda-block, cuda-phases")
    bm.add_argument("--out")
    bm.set_defaults(func=_bench_mesh)
    return parser


# the arguments that name something the command writes
OUTPUTS = ("out", "plot", "animate")


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        for field in OUTPUTS:
            if getattr(args, field, None):
                check_writable(getattr(args, field), field)
        code = args.func(args) or 0
    except (InputError, ValueError) as err:  # SceneError and the solvers' input checks too
        print(f"sph-verify: error: {err}", file=sys.stderr)
        return 2
    except FloatingPointError as err:
        print(f"sph-verify: run failed: {err}", file=sys.stderr)
        return 1
    except OSError as err:  # a disk that filled or a folder removed mid-run
        print(f"sph-verify: error: {err}", file=sys.stderr)
        return 1
    return code


if __name__ == "__main__":
    sys.exit(main())
