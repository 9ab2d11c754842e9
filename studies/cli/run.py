"""`sph-verify run SCENE`: one SPH run, its Solution, L1 errors, plot and snapshots. With
--out, a run stopped by a signal (a time limit, Ctrl-C) leaves a checkpoint beside it
(NAME.keep, also one every KEEP_EVERY seconds) and the same command goes on from there;
not where the run's frames are the output (--snapshots, --animate)."""
import contextlib
import sys
from pathlib import Path

from studies.run import particles
from studies import scenes
from studies.io.errors import InputError
from studies.run.resume import KEEP_EVERY, Keep, Pace


def add_parser(sub, output_args, report):
    run = sub.add_parser("run", help="run the SPH engine on a scene")
    run.add_argument("scene", help="scene file or name (studies/scenes), or any catalog problem")
    run.add_argument("--density", choices=("summation", "continuity"),
                     help="density method (default: the scene's)")
    run.add_argument("--n", type=int, help="particle count (default: the scene's)")
    run.add_argument("--backend", default="auto", help="auto | cpu | cuda (default: %(default)s)")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help=f"override a method key: {', '.join(scenes.DEFAULTS)}")
    run.add_argument("--snapshots", type=int, default=0, metavar="K",
                     help="write K snapshots as a time series next to --out (--series)")
    run.add_argument("--series", choices=("xdmf", "pvd"), default="xdmf",
                     help="the snapshots' format: XDMF + HDF5, or a PVD collection of VTU files (default: %(default)s)")
    run.add_argument("--animate", metavar="GIF",
                     help="animate summation and continuity density side by side against the exact solution")
    run.add_argument("--map", metavar="PNG",
                     help="draw a 2D or 3D run's fields over the plane and their error against the exact solution")
    run.add_argument("--render", metavar="PNG", help="draw a 2D or 3D run's particles coloured by density (pyvista)")
    output_args(run)
    run.set_defaults(func=lambda args: _run(args, report))


def _run(args, report):
    if args.snapshots and not args.out:
        raise InputError("--snapshots: needs --out (the series is written beside it)")
    overrides = scenes.parse_set(args.set)
    if args.n is not None:
        overrides["n"] = args.n
    problem, method = scenes.method_for(args.scene, overrides)
    if args.density:
        method = scenes.with_density(method, args.density)
    for flag in ("map", "render"):
        if getattr(args, flag) and problem.dim == 1:
            raise InputError(f"--{flag}: needs a 2D or 3D problem; {problem.name} has dim = 1")
    keep = None
    if args.out and not (args.snapshots or args.animate):
        keep = Keep(Path(args.out).with_suffix(".keep"), (args.scene, scenes.effective(method)), KEEP_EVERY,
                    lambda line: print(line, file=sys.stderr, flush=True))
    with keep.listening() if keep else contextlib.nullcontext():
        if problem.kind == "liquid":
            code = _run_liquid(problem, method, args, keep)
        elif problem.kind in ("piston", "plate", "rings", "taylor"):
            code = _run_solid(problem, method, args, keep)
        else:
            code = _run_gas(problem, method, args, report, keep)
    if keep:  # the run and its outputs are done
        keep.path.unlink(missing_ok=True)
    return code


def _run_gas(problem, method, args, report, keep):
    if args.animate:
        if Path(args.animate).suffix.lower() != ".gif":
            raise InputError(f"--animate = {args.animate!r}: the animation is a GIF (name it NAME.gif)")
        from studies.report import animate
        animate.side_by_side(problem, method, args.backend, args.animate)
        print(f"wrote {args.animate}")
        return
    from sph.engine import SimulationError
    try:
        sol, result = particles.run_sph(problem, method, backend=args.backend,
                                        snapshots=args.snapshots, on_pace=_pace(problem), keep=keep)
    except SimulationError as err:
        if args.out:
            from studies.io.solution import write_netcdf
            last = particles.to_solution({"state": err.state, "t": err.t, "steps": err.steps,
                                          "wall_s": float("nan"), "backend": args.backend,
                                          "device": "", "compile_s": float("nan"), "loop": "", "resumes": 0},
                                         problem, method, scenes.build(problem, method))
            write_netcdf(last.assign_attrs(status=f"failed: {err}"), args.out)
            print(f"wrote the last good state (t = {err.t:.6g}) to {args.out}")
        raise FloatingPointError(str(err)) from None
    density = scenes.density_of(method)
    print(f"backend: {result['backend']} ({result['device']}), JIT {result['compile_s']:.2f} s")
    variant = Path(args.scene).stem  # a shipped scene, a scene file or a problem with the default method
    code = report(sol, problem, args, f"{variant} (sph, {density} density), {sol.attrs['n_fluid']} particles")
    if args.snapshots:
        from studies.report import snapshots
        write = snapshots.write_pvd if args.series == "pvd" else snapshots.write_xdmf
        path = write(result["frames"] + [dict(result["state"], t=result["t"])], problem, method["terms"], args.out)
        print(f"wrote {path}")
    return code


def _pace(problem):
    """A long run's progress lines, on stderr."""
    return Pace(problem.name, lambda line: print(line, file=sys.stderr, flush=True))


# a liquid run's animation: every 8th of its probe samples (studies.run.liquid.FRAMES), 50
ANIMATION_EVERY = 8
# and the frames nearest this many evenly spaced times, t = 0 and t_end among them, side by side
STRIP = 4


