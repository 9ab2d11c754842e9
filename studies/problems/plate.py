"""The oscillating plate of Gray, Monaghan & Swift (2001): a 2D elastic plate clamped at
one end, set moving in its first cantilever mode, in free space.

The free part spans x in [0, length] and y in [-thickness / 2, thickness / 2]; the
clamp is `clamp` more of the plate at x < 0 whose particles are held still. The initial
transverse velocity is the first clamped-free mode shape, k = kL / length with
kL = 1.875: v_y(x) = vf c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q, M = sin kL +
sinh kL, N = cos kL + cosh kL, Q = 2 (cos kL sinh kL - sin kL cosh kL), which is vf c0 at
the tip (c0 = sqrt(K / rho0)). Reference: the thin-plate period T = 2 pi / omega,
omega^2 = E H^2 k^4 / (12 rho0 (1 - nu^2)), exact for a slender plate at small
amplitude; a plate of length ten times its thickness swings more slowly (shear and
rotary inertia, Timoshenko), and a large amplitude changes the period too (Gray's own
vf = 0.05 moves the tip by about half the length), so the problem takes a smaller vf.
Particles: a square lattice of n across the thickness."""
from dataclasses import dataclass, field
import math

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Lattice, no_auto_domain, number, table
from studies.problems.solid import Solid, material

PLATE_KEYS = frozenset({"length", "thickness", "clamp", "kl", "vf"})


@dataclass(frozen=True, kw_only=True)
class Plate(Solid):
    plate: dict = field(default_factory=dict)  # length, thickness, clamp, kl, vf

    kind = "plate"
    KEYS = frozenset({"material", "plate"})
    DIMS = (2,)

    @classmethod
    def from_data(cls, data, common):
        mat = material(data)
        plate = table(data, "plate", PLATE_KEYS, ", ".join(sorted(PLATE_KEYS)))
        plate = {k: number(plate, k, "plate.", positive=True) for k in PLATE_KEYS}
        if common["boundary"] != "transmissive":
            raise InputError(f"boundary = {common['boundary']!r}: the plate swings in free space (transmissive)")
        a, b = common["domain"]
        if a > -plate["clamp"] or b < plate["length"]:
            raise InputError(f"domain = {[a, b]}: must hold the clamp and the plate, "
                             f"[{-plate['clamp']}, {plate['length']}]")
        return cls(material=mat, plate=plate, **common)

    @property
    def reference(self):
        return "thin-plate period"

    @property
    def period(self):
        """The thin-plate period 2 pi / omega, omega^2 = E H^2 k^4 / (12 rho0 (1 - nu^2))."""
        young, nu = self.young_poisson
        k = self.plate["kl"] / self.plate["length"]
        omega2 = young * self.plate["thickness"] ** 2 * k**4 / (12.0 * self.material["rho0"] * (1.0 - nu * nu))
        return 2.0 * math.pi / math.sqrt(omega2)

    def mode(self, x):
        """The first mode's shape, 1 at the tip and 0 in the clamp (x <= 0)."""
        kl = self.plate["kl"]
        k = kl / self.plate["length"]
        m, n = math.sin(kl) + math.sinh(kl), math.cos(kl) + math.cosh(kl)
        q = 2.0 * (math.cos(kl) * math.sinh(kl) - math.sin(kl) * math.cosh(kl))
        kx = k * np.maximum(np.asarray(x, dtype=np.float64), 0.0)
        return (m * (np.cos(kx) - np.cosh(kx)) - n * (np.sin(kx) - np.sinh(kx))) / q

    @property
    def tip_speed(self):
        return self.plate["vf"] * self.c0

    def velocity(self, pos, v):
        """At rest along x; across it, the mode shape times the tip speed."""
        return np.vstack([np.zeros(pos.shape[1]), self.tip_speed * self.mode(pos[0])])

    def exact(self, x, t):
        raise InputError(f"{self.name}: the plate's reference is its period ({self.period:.5g} s), not a "
                         "profile (sph-verify solids measures it)")

    def spacing(self, n):
        return self.plate["thickness"] / n

    def lattice(self, method):
        no_auto_domain(method, "")
        n = method["n"]
        dx = self.spacing(n)
        length, clamp = self.plate["length"], self.plate["clamp"]
        columns, held = round(length / dx), round(clamp / dx)
        if abs(columns * dx - length) > 1e-9 * length or abs(held * dx - clamp) > 1e-9 * clamp:
            raise InputError(f"n = {n}: the plate's length ({length}) and clamp ({clamp}) must be whole numbers of "
                             f"spacings thickness / n = {dx:g}")
        x = (np.arange(-held, columns) + 0.5) * dx
        y = (np.arange(n) + 0.5) * dx - 0.5 * self.plate["thickness"]
        pos = np.array([g.ravel() for g in np.meshgrid(x, y, indexing="ij")])
        count = pos.shape[1]
        room = ((-length, length),)  # a free axis: the most the tip can swing
        return Lattice(pos[0], np.full(count, dx), pos[0] < 0.0, self.material["rho0"] * dx * dx, count, pos[1:],
                       room, np.full(count, dx), ("free",), held=True)
