"""Two-dimensional Riemann problems: four constant states in the quadrants of the unit
square about (x0, y0), one wave (shock, rarefaction or slip line) along each half-axis
between them, as classified by Lax & Liu (SIAM J. Sci. Comput. 19, 1998) and Kurganov &
Tadmor (Numer. Methods PDE 18, 2002). No exact solution: the reference is a fine mesh run.
Quadrants: ne (x > x0, y > y0), nw, sw, se; free (transmissive) edges."""
from dataclasses import dataclass

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import number, table
from studies.problems.box_flow import BoxFlow

QUADRANTS = ("ne", "nw", "sw", "se")
STATE_KEYS = frozenset({"rho", "vx", "vy", "p"})


@dataclass(frozen=True, kw_only=True)
class Quadrants(BoxFlow):
    quadrants: dict  # ne, nw, sw, se: each {rho, vx, vy, p}
    centre: tuple

    kind = "riemann-2d"
    KEYS = frozenset({"quadrants", "centre"})

    @classmethod
    def from_data(cls, data, common):
        table(data, "quadrants", frozenset(QUADRANTS), ", ".join(QUADRANTS))
        states = {}
        for q in QUADRANTS:
            if not isinstance(data["quadrants"].get(q), dict):
                raise InputError(f"quadrants.{q}: missing table with rho, vx, vy, p")
            values = table(data["quadrants"], q, STATE_KEYS, "rho, vx, vy, p")
            states[q] = {k: number(values, k, f"quadrants.{q}.", positive=k in ("rho", "p")) for k in STATE_KEYS}
        centre = data.get("centre")
        a, b = common["domain"]
        if (not isinstance(centre, list) or len(centre) != 2
                or not all(isinstance(c, (int, float)) and not isinstance(c, bool) and a < c < b for c in centre)):
            raise InputError(f"centre = {centre!r}: must be [x0, y0] inside domain = {[a, b]}")
        if common["boundary"] != "transmissive":
            raise InputError(f"boundary = {common['boundary']!r}: the waves leave through free (transmissive) edges")
        return cls(quadrants=states, centre=(float(centre[0]), float(centre[1])), **common)

    def state(self, x, y):
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        east, north = x > self.centre[0], y > self.centre[1]
        out = [np.empty_like(x) for _ in range(4)]
        for name, where in (("ne", east & north), ("nw", ~east & north), ("sw", ~east & ~north),
                            ("se", east & ~north)):
            for k, key in enumerate(("rho", "vx", "vy", "p")):
                out[k][where] = self.quadrants[name][key]
        return tuple(out)
