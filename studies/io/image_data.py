"""A 2D or 3D mesh Solution as an image: a field on its grid of cells (for maps), and
VTK image data (`.vti`), which ParaView opens as a uniform grid: its fields as cell
data with their names, the velocity as a vector, the grid's origin and spacing from the
cells. Written with pyvista (the `viz` extra), atomically."""
import numpy as np

from studies.io.atomic import replacing
from studies.io.errors import InputError
from studies.io.solution import positions


def grid_order(sol):
    """The cells' (index into the Solution by grid position x fastest, cells per axis, origin, dx)."""
    if "V" not in sol:
        raise InputError("image data: the Solution is not a 2D/3D mesh's (it has no cell volumes V)")
    pos = positions(sol)
    dx = float(sol.attrs["dx"])
    origin = pos.min(axis=1) - 0.5 * dx
    index = np.rint((pos - origin[:, None]) / dx - 0.5).astype(np.int64)
    shape = index.max(axis=1) + 1
    if int(np.prod(shape)) != pos.shape[1]:
        raise InputError(f"image data: {pos.shape[1]} cells do not fill a {' x '.join(map(str, shape))} grid")
    flat = np.zeros(pos.shape[1], dtype=np.int64)
    for axis in range(pos.shape[0] - 1, -1, -1):
        flat = flat * shape[axis] + index[axis]
    order = np.empty_like(flat)
    order[flat] = np.arange(flat.size)
    return order, tuple(int(n) for n in shape), origin, dx


def field_grid(sol, field, most=None):
    """A mesh Solution's field on its grid, (ny, nx); in 3D the plane of cells nearest
    the box's middle in z, on its upper side; with `most`, block-averaged down to at most
    that many cells along an axis."""
    order, shape, _, _ = grid_order(sol)
    grid = sol[field].values[order].reshape(shape[::-1])
    if len(shape) == 3:
        grid = grid[shape[2] // 2]
    block = 1 if most is None else max(1, -(-max(grid.shape) // most))
    while any(n % block for n in grid.shape):
        block += 1
    ny, nx = grid.shape
    return grid.reshape(ny // block, block, nx // block, block).mean(axis=(1, 3))


def write_vti(sol, path):
    try:
        import pyvista as pv
    except ImportError as err:
        raise InputError(f"image data needs pyvista and vtk ({err}): pip install 'sph-verify[viz]'") from None
    order, shape, origin, dx = grid_order(sol)
    dims = tuple(n + 1 for n in shape) + (1,) * (3 - len(shape))
    grid = pv.ImageData(dimensions=dims, spacing=(dx, dx, dx),
                        origin=tuple(origin) + (0.0,) * (3 - len(shape)))
    for q in ("rho", "p", "e"):
        grid.cell_data[q] = sol[q].values[order]
    velocity = np.zeros((order.size, 3))
    for k, q in enumerate(("v", "vy", "vz")):
        if q in sol:
            velocity[:, k] = sol[q].values[order]
    grid.cell_data["velocity"] = velocity
    with replacing(path) as tmp:
        grid.save(tmp)
    return path