def _run_liquid(problem, method, args, keep):
    """A liquid scene: its probes against their references, the figure of them (--plot)."""
    if args.map:
        raise InputError(f"--map: not for a liquid scene ({problem.name}); --render draws its particles")
    if args.animate and Path(args.animate).suffix.lower() != ".gif":
        raise InputError(f"--animate = {args.animate!r}: the animation is a GIF (name it NAME.gif)")
    if args.snapshots:
        raise InputError(f"--snapshots: not for a liquid scene ({problem.name}); its probes are series in --out")
    from sph.engine import SimulationError
    from studies.report import liquid as report
    from studies.run.liquid import run_liquid
    film = None
    if args.animate:
        from studies.report.animate import LiquidFilm
        film = LiquidFilm(problem, every=ANIMATION_EVERY)
    try:
        sol, result = run_liquid(problem, method, backend=args.backend, on_frame=film and film.take,
                                 pace=_pace(problem), keep=keep)
    except SimulationError as err:
        raise FloatingPointError(str(err)) from None
    if film:
        print(f"wrote {film.save_gif(args.animate)}")
        strip = Path(args.animate).with_name(Path(args.animate).stem + "_strip.png")
        times = [problem.t_end * k / (STRIP - 1) for k in range(STRIP)]
        print(f"wrote {film.save_strip(strip, times)}")
    print(f"backend: {result['backend']} ({result['device']}), JIT {result['compile_s']:.2f} s")
    print(f"{problem.name}: {sol.attrs['n_fluid']} particles (n = {method['n']}, {scenes.density_of(method)} density), "
          f"steps={sol.attrs['steps']}, time loop {sol.attrs['wall_s']:.2f} s")
    print(report.summary(sol, problem))
    if args.plot:
        label = f"sph, n = {method['n']}"
        print(f"wrote {report.figure({label: sol}, problem, args.plot)}")
    if args.out:
        from studies.io.solution import write_netcdf
        print(f"wrote {write_netcdf(sol, args.out)}")
    if args.render:
        from studies.cli.render import draw
        return draw(sol, problem, "p", args.render)


def _run_solid(problem, method, args, keep):
    """A solid scene: its measures against its reference (the piston's exact waves, the
    plate's periods, the rings' rebound and pieces), the figure of them (--plot)."""
    for flag in ("map", "render", "animate", "snapshots"):
        if getattr(args, flag):
            raise InputError(f"--{flag}: not for a solid scene ({problem.name}); --plot draws it, --out keeps it")
    from sph.engine import SimulationError
    from studies.report import solid as report
    from studies.run.solid import run_piston, run_plate, run_rings, run_taylor
    runner = {"plate": run_plate, "rings": run_rings, "piston": run_piston, "taylor": run_taylor}[problem.kind]
    try:
        sol, result = runner(problem, method, backend=args.backend, pace=_pace(problem), keep=keep)
    except SimulationError as err:
        raise FloatingPointError(str(err)) from None
    print(f"backend: {result['backend']} ({result['device']}), JIT {result['compile_s']:.2f} s")
    scene = Path(args.scene).stem
    print(f"{scene}: {sol.attrs['n_fluid']} particles (n = {method['n']}), steps={sol.attrs['steps']}, "
          f"time loop {sol.attrs['wall_s']:.2f} s")
    label = f"sph, n = {method['n']}"
    if problem.kind == "rings":
        e = report.rings_measures(sol)
        print(f"the left ring's velocity at the end over the start {e['rebound']:+.3f} (-1: an elastic rebound), "
              f"{e['fragments']} pieces (2: both whole; the least share of a ring in its largest piece "
              f"{e['whole']:.4f}), total energy {e['energy_change']:+.1%}")
        if args.plot:
            report.rings_figure({label: sol}, problem, args.plot)
    elif problem.kind == "taylor":
        e = report.taylor_measures(sol, problem)
        print(f"final length {e['length_ratio']:.3f} L0, foot {e['foot_ratio']:.3f} D0 (kinetic energy left "
              f"{e['kinetic_left']:.1e} of the impact's)")
        for shot in e["shots"]:
            foot = (f", foot {shot['foot_error']:+.1%} from its {shot['foot_ratio']:.3f}"
                    if shot["foot_ratio"] == shot["foot_ratio"] else "")  # NaN: the shot gives no foot
            print(f"  {shot['dataset']} at {shot['speed']:g} m/s: length {shot['length_error']:+.1%} from its "
                  f"{shot['length_ratio']:.3f}{foot}")
        if args.plot:
            report.taylor_figure({label: sol}, problem, args.plot)
    elif problem.kind == "plate":
        e = report.plate_measures(sol)
        print(f"period {e['period']:.4f} s over {e['half_periods']} half periods: {e['period_ratio']:.3f} of the "
              f"thin-plate {problem.period:.4f} s (Timoshenko {report.timoshenko(problem):.4f} s); last swing "
              f"over first {e['decay']:.3f}")
        if args.plot:
            report.plate_figure({label: sol}, problem, args.plot, [("Timoshenko", report.timoshenko(problem))],
                                scene=scene)
    else:
        e = report.piston_measures(sol, problem)
        print(f"precursor speed {e['U1_error']:+.2%}, plastic wave {e['U2_error']:+.2%}, HEL stress "
              f"{e['sigma1_error']:+.2%}, plateau {e['sigma2_error']:+.3%} from the exact solution; "
              f"L1(sigma_xx) / abs(sigma_2) = {e['L1_sigma']:.3e}")
        if args.plot:
            report.piston_figure({label: sol}, problem, args.plot)
    if args.plot:
        print(f"wrote {args.plot}")
    if args.out:
        from studies.io.solution import write_netcdf
        print(f"wrote {write_netcdf(sol, args.out)}")
