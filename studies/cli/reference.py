"""`sph-verify problems`, `sph-verify scenes` and `sph-verify reference PROBLEM`: the
catalogs, and a reference solver's run of a problem."""
from studies import problems, scenes
from studies.io import norms
from studies.io.errors import InputError


def add_parsers(sub, output_args):
    sub.add_parser("problems", help="list the problem catalog").set_defaults(func=_problems)
    sub.add_parser("scenes", help="list the shipped scenes (a problem plus an SPH method)").set_defaults(
        func=_scenes)
    ref = sub.add_parser("reference", help="run a reference solver on a problem")
    ref.add_argument("problem", help="catalog name or TOML file")
    ref.add_argument("--solver", choices=("exact", "godunov", "muscl", "pde", "radial"), default="muscl",
                     help="exact Riemann / similarity solution, or a mesh solver; radial: a 2D or 3D blast or "
                          "implosion on shells in r (default: %(default)s)")
    ref.add_argument("--cells", type=int, default=400,
                     help="mesh cells along x; a 2D/3D box has as many along each axis (default: %(default)s)")
    ref.add_argument("--flux", choices=("hllc", "exact"), default="hllc",
                     help="Godunov / MUSCL-Hancock interface flux (default: %(default)s)")
    ref.add_argument("--limiter", choices=("minmod", "vanleer", "mc"), default="mc",
                     help="MUSCL-Hancock slope limiter (default: %(default)s)")
    ref.add_argument("--cfl", type=float, default=0.9, help="mesh CFL number (default: %(default)s)")
    ref.add_argument("--backend", choices=("cpu", "cuda"), default="cpu",
                     help="where Godunov / MUSCL-Hancock run (default: %(default)s)")
    ref.add_argument("--map", metavar="PNG", help="a 2D/3D mesh: its density and pressure over the plane")
    ref.add_argument("--image", metavar="VTI", help="a 2D/3D mesh: its cells as VTK image data for ParaView")
    output_args(ref)
    ref.set_defaults(func=_reference)


def _problems(args):
    for name in problems.names():
        p = problems.load(name)
        print(f"{name:20s} {p.kind:13s} {p.dim}D t_end={p.t_end:<8g} {p.description}")


def _scenes(args):
    for name in scenes.names():
        problem, method = scenes.method_for(name)
        extra = [t for t in method["terms"] if t not in ("momentum", "energy", "monaghan-viscosity")]
        print(f"{name:24s} {problem.name:20s} n={method['n']:<6d} {', '.join(extra)}")


def report_solution(sol, problem, args, label):
    """Print a Solution's L1 errors; draw and write it where the arguments ask."""
    print(f"{problem.name}: {label}, steps={sol.attrs['steps']}, time loop {sol.attrs['wall_s']:.4f} s")
    if problem.has_exact:
        print(norms.format_l1(norms.errors(sol, problem), problem.window))
    summary = norms.radial_summary(sol, problem)
    if summary:
        print(summary)
    if "energy_drift" in sol.attrs:
        print(f"energy drift {sol.attrs['energy_drift']:.3e}")
    if args.plot:
        from studies.report import plots
        path = plots.profiles({label: plots.solution_profile(sol, problem)}, problem, sol.attrs["t"],
                              problem.window, args.plot)
        print(f"wrote {path}")
    if getattr(args, "map", None) and not problem.has_exact:
        from studies.report import maps
        print(f"wrote {maps.state_map(sol, problem, args.map)}")
    elif getattr(args, "map", None):
        from studies.report import maps
        print(f"wrote {maps.field_map(sol, problem, args.map)}")
    if args.out:
        from studies.io.solution import write_netcdf
        print(f"wrote {write_netcdf(sol, args.out)}")
    if getattr(args, "image", None):
        from studies.io.image_data import write_vti
        print(f"wrote {write_vti(sol, args.image)}")
    if getattr(args, "render", None):
        from studies.cli.render import draw
        return draw(sol, problem, "rho", args.render)


def _reference(args):
    from studies.run import mesh
    problem = problems.load(args.problem)
    if (args.map or args.image) and not problem.fills_box:
        raise InputError(f"--{'map' if args.map else 'image'}: for a 2D/3D problem on the mesh; {problem.name} "
                         "is solved in 1D")
    if args.plot and not problem.has_exact:
        raise InputError(f"--plot: {problem.name} has no exact solution to draw against; --map draws its fields")
    if args.backend == "cuda":
        from sph.engine import cuda_available
        if not cuda_available():
            raise InputError("backend = 'cuda': no CUDA GPU is available on this machine")
    sol = mesh.run_reference(problem, args.solver, args.cells, flux=args.flux, limiter=args.limiter,
                             cfl=args.cfl, backend=args.backend)
    where = f", cuda, {sol.attrs['loop']} loop" if "loop" in sol.attrs else ""
    report_solution(sol, problem, args, f"{args.solver}, {args.cells} cells{where}")
