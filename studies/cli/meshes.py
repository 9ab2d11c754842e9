"""`sph-verify meshes --out DIR`: the 2D/3D mesh study (studies.run.mesh_study)."""
from studies.io.errors import InputError
from studies.run import mesh_study


def add_parser(sub):
    ms = sub.add_parser("meshes", help="the 2D/3D MUSCL-Hancock mesh on the vortex, Sedov, the 2D Riemann "
                        "problems and Kelvin-Helmholtz")
    ms.add_argument("--out", required=True, help="folder for runs/, meshes.nc, summary.md and the figures")
    ms.add_argument("--plan", choices=tuple(mesh_study.PLANS), default="cpu",
                    help="the cases: cpu (minutes on 2 cores) or card (the issue's sizes) (default: %(default)s)")
    ms.add_argument("--only", nargs="+", metavar="PROBLEM", help="run only these problems of the plan")
    ms.add_argument("--cells", type=int, nargs="+", help="cell counts for every problem run (default: the plan's)")
    ms.add_argument("--backend", choices=("cpu", "cuda"), default="cpu", help="(default: %(default)s)")
    ms.add_argument("--sph", metavar="STUDY.nc", help="an SPH study of one of the plan's problems (sph-verify "
                    "study --out): its error against cost beside the mesh's, in the summary and a figure")
    ms.set_defaults(func=_run)


def _run(args):
    plan = mesh_study.PLANS[args.plan]
    if args.only:
        unknown = [p for p in args.only if p not in plan]
        if unknown:
            raise InputError(f"only = {unknown[0]!r}: not in the plan ({', '.join(plan)})")
        plan = {p: plan[p] for p in args.only}
    if args.cells:
        plan = {p: tuple(args.cells) for p in plan}
    if args.backend == "cuda":
        from sph.engine import cuda_available
        if not cuda_available():
            raise InputError("backend = 'cuda': no CUDA GPU is available on this machine")
    sph = _sph_study(args.sph, plan) if args.sph else None
    records = mesh_study.run(args.out, plan, args.backend)
    for path in mesh_study.report(args.out, records, sph):
        print(f"wrote {path}")


def _sph_study(path, plan):
    from studies.io.solution import read_dataset
    study = read_dataset(path, "sph")
    if not {"L1_rho", "wall_s"} <= set(study.data_vars) or "density" not in study.dims:
        raise InputError(f"sph = {path!r}: not an SPH study over resolution and density (no L1_rho, wall_s)")
    if study.attrs.get("problem") not in plan:
        raise InputError(f"sph = {path!r}: its problem {study.attrs.get('problem')!r} is not in the plan")
    return study
