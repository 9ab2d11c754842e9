"""Solution datasets: what every solver returns, one shape for particles and cells,
and the one place that writes them to disk (atomically)."""
import json
from pathlib import Path

import numpy as np
import xarray as xr

from studies.io.atomic import replacing

FIELDS = ("rho", "v", "p", "e")


def make_solution(x, fields, *, t, solver, method, wall_s, steps, **attrs):
    """A Solution: coordinate x (sorted), variables rho, v, p, e (plus m, h for
    particles), attrs t, solver, method (JSON), wall_s, steps and any extra attrs."""
    order = np.argsort(x, kind="stable")
    data = {k: ("x", np.asarray(q, dtype=np.float64)[order]) for k, q in fields.items()}
    meta = {"t": float(t), "solver": solver, "method": json.dumps(method, sort_keys=True),
            "wall_s": float(wall_s), "steps": int(steps)}
    meta.update(attrs)
    return xr.Dataset(data, coords={"x": np.asarray(x, dtype=np.float64)[order]}, attrs=meta)


def sample(count, keep, seed=0):
    """Sorted indices of `keep` of `count` points drawn at random from a fixed seed (a
    profile or a Solution too large to keep whole), or None where all fit."""
    if count <= keep:
        return None
    return np.sort(np.random.default_rng(seed).choice(count, keep, replace=False))


def exact_on_lattice(problem, n, t=None):
    """The exact solution of a 2D or 3D problem at t (default: t_end) at the centres of
    an n^dim cubic lattice over its domain along every axis, as a particle Solution
    (masses rho times the cell's volume, h 1.2 spacings): the reference itself, to draw or
    to check a picture or a norm against."""
    t = problem.t_end if t is None else t
    a, b = problem.domain
    axis = a + (np.arange(n) + 0.5) * (b - a) / n
    pos = np.array([g.ravel() for g in np.meshgrid(*[axis] * problem.dim, indexing="ij")])
    ex = problem.exact_at(pos, t)
    vel = problem.velocity(pos, ex["v"])
    fields = {"rho": ex["rho"], "v": vel[0], "p": ex["p"], "e": ex["e"], "m": ex["rho"] * ((b - a) / n) ** problem.dim,
              "h": np.full(pos.shape[1], 1.2 * (b - a) / n)}
    for k, axis_name in enumerate("yz"[:problem.dim - 1], start=1):
        fields[axis_name], fields[f"v{axis_name}"] = pos[k], vel[k]
    return make_solution(pos[0], fields, t=t, solver="exact", method={}, wall_s=0.0, steps=0, problem=problem.name)


def positions(solution):
    """The points' positions (dim, N): x, and y, z where the solution has them."""
    return np.array([solution[a].values for a in "xyz" if a in solution])


def volumes(solution):
    """V_i of the norm: m / rho for particles, the cell width (in 2D and 3D the volume,
    `V`) for cells."""
    if "V" in solution:  # a 2D or 3D mesh's cells
        return solution["V"].values
    if "m" in solution:
        return (solution["m"] / solution["rho"]).values
    return np.full(solution.sizes["x"], float(solution.attrs["dx"]))


def read_dataset(path, field):
    """A netCDF dataset loaded whole from `path`; InputError naming the command's `field`
    where there is no such file or it is not netCDF."""
    from studies.io.errors import InputError
    path = Path(path)
    if not path.exists():
        raise InputError(f"{field} = {str(path)!r}: no such file")
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()
    except (OSError, ValueError) as err:
        raise InputError(f"{field} = {str(path)!r}: not a netCDF dataset ({type(err).__name__})") from None


def write_netcdf(dataset, path):
    """Write atomically, with the provenance and the variables' names and units
    (studies.io.describe) that the dataset does not carry yet."""
    from studies.io.describe import described
    with replacing(path) as tmp:
        described(dataset).to_netcdf(tmp, engine="h5netcdf")
    return Path(path)
