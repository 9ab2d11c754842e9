"""Renders of 2D and 3D particle Solutions with pyvista (VTK), off screen: the particles
coloured by a field with a labelled colour bar (in 2D squares that tile the plane, in 3D
spheres as wide as each particle's own spacing (m / rho)^(1/3)), the box outlined, and
the exact solution's shock (Sedov's front, Noh's shock) as a red circle where the
problem has one. In 3D the half z > mid-box is cut away, so the interior shows
on the cut face, seen from above at a slant.

pyvista is imported only here, when a render is asked for: without it, or without an
OpenGL path VTK can render through off screen (EGL or OSMesa), `Unavailable` says so."""
import numpy as np

from studies.io.atomic import replacing
from studies.io.errors import InputError
from studies.io.norms import exact_front
from studies.io.solution import positions, volumes

FIELDS = ("rho", "p", "e", "speed", "v", "vy", "vz", "h", "m")
LABELS = {"rho": "density", "p": "pressure", "e": "specific internal energy", "speed": "speed",
          "v": "v_x", "vy": "v_y", "vz": "v_z", "h": "smoothing length h", "m": "mass"}
WINDOW = (960, 800)
# 2D squares are drawn one size, that of this quantile of the particles' spacings: the
# coarse side of a density jump is covered without gaps, the dense side overlaps
COVER = 0.9


class Unavailable(RuntimeError):
    """No renderer here: pyvista missing, or no off-screen OpenGL path."""


def _pyvista():
    try:
        import pyvista
    except ImportError as err:
        raise Unavailable(f"rendering needs pyvista and vtk ({err}): pip install 'sph-verify[viz]'") from None
    pyvista.OFF_SCREEN = True
    return pyvista


def field_values(sol, field):
    """A field of a Solution per particle ("speed": |v| over the axes it has)."""
    if field not in FIELDS:
        raise InputError(f"field = {field!r}: must be one of {', '.join(FIELDS)}")
    if field == "speed":
        return np.sqrt(sum(sol[k].values ** 2 for k in ("v", "vy", "vz") if k in sol))
    if field not in sol:
        raise InputError(f"field = {field!r}: this {len(positions(sol))}D Solution has no {field}")
    return sol[field].values


def render(sol, problem, path, field="rho"):
    """Draw a 2D or 3D Solution's particles coloured by `field` into the PNG `path`
    (written atomically). Returns the path."""
    pos = positions(sol)
    if pos.shape[0] == 1:
        raise InputError(f"dim = 1: {problem.name} is 1D, and a render needs a 2D or 3D Solution "
                         "(sph-verify plot draws 1D profiles)")
    values = field_values(sol, field)
    spacing = volumes(sol) ** (1.0 / pos.shape[0])
    # a liquid's impacts put a few particles far off the rest's pressure: the scale spans
    # the middle 98%
    limits = tuple(np.quantile(values, (0.01, 0.99))) if problem.kind == "liquid" else None
    return draw(pos, values, spacing, float(sol.attrs["t"]), problem, LABELS[field], path, limits)


def beside(sol, reference, problem, path, field="rho"):
    """A run and its reference (a mesh Solution, or another run) of the same problem at the
    same time, side by side on one colour scale (the two's range together), into the PNG
    `path`. A mesh's cells are drawn as its particles are, each as wide as a cell."""
    if abs(float(sol.attrs["t"]) - float(reference.attrs["t"])) > 1e-9 * max(1.0, abs(float(sol.attrs["t"]))):
        raise InputError(f"beside: the run is at t = {sol.attrs['t']:g}, its reference at "
                         f"t = {reference.attrs['t']:g}; they must be at the same time")
    if reference.attrs.get("problem") != sol.attrs.get("problem"):
        raise InputError(f"beside: the run is of {sol.attrs.get('problem')!r}, the reference of "
                         f"{reference.attrs.get('problem')!r}")
    runs = [(positions(s), field_values(s, field), volumes(s)) for s in (sol, reference)]
    if runs[0][0].shape[0] != runs[1][0].shape[0] or runs[0][0].shape[0] == 1:
        raise InputError("beside: needs two 2D or two 3D Solutions")
    dim = runs[0][0].shape[0]
    limits = (min(float(v.min()) for _, v, _ in runs), max(float(v.max()) for _, v, _ in runs))
    images = [draw(pos, values, vol ** (1.0 / dim), float(sol.attrs["t"]), problem,
                   f"{LABELS[field]} ({_who(s)})", None, limits) for (pos, values, vol), s in zip(runs, (sol, reference))]
    from PIL import Image
    with replacing(path) as tmp:
        Image.fromarray(np.hstack(images)).save(tmp)
    return path


def _who(sol):
    """A Solution's solver, in a few words."""
    if "V" in sol:
        return f"{sol.attrs['solver']} mesh"
    return "exact" if sol.attrs["solver"] == "exact" else "SPH"


