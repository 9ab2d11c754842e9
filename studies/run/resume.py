"""A study's cases run one after another, each Solution kept in its own file as it
finishes, so that an interrupted study resumes where it stopped."""
import time

import xarray as xr

from sph.engine import SimulationError
from studies.io.errors import InputError
from studies.io.solution import write_netcdf


def plan_for(ns, plan):
    """A study's plan with --n for every scene: `plan` itself where ns is None, else each
    of its scenes at the counts ns."""
    if ns is None:
        return plan
    if any(n < 2 for n in ns):
        raise InputError(f"--n = {ns}: every count must be >= 2")
    return {name: tuple(ns) for name in plan}


class Pace:
    """A long run's progress as lines on `stream`: where it is in simulated time, its
    steps, the wall time so far (the compile included) and the time left at the pace since
    the run's first report, at most one line every `every` seconds (a card's log then
    shows how far a run that was cut off got)."""

    def __init__(self, label, stream, every=30.0):
        self.label, self.stream, self.every = label, stream, every
        self.start = self.last = time.perf_counter()
        self.first = None

    def __call__(self, t, t_end, steps):
        now = time.perf_counter()
        if self.first is None:
            self.first = (t, now)
            return
        t0, wall0 = self.first
        if now - self.last < self.every or t >= t_end or t <= t0:  # the end, or no progress since the first report
            return
        self.last = now
        left = (now - wall0) * (t_end - t) / (t - t0)
        self.stream(f"{self.label}: t = {t:.4g} of {t_end:g} ({100 * t / t_end:.0f}%), {steps} steps, "
                    f"{now - self.start:.0f} s, about {left:.0f} s left")


def run_cases(todo, stream, run_one):
    """{key: Solution} of the cases `todo`, a list of (key, path, label): read from path
    where an earlier run left it, else `run_one(key, pace)` (a Solution, `pace` a Pace
    to hand the run) written there; a case whose run fails is reported and left out."""
    solutions = {}
    for k, (key, path, label) in enumerate(todo, start=1):
        label = f"[{k}/{len(todo)}] {label}"
        if path.exists():
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                solutions[key] = ds.load()
            stream(f"{label}: kept from {path}")
            continue
        start = time.perf_counter()
        try:
            sol = run_one(key, Pace(label, stream))
        except SimulationError as err:
            stream(f"{label}: failed ({err})")
            continue
        write_netcdf(sol, path)
        solutions[key] = sol
        stream(f"{label}: {sol.attrs['steps']} steps, {time.perf_counter() - start:.0f} s")
    return solutions
