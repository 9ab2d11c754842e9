"""Gray, Monaghan & Swift's (2001) colliding rubber rings: two elastic rings in 2D, in free
space, driven into each other along x.

Each ring spans radii [inner, outer] about (-centre, 0) and (centre, 0); the left one
moves at +vf c0 and the right at -vf c0 (c0 = sqrt(K / rho0)). They meet, compress and
part again; in tension after the rebound standard SPH clumps and tears them apart (the
tensile instability), and Monaghan's artificial stress keeps them whole. There is no
exact solution: the checks are that each ring comes back as one piece, that they rebound
(their velocities change sign) and the total energy. Particles: a square lattice of
n across a ring's width, those at cell centres inside a ring kept."""
from dataclasses import dataclass, field
import math

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Lattice, no_auto_domain, number, table
from studies.problems.solid import Solid, material

RING_KEYS = frozenset({"inner", "outer", "centre", "vf"})


@dataclass(frozen=True, kw_only=True)
class Rings(Solid):
    rings: dict = field(default_factory=dict)  # inner, outer, centre, vf

    kind = "rings"
    KEYS = frozenset({"material", "rings"})
    DIMS = (2,)

    @classmethod
    def from_data(cls, data, common):
        mat = material(data)
        rings = table(data, "rings", RING_KEYS, ", ".join(sorted(RING_KEYS)))
        rings = {k: number(rings, k, "rings.", positive=True) for k in RING_KEYS}
        if not rings["inner"] < rings["outer"] < rings["centre"]:
            raise InputError(f"rings = {rings}: need inner < outer < centre (the rings must not overlap)")
        if common["boundary"] != "transmissive":
            raise InputError(f"boundary = {common['boundary']!r}: the rings fly in free space (transmissive)")
        return cls(material=mat, rings=rings, **common)

    @property
    def reference(self):
        return "rebound"

    @property
    def speed(self):
        return self.rings["vf"] * self.c0

    def velocity(self, pos, v):
        """Each ring toward the other along x."""
        return np.vstack([np.where(pos[0] < 0.0, self.speed, -self.speed), np.zeros(pos.shape[1])])

    def exact(self, x, t):
        raise InputError(f"{self.name}: the rings have no exact solution; sph-verify solids reports their "
                         "rebound, fragments and energy")

    def spacing(self, n):
        return (self.rings["outer"] - self.rings["inner"]) / n

    def lattice(self, method):
        no_auto_domain(method, "")
        dx = self.spacing(method["n"])
        inner, outer, centre = self.rings["inner"], self.rings["outer"], self.rings["centre"]
        k = math.ceil(outer / dx)
        axis = (np.arange(-k, k) + 0.5) * dx
        x, y = (g.ravel() for g in np.meshgrid(axis, axis, indexing="ij"))
        r = np.hypot(x, y)
        keep = (r >= inner) & (r < outer)
        x, y = x[keep], y[keep]
        pos = np.array([np.concatenate([x - centre, x + centre]), np.concatenate([y, y])])
        count = pos.shape[1]
        room = ((-2.0 * centre, 2.0 * centre),)
        return Lattice(pos[0], np.full(count, dx), np.zeros(count, bool), self.material["rho0"] * dx * dx, count,
                       pos[1:], room, np.full(count, dx), ("free",))
