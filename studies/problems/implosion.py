"""Noh's implosion in 2D and 3D: cold gas at density rho0 streaming toward the origin at
speed v0 meets itself there; a shock leaves the centre at (gamma - 1) v0 / 2. Reference:
Noh's exact solution (J. Comput. Phys. 72, 1987): inside the shock the gas is at rest at
rho0 ((gamma + 1) / (gamma - 1))^dim and e = v0^2 / 2; outside it still falls in, its
density rho0 (1 + v0 t / r)^(dim - 1). Particles: the box domain^dim filled (box_lattice)
with free edges: the gas is cold, so nothing reaches the centre from the edges before the
material that started there (the window must stay inside domain - v0 t_end)."""
from dataclasses import dataclass
import math

import numpy as np

from sph.engine import H_GROWTH
from sph.kernels import SUPPORT
from studies.io.errors import InputError
from studies.problems.base import (AUTO_MARGIN, AUTO_SUPPORTS, Problem, box_lattice, number, primitive_dict,
                                   table)

STREAM_KEYS = frozenset({"rho0", "v0", "p0"})


def post_shock_density(gamma, dim, rho0=1.0):
    """Noh's density behind the shock: rho0 ((gamma + 1) / (gamma - 1))^dim, 4, 16 and 64
    for gamma 5/3 (dim = 1 the planar problem)."""
    return rho0 * ((gamma + 1.0) / (gamma - 1.0)) ** dim


@dataclass(frozen=True, kw_only=True)
class Implosion(Problem):
    stream: dict  # rho0, v0 (the infall speed), p0

    kind = "implosion"
    KEYS = frozenset({"stream"})
    DIMS = (2, 3)
    fills_box = True
    radial = True

    @classmethod
    def from_data(cls, data, common):
        stream = table(data, "stream", STREAM_KEYS, "rho0, v0, p0")
        values = {k: number(stream, k, "stream.", positive=True) for k in STREAM_KEYS}
        reach = common["domain"][1] - values["v0"] * common["t_end"]
        if common["window"][0] < 0.0 or common["window"][1] > reach:
            raise InputError(f"window = {list(common['window'])}: the distances from the centre that the "
                             f"gas from inside the box fills at t_end, within [0, {reach:g}]")
        return cls(stream=values, **common)

    @property
    def reference(self):
        return "noh-exact"

    def shock_radius(self, t):
        return 0.5 * (self.gamma - 1.0) * self.stream["v0"] * t

    def initial(self, r):
        s = self.stream
        r = np.asarray(r, dtype=np.float64)
        return np.array([np.full_like(r, s["rho0"]), np.full_like(r, -s["v0"]), np.full_like(r, s["p0"])])

    def exact(self, r, t):
        if t == 0.0:
            return super().exact(r, t)
        s, g = self.stream, self.gamma
        r = np.asarray(r, dtype=np.float64)
        inside = r < self.shock_radius(t)
        with np.errstate(divide="ignore"):
            rho = np.where(inside, post_shock_density(g, self.dim, s["rho0"]),
                           s["rho0"] * (1.0 + s["v0"] * t / r) ** (self.dim - 1))
        v = np.where(inside, 0.0, -s["v0"])
        p = np.where(inside, (g - 1.0) * rho * 0.5 * s["v0"] ** 2, s["p0"])
        return primitive_dict(rho, v, p, g)

    def lattice(self, method):
        """The box's lattice; with domain = "auto" the ball of the gas that can reach the
        window by t_end: signals come in at v0 plus the cold gas's sound speed (inside the
        shock, itself inside the window, nothing leaves for the outside)."""
        lattice = box_lattice(self, method, self.stream["rho0"])
        if method["domain"] != "auto":
            return lattice
        s = self.stream
        h = method["h"] or method["eta"] * float(lattice.spacing.max())
        growth = H_GROWTH if "adaptive-h" in method["terms"] else 1.0
        speed = s["v0"] + math.sqrt(self.gamma * s["p0"] / s["rho0"])
        radius = self.window[1] + AUTO_MARGIN * speed * self.t_end + AUTO_SUPPORTS * SUPPORT * growth * h
        pos = np.vstack([lattice.x[None], lattice.transverse])
        return lattice.subset(self.coordinate(pos) <= radius)