def draw(pos, values, spacing, t, problem, label, path=None, limits=None):
    """Draw particles at pos (dim, N), each `spacing` wide (N,), coloured by values on
    the colour scale `limits` (lo, hi; default: their range) into the PNG `path` (written
    atomically), or, with no path, return the image (height, width, 3)."""
    dim = pos.shape[0]
    pv = _pyvista()
    points = np.zeros((pos.shape[1], 3))
    points[:, :dim] = pos.T
    lo, hi = points.min(axis=0), points.max(axis=0)
    if problem.kind == "liquid":  # the tank, whole: the liquid lies on its floor
        lo[:dim], hi[:dim] = np.array((problem.domain,) + problem.box).T
    keep = np.ones(points.shape[0], bool)
    cut = 0.5 * (lo[2] + hi[2]) if problem.kind != "liquid" else hi[2]
    if dim == 3:
        keep = points[:, 2] <= cut
    extent = float(np.max(hi[:dim] - lo[:dim])) or 1.0
    # the box spans some 0.7 of the window's width: squares a little wider than a spacing
    # tile the plane
    square_px = float(np.clip(1.1 * np.quantile(spacing, COVER) / extent * 0.7 * WINDOW[0], 1.0, 40.0))
    try:
        # without a display VTK warns that X failed before it takes EGL or OSMesa: quiet here
        with pv.vtk_verbosity("off"):
            plotter = pv.Plotter(off_screen=True, window_size=WINDOW)
            plotter.render_window.Render()
    except Exception as err:  # VTK's window classes raise many kinds; each means no render window
        raise Unavailable(f"no off-screen OpenGL render window here ({type(err).__name__}: {err}); VTK "
                          "needs EGL (a GPU driver) or OSMesa (Mesa's software renderer)") from None
    try:
        plotter.set_background("white")
        cloud = pv.PolyData(points[keep])
        cloud[label] = values[keep]
        cloud["radius"] = 0.5 * spacing[keep]
        bounds = limits or (float(np.min(values)), float(np.max(values)))
        style = {"point_size": square_px} if dim == 2 else {"style": "points_gaussian", "emissive": False,
                                                           "render_points_as_spheres": True}
        bar = {"title": label, "color": "black", "vertical": True, "fmt": _format(bounds), "position_x": 0.86,
               "position_y": 0.15, "height": 0.7}
        if (hi[0] - lo[0]) > 1.2 * (hi[1] - lo[1]):  # a wide box reaches the right edge: the bar goes below it
            bar.update(vertical=False, position_x=0.2, position_y=0.04, width=0.6, height=0.08)
        actor = plotter.add_mesh(cloud, scalars=label, cmap="viridis", clim=bounds, scalar_bar_args=bar, **style)
        if dim == 3:
            actor.mapper.scale_array = "radius"
        box = pv.Box(bounds=(lo[0], hi[0], lo[1], hi[1], lo[2], cut if dim == 3 else hi[2]))
        plotter.add_mesh(box.outline(), color="black", line_width=2)
        if getattr(problem, "obstacle", ()):  # a liquid's box, drawn solid (its particles are not the liquid's)
            ob = problem.obstacle + (((-1e-3 * extent, -1e-3 * extent),) if dim == 2 else ())
            plotter.add_mesh(pv.Box(bounds=tuple(q for pair in ob for q in pair)), color="silver")
        front = exact_front(problem, t)
        caption = f"{problem.name}, {label}, t = {t:.4g}"
        if front is not None:
            z = cut + 1e-3 * extent if dim == 3 else 1e-3 * extent
            ring = pv.Polygon(center=(0.0, 0.0, z), radius=front, normal=(0.0, 0.0, 1.0), n_sides=256)
            plotter.add_mesh(ring, style="wireframe", color="red", line_width=3)
            caption += f"\nred: exact shock, r = {front:.4g}"
        plotter.add_text(caption, position="upper_left", font_size=12, color="black")
        if dim == 3:
            plotter.view_vector((0.45, -0.75, 1.0), viewup=(0.0, 0.0, 1.0))
        else:
            plotter.view_xy()
        plotter.reset_camera()
        plotter.camera.zoom(1.15 if dim == 2 else 0.95)
        if path is None:
            return plotter.screenshot(return_img=True)
        with replacing(path) as tmp:
            plotter.screenshot(tmp)
    finally:
        plotter.close()
    return path


def _format(bounds):
    """Colour-bar labels with the digits that tell a narrow range's ticks apart (a
    pressure uniform to 1e-3 labelled 2.498 ... 2.502, not 2.50 five times)."""
    lo, hi = bounds
    scale = max(abs(lo), abs(hi)) or 1.0
    digits = 3 if hi <= lo else max(3, int(np.ceil(np.log10(scale / (hi - lo)))) + 2)
    return f"%.{min(digits, 10)}g"
