"""The Gresho-Chan vortex: a steady swirl of uniform density rho0 whose pressure gradient
holds the centrifugal force, in a periodic box centred on it. The azimuthal speed rises
as 5 r to 1 at r = 0.2, falls as 2 - 5 r to 0 at r = 0.4 and is 0 beyond; the pressure is
p0 at the centre and obeys dP/dr = rho0 v^2 / r. Reference: the initial state itself (the
flow is an exact steady solution of the Euler equations; Gresho & Chan, Int. J. Numer.
Meth. Fluids 11, 1990; the setup of Liska & Wendroff, SIAM J. Sci. Comput. 25, 2003). The
velocity a profile and the norms take is the azimuthal one, v_phi. Particles: a cubic
lattice over the periodic box domain^2."""
from dataclasses import dataclass

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Problem, box_lattice, no_auto_domain, number, table

VORTEX_KEYS = frozenset({"rho0", "p0"})
# the vortex's two radii: the peak of v_phi and its outer edge
R_PEAK, R_EDGE = 0.2, 0.4


@dataclass(frozen=True, kw_only=True)
class Vortex(Problem):
    vortex: dict  # rho0, p0 (the pressure at the centre)

    kind = "vortex"
    KEYS = frozenset({"vortex"})
    DIMS = (2,)
    fills_box = True
    radial = True

    @classmethod
    def from_data(cls, data, common):
        values = {k: number(table(data, "vortex", VORTEX_KEYS, "rho0, p0"), k, "vortex.", positive=True)
                  for k in VORTEX_KEYS}
        a, b = common["domain"]
        if common["boundary"] != "periodic":
            raise InputError(f"boundary = {common['boundary']!r}: the vortex sits in a periodic box")
        if not (a <= -R_EDGE and b >= R_EDGE):
            raise InputError(f"domain = {[a, b]}: the box must hold the vortex, out to r = {R_EDGE}")
        if common["window"][0] < 0.0:
            raise InputError(f"window = {list(common['window'])}: the window is a range of distances "
                             "from the centre, >= 0")
        return cls(vortex=values, **common)

    @property
    def reference(self):
        return "gresho-steady"

    velocity_label = "azimuthal velocity"

    def direction(self, pos):
        """v_phi's unit vectors, counter-clockwise about the origin; zero there."""
        r = np.sqrt(np.sum(pos * pos, axis=0))
        turned = np.array([-pos[1], pos[0]])
        return np.divide(turned, r, out=np.zeros_like(turned), where=r > 0)

    def initial(self, r):
        r = np.asarray(r, dtype=np.float64)
        rho0, p0 = self.vortex["rho0"], self.vortex["p0"]
        inner, ring = r < R_PEAK, (r >= R_PEAK) & (r < R_EDGE)
        v = np.where(inner, 5.0 * r, np.where(ring, 2.0 - 5.0 * r, 0.0))
        ring_p = 4.0 + 12.5 * r * r - 20.0 * r + 4.0 * np.log(np.where(ring, 5.0 * r, 1.0))
        p = p0 + rho0 * np.where(inner, 12.5 * r * r, np.where(ring, ring_p, -2.0 + 4.0 * np.log(2.0)))
        return np.array([np.full_like(r, rho0), v, p])

    def lattice(self, method):
        no_auto_domain(method, "")
        return box_lattice(self, method, self.vortex["rho0"])
