"""`sph-verify solids --out DIR`: the solid study (studies.run.solid_study)."""
from studies.run import solid_study
from studies.run.resume import plan_for


def add_parser(sub):
    sd = sub.add_parser("solids", help="the elastic-plastic piston (1D, 2D) against its exact solution")
    sd.add_argument("--out", required=True, help="folder for runs/, solids.nc, summary.md and the figures")
    sd.add_argument("--n", type=int, nargs="+", help="particle counts along the bar for every scene "
                    "(default: 100 to 3200 in 1D, 200 to 800 in 2D)")
    sd.add_argument("--backend", default="auto", help="auto | cpu | cuda (default: %(default)s)")
    sd.set_defaults(func=_run)


def _run(args):
    table = solid_study.run(args.out, plan_for(args.n, solid_study.PLAN), args.backend)
    print(solid_study.markdown(table), end="")
