"""`sph-verify bench`: the SPH time loop's speed, as a benchmark (not a test).

For the seed scene and for the Sod-type scene at the particle counts asked for: the
median, minimum and maximum of the time loop over repeats (JIT excluded), steps,
seconds per step and particle-steps per second, the JIT compile time of the first
run against a cached one, and L1(rho) against the exact solution: the accuracy each
storage precision buys. Prints a table and writes a dataset. On the CPU the first run
loads a scene's loops from the disk cache where an earlier process left them
(sph/jit_cache.py; the dataset's attr `cpu_disk_cache` says whether it was on):
SPH_VERIFY_JIT_CACHE=0 gives the compile time itself."""
import platform
import statistics

import numpy as np
import xarray as xr

from sph import engine, jit_cache
from studies import norms, particles, scenes
from studies.errors import InputError


def add_parser(sub):
    b = sub.add_parser("bench", help="benchmark the SPH time loop (median over repeats)")
    b.add_argument("--backend", default="auto", help="auto | cpu | cuda")
    b.add_argument("--n", type=int, nargs="*", default=[],
                   help="also time the Sod scene at these particle counts")
    b.add_argument("--repeats", type=int, default=7)
    b.add_argument("--precision", nargs="+", default=["float64"], choices=engine.PRECISIONS,
                   help="storage of the fields a step recomputes (positions, velocities, density, "
                        "energy and the arithmetic stay float64)")
    b.add_argument("--split-n", type=float, nargs="*", default=[1e3, 1e4, 1e5, 1e6, 1e7],
                   help="CUDA only: particle counts for the per-kernel split of one step")
    b.add_argument("--out", help="write the benchmark dataset here (netCDF)")
    b.set_defaults(func=run)


def _cases(ns, precision):
    yield "sod-seed", scenes.method_for("sod-seed", {"precision": precision})
    for n in ns:
        yield f"sod n={n}", scenes.method_for("sod", {"n": n, "precision": precision})


def _check(args):
    """Bad input is named before any run, not after the seed's."""
    if args.repeats < 1:
        raise InputError(f"repeats = {args.repeats}: must be >= 1")
    for field, counts in (("n", args.n), ("split-n", args.split_n)):
        for n in counts:
            if n < 2 or n != int(n):
                raise InputError(f"{field} = {n:g}: must be a whole number >= 2")


def measure(backend, ns, repeats, precisions=("float64",)):
    rows = []
    for precision in precisions:
        for name, (problem, method) in _cases(ns, precision):
            scene = scenes.build(problem, method)
            first = engine.run(scene, backend=backend)
            walls = [engine.run(scene, backend=backend)["wall_s"] for _ in range(repeats)]
            cached = engine.run(scene, backend=backend)["compile_s"]
            median = statistics.median(walls)
            l1 = norms.errors(particles.to_solution(first, problem, method, scene), problem)["L1"]["rho"]
            rows.append({"case": f"{name} {precision}", "precision": precision, "particles": scene.n,
                         "steps": first["steps"], "median_s": median, "min_s": min(walls), "max_s": max(walls),
                         "s_per_step": median / first["steps"],
                         "particle_steps_per_s": scene.n * first["steps"] / median,
                         "compile_first_s": first["compile_s"], "compile_cached_s": cached, "l1_rho": l1,
                         "device": first["device"], "backend": first["backend"]})
    return rows


def _disk_cache():
    return "on" if jit_cache.enabled() else "off"


def dataset(rows, repeats):
    cases = [r["case"] for r in rows]
    data = {k: ("case", np.array([r[k] for r in rows])) for k in rows[0]
            if k not in ("case", "device", "backend", "precision")}
    data["precision"] = ("case", np.array([r["precision"] for r in rows], dtype=object))
    attrs = {"device": rows[0]["device"], "backend": rows[0]["backend"], "repeats": repeats,
             "host": platform.node(), "statistic": "time loop, JIT excluded"}
    if rows[0]["backend"] == "cpu":  # the disk cache holds the CPU loops only
        attrs["cpu_disk_cache"] = _disk_cache()
    return xr.Dataset(data, coords={"case": cases}, attrs=attrs)


def run(args):
    _check(args)
    rows = measure(args.backend, args.n, args.repeats, args.precision)
    disk = f"; JIT s: compile or load from the disk cache ({_disk_cache()})" if rows[0]["backend"] == "cpu" else ""
    print(f"backend {rows[0]['backend']} on {rows[0]['device']}; time loop over {args.repeats} repeats{disk}")
    print(f"{'case':22s} {'particles':>9s} {'steps':>6s} {'median s':>9s} {'min s':>9s} {'max s':>9s} "
          f"{'ms/step':>8s} {'particle-steps/s':>17s} {'JIT s':>6s} {'cached':>8s} {'L1(rho)':>10s}")
    for r in rows:
        print(f"{r['case']:22s} {r['particles']:9d} {r['steps']:6d} {r['median_s']:9.4f} {r['min_s']:9.4f} "
              f"{r['max_s']:9.4f} {r['s_per_step'] * 1e3:8.3f} {r['particle_steps_per_s']:17.3e} "
              f"{r['compile_first_s']:6.2f} {r['compile_cached_s']:8.4f} {r['l1_rho']:10.4e}")
    ds = dataset(rows, args.repeats)
    if rows[0]["backend"] == "cuda" and args.split_n:
        from studies import bench_gpu
        split = bench_gpu.measure([int(n) for n in args.split_n], precisions=args.precision)
        bench_gpu.print_table(split)
        split = split.rename({k: f"split_{k}" for k in split.data_vars}).rename({"precision": "split_precision"})
        ds = ds.merge(split, combine_attrs="drop_conflicts")
        ds.attrs.update({f"split_{k}": v for k, v in split.attrs.items()})
    if args.out:
        from studies.solution import write_netcdf
        print(f"wrote {write_netcdf(ds, args.out)}")
