"""Benchmark of the finite-volume solver: median time-loop seconds over repeats and
cell-updates per second, printed as a table and written as a dataset."""
import platform
import statistics

import numpy as np
import xarray as xr

from studies import mesh, problems


def run(problem_name="sod", cells=(400, 3200), schemes=("godunov", "muscl"), repeats=5):
    problem = problems.load(problem_name)
    wall = np.zeros((len(schemes), len(cells)))
    steps = np.zeros_like(wall, dtype=np.int64)
    for a, scheme in enumerate(schemes):
        mesh.run_reference(problem, scheme, 8)  # compile outside the timed runs
        for b, n in enumerate(cells):
            times = []
            for _ in range(repeats):
                sol = mesh.run_reference(problem, scheme, int(n))
                times.append(sol.attrs["wall_s"])
            wall[a, b] = statistics.median(times)
            steps[a, b] = sol.attrs["steps"]
    rate = steps * np.asarray(cells)[None, :] / wall
    ds = xr.Dataset({"wall_s": (("scheme", "cells"), wall), "steps": (("scheme", "cells"), steps),
                     "cell_updates_per_s": (("scheme", "cells"), rate)},
                    coords={"scheme": list(schemes), "cells": list(cells)},
                    attrs={"problem": problem_name, "repeats": repeats, "cpu": platform.processor() or platform.machine(),
                           "statistic": "median of the time loop (JIT excluded)"})
    return ds


def table(ds):
    lines = [f"{'scheme':8s} {'cells':>6s} {'steps':>6s} {'median s':>10s} {'cell-updates/s':>15s}"]
    for scheme in ds.scheme.values:
        for n in ds.cells.values:
            r = ds.sel(scheme=scheme, cells=n)
            lines.append(f"{scheme:8s} {n:6d} {int(r.steps):6d} {float(r.wall_s):10.4f} {float(r.cell_updates_per_s):15.3e}")
    return "\n".join(lines)
