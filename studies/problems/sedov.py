"""The Sedov-Taylor blast: energy `energy` spread as pressure over the core |x - x0| <
`width` in gas at rest at rho0, p0. In 1D the blast is planar (the energy both sides
together); in 2D and 3D it is cylindrical or spherical, centred at the origin of a periodic
box (domain along every axis) that the shock does not reach by t_end. Reference: the
self-similar solution (reference/sedov.py). Particles: equal masses (in 2D and 3D on a
cubic lattice), the core's carrying exactly the blast energy."""
from dataclasses import dataclass, field
import math

import numpy as np

from reference import sedov
from studies.io.errors import InputError
from studies.problems.base import Problem, box_lattice, no_auto_domain, number, table
from studies.problems.piecewise import equal_mass

BLAST_KEYS = frozenset({"rho0", "p0", "energy", "width", "x0"})


@dataclass(frozen=True, kw_only=True)
class Sedov(Problem):
    blast: dict = field(default_factory=dict)  # rho0, p0, energy, width, x0

    kind = "sedov"
    KEYS = frozenset({"blast"})
    DIMS = (1, 2, 3)

    @property
    def radial(self):
        return self.dim > 1

    @property
    def fills_box(self):
        return self.dim > 1

    @classmethod
    def from_data(cls, data, common):
        blast = table(data, "blast", BLAST_KEYS, "rho0, p0, energy, width, x0")
        values = {k: number(blast, k, "blast.", positive=k != "x0") for k in BLAST_KEYS}
        a, b = common["domain"]
        if not a < values["x0"] - values["width"] < values["x0"] + values["width"] < b:
            raise InputError(f"blast.width = {values['width']}: the core around x0 = {values['x0']} "
                             f"must lie inside domain = {[a, b]}")
        if common["dim"] > 1:
            if values["x0"] != 0.0:
                raise InputError(f"blast.x0 = {values['x0']}: a {common['dim']}D blast is at the origin")
            if common["boundary"] != "periodic":
                raise InputError(f"boundary = {common['boundary']!r}: a {common['dim']}D blast sits in a "
                                 "periodic box")
            if common["window"][0] < 0.0:
                raise InputError(f"window = {list(common['window'])}: in {common['dim']}D the window is a "
                                 "range of distances from the centre, >= 0")
        return cls(blast=values, **common)

    @property
    def reference(self):
        return "sedov-self-similar"

    def blast_pressure(self):
        """The pressure the energy adds over the core |x - x0| < width (a segment, disc or
        ball)."""
        w = self.blast["width"]
        volume = {1: 2.0 * w, 2: math.pi * w * w, 3: 4.0 / 3.0 * math.pi * w**3}[self.dim]
        return (self.gamma - 1.0) * self.blast["energy"] / volume

    def initial(self, x):
        x = np.asarray(x, dtype=np.float64)
        b = self.blast
        core = np.abs(x - b["x0"]) < b["width"]
        p = np.where(core, b["p0"] + self.blast_pressure(), b["p0"])
        return np.array([np.full_like(x, b["rho0"]), np.zeros_like(x), p])

    def exact(self, x, t):
        if t == 0.0:
            return super().exact(x, t)
        b = self.blast
        return sedov.sample(np.asarray(x, dtype=np.float64), t, b["energy"], b["rho0"], b["p0"], self.gamma,
                            b["x0"], nu=self.dim)

    def lattice(self, method):
        if self.dim == 1:
            return equal_mass(self, method)
        no_auto_domain(method, "")
        return box_lattice(self, method, self.blast["rho0"])

    def particle_energy(self, x, e, lattice, method):
        """The core particles' energy set so that they carry exactly the blast energy
        above the ambient (the lattice samples the core's width only to a spacing)."""
        b = self.blast
        core = (np.abs(x - b["x0"]) < b["width"]) & ~lattice.frozen
        if core.sum() < 2:
            raise InputError(f"n = {method['n']}: the blast core (width {b['width']}) holds {int(core.sum())} "
                             "particles; raise n or blast.width so it holds at least 2")
        e0 = b["p0"] / ((self.gamma - 1.0) * b["rho0"])
        return np.where(core, e0 + b["energy"] / (lattice.mass * core.sum()), e)
