"""`sph-verify report STUDY.nc --baseline BASE.nc`: the regression verdict and page. Exit
code 0 when nothing regressed, 1 when something did, 2 for bad input."""
from pathlib import Path

from studies.io.solution import read_dataset, write_netcdf
from studies.report import compare as C
from studies.report import page


def add_parser(sub):
    rp = sub.add_parser("report", help="compare a study dataset with its baseline; exit 1 on regression")
    rp.add_argument("study", help="the study dataset (netCDF) of now")
    rp.add_argument("--baseline", required=True, help="the baseline dataset (reports/baselines/*.nc)")
    rp.add_argument("--out", help="folder for REPORT.md, REPORT.html and the figures")
    rp.add_argument("--update-baseline", action="store_true",
                    help="replace the baseline with the study, after saying what changed")
    rp.set_defaults(func=run)


def run(args):
    now = read_dataset(args.study, "study")
    base = read_dataset(args.baseline, "baseline")
    result = C.compare(now, base)
    print(result.verdict())
    if args.out:
        md, html = page.write(result, now, base, args.study, args.baseline, Path(args.out))
        print(f"wrote {md} and {html}")
    if args.update_baseline:
        changed = [r for r in result.rows if r.metric != "wall_s" and r.base != r.now]
        print(f"baseline update: {len(changed)} metric values change, {len(result.new)} new and "
              f"{len(result.missing)} missing cases")
        for r in changed[:20]:
            print(f"  {C.label(r.case)} {r.metric}: {r.base:.4e} -> {r.now:.4e}")
        write_netcdf(now, args.baseline)
        print(f"replaced {args.baseline}")
        return 0
    return 1 if result.regressed else 0
