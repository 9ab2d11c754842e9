"""A liquid under gravity in a rectangular tank: at rest (hydrostatic) or a column
released against the tank's left wall (dam-break). Weakly compressible: Tait's equation
with the problem's gamma (7) and an artificial sound speed c0 = sound sqrt(g H), H the
water height, so that the density varies by about 1 / (2 sound^2) (0.5% at sound = 10).

The vertical axis is the last: y in 2D, z in 3D; the tank's walls bound every axis
(boundary = "reflective"), from 0 to the tank's length along x, its depth along y (3D)
and its height along the vertical. The liquid starts at rest in hydrostatic equilibrium,
p = rho0 g (H - height), rho from Tait's equation. Reference: the hydrostatic state (exact
at every time) for the tank at rest; measured series for the dam break (studies.liquids).
Particles: a square (cubic) lattice of spacing L / n over the liquid, L the column's
width, each particle's mass its initial density times the cell's volume; with `stretch`
the column's other extents need not be whole numbers of L / n, each axis's spacing the
nearest that fits, within that fraction of L / n. An obstacle, a box standing in the
tank, is filled with particles held in place on a lattice of about the same spacing,
their density and pressure moving with the liquid around them (the dynamic boundary of
Crespo, Gomez-Gesteira & Dalrymple 2007); it starts dry, at rho0 and no pressure."""
from dataclasses import dataclass, field
import math

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Lattice, Problem, no_auto_domain, number, table

LIQUID_KEYS = frozenset({"rho0", "g", "sound"})
COLUMN_KEYS = frozenset({"width", "height", "depth"})
TANK_KEYS = frozenset({"height", "depth"})


