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
width, each particle's mass its initial density times the cell's volume."""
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

    kind = "liquid"
    KEYS = frozenset({"liquid", "column", "tank", "probes", "gauges", "at_rest"})
    DIMS = (2, 3)
    at_rest: bool = False  # the column fills the tank's floor: the hydrostatic tank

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
        return cls(liquid=liquid, column=column, tank=tank, probes=probes, gauges=gauges, at_rest=at_rest,
                   **common)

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
        extents = [self.L] + ([self.column["depth"]] if self.dim == 3 else []) + [self.H]
        counts = [n] + [round(e / dx) for e in extents[1:]]
        for extent, count, key in zip(extents[1:], counts[1:], ("depth", "height")[-(self.dim - 1):]):
            if count < 1 or abs(count * dx - extent) > 1e-9 * extent:
                raise InputError(f"n = {n}: the column's {key} ({extent}) must be a whole number of spacings "
                                 f"L / n = {dx:g}")
        axes = [(np.arange(c) + 0.5) * dx for c in counts]
        pos = np.array([g.ravel() for g in np.meshgrid(*axes, indexing="ij")])
        rho, _ = self.hydrostatic(pos[-1])
        count = pos.shape[1]
        return Lattice(pos[0], np.full(count, dx), np.zeros(count, bool), rho * dx**self.dim, count, pos[1:],
                       self.box, np.full(count, dx), ("walls",) * (self.dim - 1))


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
