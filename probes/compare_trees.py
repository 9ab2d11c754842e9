"""The CPU time loop of two source trees in one run, rounds alternating between them so
that both see the same machine: each round runs `sph-verify bench --backend cpu` (the
seed and Sod at --n, a median of --repeats runs each) in each tree, in a process of its
own. Prints each case's median over rounds, its spread and the ratio of the second tree
to the first, and writes the rows as netCDF:

    python -m probes.compare_trees BEFORE AFTER --n 3200 --rounds 3 --out compare.nc

The thread policy is `all` unless --threads says otherwise: the code's speed, without
the adaptive policy's trials of one thread.

A tree is a folder holding `sph` and `studies` (for example from
`git archive COMMIT sph studies | tar -x -C FOLDER`)."""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path


def bench(tree, ns, repeats, threads, out):
    env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve()))
    cmd = [sys.executable, "-m", "studies.cli", "bench", "--backend", "cpu", "--repeats", str(repeats),
           "--n", *map(str, ns), "--threads", threads, "--out", out]
    subprocess.run(cmd, cwd=tree, env=env, check=True, stdout=subprocess.DEVNULL)
    import xarray as xr
    with xr.open_dataset(out) as ds:
        return {str(case): float(wall) for case, wall in zip(ds["case"].values, ds["median_s"].values)}


def table(rows, first, second, rounds, repeats):
    """The comparison as text: per case each tree's median over rounds (of medians of
    `repeats`), the range of the rounds' medians, and second / first."""
    width = max(len("case"), *(len(r[0]) for r in rows))
    lines = [f"first: {first}; second: {second}; median over {rounds} rounds of each round's median of {repeats}",
             f"{'case':<{width}}  {'first (s)':>10}  {'range':>15}  {'second (s)':>10}  {'range':>15}  {'ratio':>6}"]
    for case, ma, la, ha, mb, lb, hb in rows:
        lines.append(f"{case:<{width}}  {ma:10.4f}  {f'{la:.4f}-{ha:.4f}':>15}  {mb:10.4f}  "
                     f"{f'{lb:.4f}-{hb:.4f}':>15}  {mb / ma:6.3f}")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs=2)
    parser.add_argument("--n", type=int, nargs="+", default=[3200])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--threads", default="all", help="the CPU thread policy (default: all, the code's own speed)")
    parser.add_argument("--labels", nargs=2, help="names for the two trees in the table (default: their paths)")
    parser.add_argument("--out")
    args = parser.parse_args(argv)
    from studies.io.atomic import check_writable, replacing
    from studies.io.errors import InputError
    for k, tree in enumerate(args.trees):
        if not all((Path(tree) / part).is_dir() for part in ("sph", "studies")):
            raise InputError(f"trees[{k}] = {tree!r}: not a folder holding sph/ and studies/")
    for name in ("n", "repeats", "rounds"):
        value = getattr(args, name)
        if min(value if isinstance(value, list) else [value]) < 1:
            raise InputError(f"{name} = {value!r}: must be >= 1")
    if args.out:
        check_writable(args.out, "out")
    walls = {tree: [] for tree in args.trees}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for tree in args.trees:
                walls[tree].append(bench(tree, args.n, args.repeats, args.threads, f"{tmp}/{k}.nc"))
                times = ", ".join(f"{case} {wall:.4f} s" for case, wall in walls[tree][-1].items())
                print(f"round {k + 1}/{args.rounds} {tree}: {times}", flush=True)
    first, second = args.labels or args.trees
    rows = []
    for case in walls[args.trees[0]][0]:
        a = [r[case] for r in walls[args.trees[0]]]
        b = [r[case] for r in walls[args.trees[1]]]
        rows.append((case, statistics.median(a), min(a), max(a), statistics.median(b), min(b), max(b)))
    print()
    print(table(rows, first, second, args.rounds, args.repeats))
    if args.out:
        import numpy as np
        import xarray as xr
        ds = xr.Dataset({"first_s": ("case", np.array([r[1] for r in rows])),
                         "second_s": ("case", np.array([r[4] for r in rows])),
                         "first_all_s": (("case", "round"),
                                         np.array([[w[r[0]] for w in walls[args.trees[0]]] for r in rows])),
                         "second_all_s": (("case", "round"),
                                          np.array([[w[r[0]] for w in walls[args.trees[1]]] for r in rows]))},
                        coords={"case": [r[0] for r in rows]},
                        attrs={"first": first, "second": second, "repeats": args.repeats, "threads": args.threads,
                               "statistic": "median over rounds of each round's median over repeats"})
        with replacing(args.out) as tmp:
            ds.to_netcdf(tmp)


if __name__ == "__main__":
    from studies.io.errors import script
    script(main)
