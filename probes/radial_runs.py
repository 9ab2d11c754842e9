"""Radial problems (Sedov, Noh) at the sizes a card is wanted for: each run's L1 over the
problem's window, its front or plateau, energy drift, steps and wall time in one JSON line,
and a thinned copy of its Solution (small enough to bring back from a lease) to draw.

    python -m probes.radial_runs OUT [--backend cuda] [--keep 40000] [--set KEY=VALUE ...
        --tag NAME] SCENE:N [SCENE:N ...]

Runs of one scene share a process, so the kernels compile once; each run is written as it
finishes, so a lease cut short keeps the runs done."""
import argparse
import json
import sys
import time
from pathlib import Path


def measures(sol, problem):
    from studies.io import norms
    from studies.problems.implosion import post_shock_density
    out = {"L1": norms.errors(sol, problem)["L1"]}
    if problem.kind == "sedov":
        f = norms.fronts(sol, problem)
        out.update(front=f["front"], peak_rho=f["peak"], front_fit=f["fitted"], front_spread_cells=f["spread"])
    if problem.kind == "implosion":
        out.update(plateau_rho=norms.implosion_plateau(sol, problem),
                   exact_plateau=post_shock_density(problem.gamma, problem.dim, problem.stream["rho0"]))
    return out


def thinned(sol, keep):
    from studies.io.solution import sample
    pick = sample(sol.sizes["x"], keep)
    return sol if pick is None else sol.isel(x=pick).assign_attrs(thinned_from=int(sol.sizes["x"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+", metavar="SCENE:N")
    ap.add_argument("--backend", default="cuda")
    ap.add_argument("--keep", type=int, default=40000)
    ap.add_argument("--set", action="append", metavar="KEY=VALUE", help="a method key for every run")
    ap.add_argument("--tag", default="", help="names the runs' variant in the rows and files")
    args = ap.parse_args(argv)
    from studies import scenes
    from studies.run import particles
    from studies.io.solution import write_netcdf
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    overrides = scenes.parse_set(args.set)
    suffix = f"_{args.tag}" if args.tag else ""
    for spec in args.runs:
        name, n = spec.rsplit(":", 1)
        problem, method = scenes.method_for(name, dict(overrides, n=int(n)))
        start = time.perf_counter()
        try:
            sol, result = particles.run_sph(problem, method, backend=args.backend)
        except Exception as err:  # a failed size must not stop the sizes after it
            print(json.dumps({"run": spec, "error": f"{type(err).__name__}: {err}"}), flush=True)
            continue
        row = {"run": spec + suffix, "set": args.set or [], "particles": int(sol.attrs["n_particles"]), "steps": int(sol.attrs["steps"]),
               "wall_s": float(sol.attrs["wall_s"]), "compile_s": float(sol.attrs["compile_s"]),
               "total_s": time.perf_counter() - start, "loop": sol.attrs["loop"], "device": sol.attrs["device"],
               "energy_drift": float(sol.attrs["energy_drift"]), "t": float(sol.attrs["t"])}
        row.update(measures(sol, problem))
        with open(out / "runs.jsonl", "a") as f:
            f.write(json.dumps(row) + "\n")
        print(json.dumps(row), flush=True)
        write_netcdf(thinned(sol, args.keep), out / f"{name}_{n}{suffix}.nc")
    return 0


if __name__ == "__main__":
    sys.exit(main())
