"""Solution datasets: what every solver returns, one shape for particles and cells,
and the one place that writes them to disk (atomically)."""
import json
import os
from pathlib import Path
import tempfile

import numpy as np
import xarray as xr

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


def volumes(solution):
    """V_i of the norm: m / rho for particles, the cell width for cells."""
    if "m" in solution:
        return (solution["m"] / solution["rho"]).values
    return np.full(solution.sizes["x"], float(solution.attrs["dx"]))


def write_netcdf(dataset, path):
    """Write a dataset to netCDF through a temporary file and a rename, so that a
    crash leaves either the old file or the new one, never half of one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        dataset.to_netcdf(tmp, engine="h5netcdf")
        os.chmod(tmp, 0o644)  # mkstemp makes it private; outputs are ordinary files
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path
