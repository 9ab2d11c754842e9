"""The Saitoh-Makino square: a square of dense gas in pressure balance with a lighter
surround, in a periodic box, at rest or moving with the whole box at a bulk velocity.
Reference: the initial state carried along at the bulk velocity (exact: a contact at
uniform pressure and velocity only moves). Standard SPH smooths the density across the
square's edges and with it the pressure: a spurious surface tension that rounds the
square; a formulation whose pressure is smooth (pressure-energy) keeps it.
Saitoh & Makino, ApJ 768 (2013) 44; the moving square of Hopkins, MNRAS 450 (2015) 53.

Particles: equal masses on two square lattices, the surround's of spacing dx (n along
each axis) and the square's of spacing dx / k where rho_in / rho_out = k^2."""
from dataclasses import dataclass
import math

import numpy as np

from studies.io.errors import InputError
from studies.io.solution import volumes
from studies.problems.base import Lattice, Problem, no_auto_domain, number, primitive_dict, table

SQUARE_KEYS = frozenset({"rho_in", "rho_out", "p0", "half", "vx", "vy"})


@dataclass(frozen=True, kw_only=True)
class Square(Problem):
    square: dict  # rho_in, rho_out, p0, half (the square's half side), vx, vy (the bulk velocity)

    kind = "square"
    KEYS = frozenset({"square"})
    DIMS = (2,)

    @classmethod
    def from_data(cls, data, common):
        values = table(data, "square", SQUARE_KEYS, "rho_in, rho_out, p0, half, vx, vy")
        values = {k: number(values, k, "square.", positive=k not in ("vx", "vy")) for k in SQUARE_KEYS}
        a, b = common["domain"]
        if common["boundary"] != "periodic":
            raise InputError(f"boundary = {common['boundary']!r}: the square sits in a periodic box")
        if not a < -values["half"] < values["half"] < b:
            raise InputError(f"square.half = {values['half']}: the square must lie inside domain = {[a, b]}")
        k = math.sqrt(values["rho_in"] / values["rho_out"])
        if abs(k - round(k)) > 1e-12 or round(k) < 1:
            raise InputError(f"square.rho_in = {values['rho_in']}: equal masses on square lattices need "
                             f"rho_in / rho_out the square of a whole number (it is {k * k:g})")
        return cls(square=values, **common)

    @property
    def reference(self):
        return "square-advected"

    def _offset(self, coordinate, t, axis):
        """Displacement from the square's centre at time t along an axis, wrapped into the box."""
        a, b = self.domain
        centre = self.square["vx" if axis == 0 else "vy"] * t
        return (coordinate - centre - a) % (b - a) + a

    def exact_at(self, pos, t):
        s = self.square
        pos = np.atleast_2d(pos)
        inside = np.all([np.abs(self._offset(pos[k], t, k)) < s["half"] for k in range(2)], axis=0)
        rho = np.where(inside, s["rho_in"], s["rho_out"])
        return primitive_dict(rho, np.full_like(rho, s["vx"]), np.full_like(rho, s["p0"]), self.gamma)

    def exact(self, x, t):
        """Along the line through the square's centre, parallel to x."""
        x = np.asarray(x, dtype=np.float64)
        return self.exact_at(np.array([x, np.full_like(x, self.square["vy"] * t)]), t)

    def initial_at(self, pos):
        state = self.exact_at(pos, 0.0)
        return np.array([state["rho"], state["v"], state["p"]])

    def initial(self, x):
        state = self.exact(x, 0.0)
        return np.array([state["rho"], state["v"], state["p"]])

    def velocity(self, pos, v):
        pos = np.atleast_2d(pos)
        return np.array([np.full(pos.shape[1], self.square["vx"]), np.full(pos.shape[1], self.square["vy"])])

    def in_cut(self, solution):
        """The particles within a spacing of the line through the square's centre."""
        dy = self._offset(solution["y"].values, solution.attrs["t"], 1)
        return np.abs(dy) < np.sqrt(volumes(solution))

    def lattice(self, method):
        no_auto_domain(method, "")
        s, (a, b), n = self.square, self.domain, method["n"]
        dx = (b - a) / n
        edges = np.array([-s["half"] - a, s["half"] - a]) / dx
        if np.any(np.abs(edges - np.round(edges)) > 1e-9):
            raise InputError(f"n = {n}: the square's edges at +-{s['half']} must fall between lattice rows "
                             f"(a spacing of {dx:g} does not divide them from the box's edges)")
        k = round(math.sqrt(s["rho_in"] / s["rho_out"]))
        outer = _grid(a, b, dx)
        outer = outer[:, ~np.all(np.abs(outer) < s["half"], axis=0)]
        inner = _grid(-s["half"], s["half"], dx / k)
        pos = np.hstack([outer, inner])
        spacing = np.concatenate([np.full(outer.shape[1], dx), np.full(inner.shape[1], dx / k)])
        count = pos.shape[1]
        return Lattice(pos[0], spacing, np.zeros(count, bool), s["rho_out"] * dx * dx, count, pos[1:],
                       ((a, b),), spacing, ("periodic",))


def _grid(a, b, dx):
    """The centres of a square lattice of spacing dx over [a, b]^2, as (2, N)."""
    count = round((b - a) / dx)
    axis = a + (np.arange(count) + 0.5) * dx
    return np.array([g.ravel() for g in np.meshgrid(axis, axis, indexing="ij")])