@dataclass(frozen=True, kw_only=True)
class Liquid(Problem):
    liquid: dict = field(default_factory=dict)  # rho0, g, sound (c0 / sqrt(g H))
    column: dict = field(default_factory=dict)  # width L, height H (and depth in 3D)
    tank: dict = field(default_factory=dict)    # height (and depth in 3D); its length is the domain
    probes: dict = field(default_factory=dict)  # name: a point [x, (y,) height] (pressure)
    gauges: dict = field(default_factory=dict)  # name: a vertical line at [x(, y)] (water height)
    obstacle: tuple = ()  # ((lo, hi) of each axis) of a box standing in the tank, or none

    kind = "liquid"
    KEYS = frozenset({"liquid", "column", "tank", "probes", "gauges", "at_rest", "obstacle", "stretch"})
    DIMS = (2, 3)
    at_rest: bool = False  # the column fills the tank's floor: the hydrostatic tank
    stretch: float = 0.0  # how far an axis's spacing may differ from L / n to fit the column

    @classmethod
    def from_data(cls, data, common):
        dim = common["dim"]
        liquid = table(data, "liquid", LIQUID_KEYS, "rho0, g, sound")
        liquid = {k: number(liquid, k, "liquid.", positive=True) for k in LIQUID_KEYS}
        need = {"width", "height"} | ({"depth"} if dim == 3 else set())
        column = table(data, "column", need, ", ".join(sorted(need)))
        column = {k: number(column, k, "column.", positive=True) for k in need}
        need_tank = {"height"} | ({"depth"} if dim == 3 else set())
        tank = table(data, "tank", need_tank, ", ".join(sorted(need_tank)))
        tank = {k: number(tank, k, "tank.", positive=True) for k in need_tank}
        if common["boundary"] != "reflective":
            raise InputError(f"boundary = {common['boundary']!r}: a tank's walls are reflective")
        a, b = common["domain"]
        if a != 0.0:
            raise InputError(f"domain = {[a, b]}: the tank starts at x = 0, where the column stands")
        at_rest = data.get("at_rest", False)
        if not isinstance(at_rest, bool):
            raise InputError(f"at_rest = {at_rest!r}: must be true or false")
        for key, extent in (("width", b), ("height", tank["height"]), ("depth", tank.get("depth"))):
            if key in column and column[key] > extent:
                raise InputError(f"column.{key} = {column[key]}: the column must fit the tank ({extent})")
        if at_rest and column["width"] != b:
            raise InputError(f"column.width = {column['width']}: at rest, the liquid covers the tank's floor "
                             f"(domain = {[a, b]})")
        box = [(0.0, b)] + ([(0.0, tank["depth"])] if dim == 3 else []) + [(0.0, tank["height"])]
        probes = _points(data.get("probes", {}), "probes", dim, box)
        gauges = _points(data.get("gauges", {}), "gauges", dim - 1, box[:-1])
        stretch = data.get("stretch", 0.0)
        if isinstance(stretch, bool) or not isinstance(stretch, (int, float)) or not 0.0 <= stretch <= 0.1:
            raise InputError(f"stretch = {stretch!r}: must be a number from 0 to 0.1 (a fraction of L / n)")
        column_box = ([(0.0, column["width"])] + ([(0.0, column["depth"])] if dim == 3 else [])
                      + [(0.0, column["height"])])
        obstacle = _obstacle(data["obstacle"], dim, box, column_box) if "obstacle" in data else ()
        return cls(liquid=liquid, column=column, tank=tank, probes=probes, gauges=gauges, at_rest=at_rest,
                   obstacle=obstacle, stretch=float(stretch), **common)

    @property
    def reference(self):
        return "hydrostatic" if self.at_rest else "experiment"

    @property
    def g(self):
        return self.liquid["g"]

    @property
    def rho0(self):
        return self.liquid["rho0"]

    @property
    def H(self):
        return self.column["height"]

    @property
    def L(self):
        return self.column["width"]

    @property
    def extents(self):
        """The column's width, (depth,) and height, along the axes."""
        return [self.L] + ([self.column["depth"]] if self.dim == 3 else []) + [self.H]

    @property
    def c0(self):
        return self.liquid["sound"] * math.sqrt(self.g * self.H)

    @property
    def box(self):
        """(lo, hi) of each axis after the first: the tank's depth (3D) and height."""
        return (((0.0, self.tank["depth"]),) if self.dim == 3 else ()) + ((0.0, self.tank["height"]),)

    def coordinate(self, pos):
        """The height above the floor: what the hydrostatic state depends on."""
        return np.atleast_2d(pos)[-1]

    @property
    def velocity_label(self):
        return "horizontal velocity"

    def hydrostatic(self, height):
        """(rho, p) at rest: p = rho0 g (H - height) below the surface, 0 above it, rho
        from Tait's equation."""
        p = self.rho0 * self.g * np.maximum(self.H - np.asarray(height, dtype=np.float64), 0.0)
        b = self.rho0 * self.c0**2 / self.gamma
        return self.rho0 * (1.0 + p / b) ** (1.0 / self.gamma), p

    def initial(self, x):
        rho, p = self.hydrostatic(x)
        return np.array([rho, np.zeros_like(rho), p])

    def initial_at(self, pos):
        """Hydrostatic in the column; elsewhere (an obstacle, dry) rho0 and no pressure."""
        pos = np.atleast_2d(pos)
        wet = np.all([(q >= 0.0) & (q <= e) for q, e in zip(pos, self.extents)], axis=0)
        rho, v, p = self.initial(self.coordinate(pos))
        return np.array([np.where(wet, rho, self.rho0), v, np.where(wet, p, 0.0)])

    def exact(self, x, t):
        if not self.at_rest:
            raise InputError(f"{self.name}: a dam break has no exact solution; its references are the "
                             "measured series (sph-verify run reports its probes against them)")
        rho, v, p = self.initial(x)
        return {"rho": rho, "v": v, "p": p, "e": np.zeros_like(rho)}

    def particle_energy(self, x, e, lattice, method):
        return np.zeros_like(x)

    def constants(self):
        return {"rho0": self.rho0, "c0": self.c0, "g": self.g}

    def spacing(self, n):
        return self.L / n

    def lattice(self, method):
        no_auto_domain(method, "")
        n = method["n"]
        dx = self.spacing(n)
        extents = self.extents
        counts = [n] + [max(1, round(e / dx)) for e in extents[1:]]
        for extent, count, key in zip(extents[1:], counts[1:], ("depth", "height")[-(self.dim - 1):]):
            if abs(extent / count - dx) > (self.stretch or 1e-9) * dx:
                within = f"within {self.stretch:.0%} of " if self.stretch else ""
                raise InputError(f"n = {n}: the column's {key} ({extent}) must be {within}a whole number of "
                                 f"spacings L / n = {dx:g}")
        # without stretch every spacing is L / n itself, bit for bit
        spacings = [e / c for e, c in zip(extents, counts)] if self.stretch else [dx] * self.dim
        pos = _cells([0.0] * self.dim, spacings, counts)
        rho, _ = self.hydrostatic(pos[-1])
        held = np.zeros(pos.shape[1], bool)
        mass = rho * (float(np.prod(spacings)) if self.stretch else dx**self.dim)
        if self.obstacle:
            counts = [max(1, round((hi - lo) / dx)) for lo, hi in self.obstacle]
            spacings = [(hi - lo) / c for (lo, hi), c in zip(self.obstacle, counts)]
            box = _cells([lo for lo, _ in self.obstacle], spacings, counts)
            pos = np.hstack([pos, box])
            held = np.concatenate([held, np.ones(box.shape[1], bool)])
            mass = np.concatenate([mass, np.full(box.shape[1], self.rho0 * float(np.prod(spacings)))])
        count = pos.shape[1]
        return Lattice(pos[0], np.full(count, dx), held, mass, int(np.sum(~held)), pos[1:],
                       self.box, np.full(count, dx), ("walls",) * (self.dim - 1), held=bool(held.any()))


