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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs=2)
    parser.add_argument("--n", type=int, nargs="+", default=[3200])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--threads", default="all", help="the CPU thread policy (default: all, the code's own speed)")
    parser.add_argument("--out")
    args = parser.parse_args(argv)
    walls = {tree: [] for tree in args.trees}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for tree in args.trees:
                walls[tree].append(bench(tree, args.n, args.repeats, args.threads, f"{tmp}/{k}.nc"))
                print(f"round {k + 1}/{args.rounds} {tree}: {walls[tree][-1]}", flush=True)
    first, second = args.trees
    rows = []
    for case in walls[first][0]:
        a = [r[case] for r in walls[first]]
        b = [r[case] for r in walls[second]]
        rows.append((case, statistics.median(a), min(a), max(a), statistics.median(b), min(b), max(b)))
    print(f"\n{'case':<18}{'first (s)':>12}{'spread':>20}{'second (s)':>12}{'spread':>20}{'ratio':>8}")
    for case, ma, la, ha, mb, lb, hb in rows:
        print(f"{case:<18}{ma:12.4f}{f'{la:.4f}-{ha:.4f}':>20}{mb:12.4f}{f'{lb:.4f}-{hb:.4f}':>20}{mb / ma:8.3f}")
    if args.out:
        import numpy as np
        import xarray as xr
        ds = xr.Dataset({"first_s": ("case", np.array([r[1] for r in rows])),
                         "second_s": ("case", np.array([r[4] for r in rows])),
                         "first_all_s": (("case", "round"), np.array([[w[r[0]] for w in walls[first]] for r in rows])),
                         "second_all_s": (("case", "round"), np.array([[w[r[0]] for w in walls[second]] for r in rows]))},
                        coords={"case": [r[0] for r in rows]},
                        attrs={"first": first, "second": second, "repeats": args.repeats, "threads": args.threads,
                               "statistic": "median over rounds of each round's median over repeats"})
        ds.to_netcdf(args.out)


if __name__ == "__main__":
    main()
