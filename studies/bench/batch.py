"""Many small scenes on the card: each alone, one after another (the engine's path for
one scene: the grid loop up to its size), against all of them in one batch (sph.batch:
a group of blocks each, one launch per check), as `sph-verify bench-batch` prints and writes.

The sweeps (`SWEEPS`): in 1D, Sod from 600 to 1000 particles (the seed's size); in 2D,
the cylindrical blast at n x n particles with the viscosity's alpha from 0.75 to 1.25,
cases of one compiled specification that a study of coefficients makes. Each case runs
to its t_end; the figures are the time loops alone (JIT outside: one lone run and a
two-case batch first), the cases per second of each way, the largest difference of
a batched case's density from its lone run's over that run's largest density, and the
first case alone on the host's CPU backend beside its lone time on the card."""
import numpy as np

from sph import engine
from studies import scenes
from studies.io.errors import InputError

SWEEPS = {1: "sod", 2: "sedov-2d"}


def cases(dim, count, n=None):
    """The sweep's scenes: (label, scene) for each of `count` cases."""
    from sph import batch
    if dim not in SWEEPS:
        raise InputError(f"dim = {dim}: a batch sweep is 1D or 2D")
    if count < 2:
        raise InputError(f"cases = {count}: a batch needs at least 2")
    if dim == 1:
        sizes = np.linspace(600, 1000, count).round().astype(int) if n is None else np.full(count, n)
        sweep = [(f"n={k}", {"n": int(k)}) for k in sizes]
    else:
        side = 64 if n is None else n
        sweep = [(f"n={side} alpha={a:.4f}", {"n": side, "alpha": float(a)}) for a in np.linspace(0.75, 1.25, count)]
    built = [(label, scenes.build(*scenes.method_for(SWEEPS[dim], overrides))) for label, overrides in sweep]
    if batch.batch_key(built[-1][1]) is None:
        raise InputError(f"n = {n}: {built[-1][1].n} particles a case, more than one block of a batch sorts")
    return built


def measure(dim=1, count=32, n=None):
    """The dataset of one sweep, each case alone and all together."""
    import xarray as xr
    from sph import batch
    sweep = cases(dim, count, n)
    built = [scene for _, scene in sweep]
    engine.run(built[0], backend="cuda")  # compiles the lone loop
    batch.run_batch(built[:2])  # and the batch kernel
    alone = [engine.run(s, backend="cuda") for s in built]
    together = batch.run_batch(built)
    failed = [label for (label, _), r in zip(sweep, together) if isinstance(r, Exception)]
    if failed:
        raise RuntimeError(f"batched cases stopped: {', '.join(failed)}; the batch's time is void")
    diff = [float(np.max(np.abs(a["state"]["rho"] - b["state"]["rho"])) / np.max(a["state"]["rho"]))
            for a, b in zip(alone, together)]
    sequential = sum(a["wall_s"] for a in alone)
    batched = together[0]["batch_wall_s"]
    engine.run(built[0], backend="cpu")  # compiles the CPU loops
    cpu = engine.run(built[0], backend="cpu")
    return xr.Dataset(
        {"particles": ("case", np.array([s.n for s in built])),
         "steps": ("case", np.array([a["steps"] for a in alone])),
         "alone_s": ("case", np.array([a["wall_s"] for a in alone])),
         "loop_alone": ("case", np.array([a["loop"] for a in alone], dtype=object)),
         "max_rel_diff_rho": ("case", np.array(diff))},
        coords={"case": [label for label, _ in sweep]},
        attrs={"dim": dim, "scene": SWEEPS[dim], "device": together[0]["device"], "sequential_s": sequential,
               "batch_s": batched, "blocks_per_case": together[0]["batch_blocks_per_case"],
               "cases_per_s_alone": count / sequential, "cases_per_s_batched": count / batched,
               "speedup": sequential / batched, "first_case_cpu_s": cpu["wall_s"],
               "first_case_card_s": alone[0]["wall_s"], "host_cpu": cpu["device"],
               "statistic": "one run each way: the sum of the lone time loops, and the batch's time loop"})


def table(ds):
    lines = [f"{ds.attrs['device']}: {ds.sizes['case']} {ds.attrs['dim']}D cases of {ds.attrs['scene']}, "
             f"{int(ds.particles.min())}-{int(ds.particles.max())} particles, "
             f"{int(ds.steps.min())}-{int(ds.steps.max())} steps each",
             f"one after another {ds.attrs['sequential_s']:.4f} s ({ds.attrs['cases_per_s_alone']:.1f} cases/s, "
             f"loop {', '.join(sorted(set(ds.loop_alone.values)))}); batched {ds.attrs['batch_s']:.4f} s "
             f"({ds.attrs['cases_per_s_batched']:.1f} cases/s, {ds.attrs['blocks_per_case']} blocks a case): "
             f"{ds.attrs['speedup']:.1f}x",
             f"the first case alone: {ds.attrs['first_case_card_s']:.4f} s on the card, "
             f"{ds.attrs['first_case_cpu_s']:.4f} s on the host ({ds.attrs['host_cpu']})",
             f"largest batched difference from a lone run: {float(ds.max_rel_diff_rho.max()):.1e} of the run's "
             f"largest density"]
    return "\n".join(lines)
