"""`sph-verify solids --out DIR`: the solid study (studies.run.solid_study)."""
from studies.run import solid_study
from studies.run.resume import plan_for


def add_parser(sub):
    sd = sub.add_parser("solids", help="the solids: the elastic-plastic piston against its exact "
                        "solution, Gray's plate and rings, the copper Taylor bar against the shots")
    sd.add_argument("--out", required=True, help="folder for runs/, solids.nc, summary.md and the figures")
    sd.add_argument("--n", type=int, nargs="+", help="n for every scene, in place of each scene's own "
                    "(the piston's 100 to 3200 along the bar, the plate's 6 to 12 across, ...)")
    sd.add_argument("--backend", default="auto", help="auto | cpu | cuda (default: %(default)s)")
    sd.set_defaults(func=_run)


def _run(args):
    table = solid_study.run(args.out, plan_for(args.n, solid_study.PLAN), args.backend,
                            stream=lambda line: print(line, flush=True))
    print(solid_study.markdown(table), end="")