def _cells(lows, spacings, counts):
    """The centres (dim, N) of counts[k] cells of spacings[k] from lows[k] along each axis."""
    axes = [lo + (np.arange(c) + 0.5) * d for lo, d, c in zip(lows, spacings, counts)]
    return np.array([g.ravel() for g in np.meshgrid(*axes, indexing="ij")])


def _obstacle(data, dim, tank, column):
    """((lo, hi) of each axis) of the obstacle table {lo = [...], hi = [...]}: inside the
    tank, standing clear of the column."""
    if not isinstance(data, dict) or set(data) != {"lo", "hi"}:
        raise InputError(f"obstacle = {data!r}: must be a table with lo and hi, each a list of {dim} numbers")
    corners = _points(data, "obstacle", dim, tank)
    box = tuple(zip(corners["lo"], corners["hi"]))
    if any(hi <= lo for lo, hi in box):
        raise InputError(f"obstacle = {data!r}: hi must exceed lo along every axis")
    if all(lo < c_hi and hi > c_lo for (lo, hi), (c_lo, c_hi) in zip(box, column)):
        raise InputError(f"obstacle = {data!r}: must stand clear of the water column {[list(b) for b in column]}")
    return box


def _points(data, key, dim, box):
    """A table of named points (lists of dim coordinates) inside the box."""
    if not isinstance(data, dict):
        raise InputError(f"{key}: must be a table of name = [coordinates]")
    out = {}
    for name, point in data.items():
        if (not isinstance(point, list) or len(point) != dim
                or not all(isinstance(q, (int, float)) and not isinstance(q, bool) for q in point)):
            raise InputError(f"{key}.{name} = {point!r}: must be a list of {dim} numbers")
        for q, (lo, hi) in zip(point, box):
            if not lo <= q <= hi:
                raise InputError(f"{key}.{name} = {point!r}: must lie in the tank {[list(b) for b in box]}")
        out[name] = tuple(float(q) for q in point)
    return out
