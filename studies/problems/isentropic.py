"""The isentropic vortex carried across a periodic box: a smooth vortex of the Euler
equations at uniform entropy, in gas at rho = 1, p = 1, moving with the box at
(vx, vy); the exact solution is the initial state carried along (Yee, Sandham & Djomehri,
J. Comput. Phys. 150, 1999; Shu, Lecture Notes in Mathematics 1697, 1998). With
strength beta, at distance r from the centre: velocity beta / (2 pi) e^((1 - r^2) / 2)
(-y, x) about the bulk, temperature T = 1 - (gamma - 1) beta^2 / (8 gamma pi^2) e^(1 - r^2),
rho = T^(1 / (gamma - 1)), p = rho T. Smooth everywhere: a problem to read orders of
accuracy from. Particles: a cubic lattice over the box, each particle's mass rho dx^2."""
from dataclasses import dataclass, replace
import math

import numpy as np

from studies.io.errors import InputError
from studies.problems.advected import Advected
from studies.problems.base import box_lattice, no_auto_domain, number, table

VORTEX_KEYS = frozenset({"strength", "vx", "vy"})
# the vortex's speed falls as e^(-r^2 / 2): by this distance from the centre it is below
# 1e-5 of its peak, so the box's faces cut nothing that a norm can see
REACH = 5.0


@dataclass(frozen=True, kw_only=True)
class IsentropicVortex(Advected):
    vortex: dict  # strength (beta), vx, vy

    kind = "isentropic-vortex"
    fills_box = True
    KEYS = frozenset({"vortex"})

    @classmethod
    def from_data(cls, data, common):
        values = table(data, "vortex", VORTEX_KEYS, "strength, vx, vy")
        values = {k: number(values, k, "vortex.", positive=k == "strength") for k in VORTEX_KEYS}
        cls.check_box(common)
        a, b = common["domain"]
        if not (a <= -REACH and b >= REACH):
            raise InputError(f"domain = {[a, b]}: the box must reach r = {REACH} from the centre, where the "
                             "vortex has died away")
        if values["strength"] ** 2 * (common["gamma"] - 1.0) * math.e / (8.0 * common["gamma"] * math.pi**2) >= 1.0:
            raise InputError(f"vortex.strength = {values['strength']}: the temperature at the centre would "
                             "not be positive")
        return cls(vortex=values, **common)

    @property
    def reference(self):
        return "isentropic-vortex-advected"

    @property
    def bulk(self):
        return self.vortex["vx"], self.vortex["vy"]

    def state(self, dx, dy):
        g, beta = self.gamma, self.vortex["strength"]
        r2 = dx * dx + dy * dy
        swirl = beta / (2.0 * math.pi) * np.exp(0.5 * (1.0 - r2))
        temperature = 1.0 - (g - 1.0) * beta**2 / (8.0 * g * math.pi**2) * np.exp(1.0 - r2)
        rho = temperature ** (1.0 / (g - 1.0))
        return rho, self.vortex["vx"] - swirl * dy, self.vortex["vy"] + swirl * dx, rho * temperature

    def lattice(self, method):
        no_auto_domain(method, "")
        lattice = box_lattice(self, method, 1.0)
        rho = self.initial_at(np.vstack([lattice.x[None], lattice.transverse]))[0]
        return replace(lattice, mass=rho * lattice.mass)
