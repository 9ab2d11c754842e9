"""`sph-verify study FILE.toml` and `sph-verify plot DATASET.nc`."""
from pathlib import Path

from studies.io.errors import InputError


def add_parsers(sub):
    st = sub.add_parser("study", help="run a study: a problem and a sweep over method axes")
    st.add_argument("file", help="study TOML (e.g. studies/sod_seed.toml)")
    st.add_argument("--backend", default="auto", help="auto | cpu | cuda, for the SPH cases (default: %(default)s)")
    st.add_argument("--executor", choices=("local", "dask"), default="local",
                    help="run the cases in this process, or as tasks on a Dask cluster (default: %(default)s)")
    st.add_argument("--scheduler", help="address of a running dask scheduler (with --executor dask)")
    st.add_argument("--workers", type=int, help="LocalCluster workers (default: one per GPU, else 2)")
    st.add_argument("--out", default="study-out",
                    help="folder for the dataset, the case store, the plots (default: %(default)s)")
    st.add_argument("--no-plots", action="store_true", help="write the dataset only, no figures")
    st.add_argument("--no-batch", action="store_true",
                    help="on the GPU, run SPH cases one by one instead of in shared batches")
    st.set_defaults(func=_study)
    mx = sub.add_parser("matrix", help="run a stability matrix: hard problems x methods")
    mx.add_argument("file", help="matrix TOML (e.g. studies/hard_cases.toml)")
    mx.add_argument("--backend", default="auto", help="auto | cpu | cuda, for the SPH cases (default: %(default)s)")
    mx.add_argument("--out", default="matrix-out",
                    help="folder for the dataset, the case store, the figure (default: %(default)s)")
    mx.set_defaults(func=_matrix)
    pl = sub.add_parser("plot", help="draw a study dataset's convergence, speed-error and profile figures, "
                                     "or runs' profiles against the exact solution")
    pl.add_argument("dataset", help="a study dataset (netCDF) that `sph-verify study` wrote, or a run's Solution")
    pl.add_argument("more", nargs="*", metavar="RUN",
                    help="more runs' Solutions of the same problem, drawn on the same figure (a mesh beside particles)")
    pl.add_argument("--out", help="folder for the PNGs (default: beside the dataset)")
    pl.set_defaults(func=_plot)


def _study(args):
    from studies.run import runner, study
    if args.backend not in ("auto", "cpu", "cuda"):
        raise InputError(f"backend = {args.backend!r}: must be one of auto, cpu, cuda")
    if args.backend == "cuda":
        _require_gpu()
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler: needs --executor dask")
    if args.workers is not None and args.workers < 1:
        raise InputError(f"workers = {args.workers}: must be >= 1")
    s = study.load(args.file)
    ds, path = runner.run(s, args.out, backend=args.backend, executor=args.executor,
                          scheduler=args.scheduler, workers=args.workers, batched=not args.no_batch)
    print(runner.summary(ds))
    print(f"wrote {path}")
    if not args.no_plots:
        from studies.report import study_plots
        for p in study_plots.plot_all(path, args.out):
            print(f"wrote {p}")


def _matrix(args):
    from studies.run import matrix
    if args.backend not in ("auto", "cpu", "cuda"):
        raise InputError(f"backend = {args.backend!r}: must be one of auto, cpu, cuda")
    if args.backend == "cuda":
        _require_gpu()
    m = matrix.load(args.file)
    ds, path = matrix.run(m, args.out, backend=args.backend)
    print(matrix.table(ds))
    print(f"wrote {path}")
    figure = matrix.plot(ds, Path(args.out) / f"{m['name']}.png")
    print(f"wrote {figure}")


def _require_gpu():
    from sph.engine import cuda_available
    if not cuda_available():
        raise InputError("backend = 'cuda': no CUDA GPU is available on this machine")


def _plot(args):
    from studies.report import study_plots
    path = Path(args.dataset)
    if not path.exists():
        raise InputError(f"dataset = {args.dataset!r}: no such file")
    import xarray as xr
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            is_study = "resolution" in ds.dims and "study" in ds.attrs
            is_run = "solver" in ds.attrs and "problem" in ds.attrs
    except (OSError, ValueError) as err:
        raise InputError(f"dataset = {args.dataset!r}: not a netCDF dataset ({type(err).__name__})") from None
    if is_run and not is_study:
        print(f"wrote {_plot_run([path] + [Path(p) for p in args.more], args.out)}")
        return
    if args.more:
        raise InputError(f"more = {args.more!r}: more files go with a run's Solution, not a study dataset")
    if not is_study:
        raise InputError(f"dataset = {args.dataset!r}: neither a study dataset (no resolution axis) "
                         "nor a run's Solution (no solver and problem attributes)")
    for p in study_plots.plot_all(path, args.out):
        print(f"wrote {p}")


def _plot_run(paths, out):
    """Runs' profiles against the exact solution, as `run --plot` draws one, from their
    netCDF files (a card's run brought back, thinned or whole; a mesh run beside it), all
    of one problem, on one figure named after them."""
    import json
    from studies.cli.render import open_run
    from studies.report import plots
    runs, problem = {}, None
    for path in paths:
        sol, this = open_run(path)
        if problem is not None and this.name != problem.name:
            raise InputError(f"run = {str(path)!r}: a run of {this.name}, not of {problem.name} as {paths[0]}")
        problem = this
        method = json.loads(sol.attrs["method"]) if sol.attrs["solver"] == "sph" else {}
        n = sol.attrs.get("n_particles", sol.sizes["x"])
        label = f"{sol.attrs['solver']}, {n} {'particles' if sol.attrs['solver'] == 'sph' else 'cells'}"
        if "n" in method and problem.dim > 1:
            label += f" ({method['n']} along x)"
        if "thinned_from" in sol.attrs:
            label += f", {sol.sizes['x']} shown"
        runs[label] = plots.solution_profile(sol, problem)
    target = Path(out or paths[0].parent) / f"{'_'.join(p.stem for p in paths)}.png"
    return plots.profiles(runs, problem, sol.attrs["t"], problem.window, target)
