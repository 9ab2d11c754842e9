"""`sph-verify liquids --out DIR`: the liquid study (studies.run.liquid_study)."""
from studies.run import liquid_study
from studies.run.resume import plan_for

SCENES = {**liquid_study.PLAN, **liquid_study.MORE}


def add_parser(sub):
    lq = sub.add_parser("liquids", help="the hydrostatic tank and the dam breaks against their references")
    lq.add_argument("--out", required=True, help="folder for runs/, liquids.nc, summary.md and the figures")
    lq.add_argument("--scenes", nargs="+", choices=list(SCENES), default=list(liquid_study.PLAN),
                    help="the scenes (default: the 2D ones and the tank; spheric-test2, the 3D dam break, "
                    "when named)")
    lq.add_argument("--n", type=int, nargs="+", help="particle counts across the column for every scene "
                    "(default: each scene's H/40, H/80, H/160; spheric-test2's n = 29, 38, 58)")
    lq.add_argument("--density", nargs="+", choices=liquid_study.DENSITIES, default=list(liquid_study.DENSITIES),
                    help="density methods: continuity (Molteni & Colagrossi's diffusion), renormalised "
                    "(continuity with Antuono et al.'s diffusion), summation (default: all three; the first "
                    "named at every resolution, the others at the middle one)")
    lq.add_argument("--backend", default="auto", help="auto | cpu | cuda (default: %(default)s)")
    lq.set_defaults(func=_run)


def _run(args):
    plan = plan_for(args.n, {name: SCENES[name] for name in args.scenes})
    table = liquid_study.run(args.out, plan, tuple(args.density), args.backend, stream=lambda line: print(line, flush=True))
    print(liquid_study.markdown(table), end="")
