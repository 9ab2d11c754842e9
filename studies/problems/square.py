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
from studies.problems.advected import Advected
from studies.problems.base import Lattice, no_auto_domain, number, table

SQUARE_KEYS = frozenset({"rho_in", "rho_out", "p0", "half", "vx", "vy"})


@dataclass(frozen=True, kw_only=True)
class Square(Advected):
    square: dict  # rho_in, rho_out, p0, half (the square's half side), vx, vy (the bulk velocity)

    kind = "square"
    KEYS = frozenset({"square"})

    @classmethod
    def from_data(cls, data, common):
        values = table(data, "square", SQUARE_KEYS, "rho_in, rho_out, p0, half, vx, vy")
        values = {k: number(values, k, "square.", positive=k not in ("vx", "vy")) for k in SQUARE_KEYS}
        a, b = common["domain"]
        cls.check_box(common)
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

    @property
    def bulk(self):
        return self.square["vx"], self.square["vy"]

    def state(self, dx, dy):
        s = self.square
        inside = (np.abs(dx) < s["half"]) & (np.abs(dy) < s["half"])
        rho = np.where(inside, s["rho_in"], s["rho_out"])
        return rho, np.full_like(rho, s["vx"]), np.full_like(rho, s["vy"]), np.full_like(rho, s["p0"])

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
