"""What 2D problems without an exact solution share, whose reference is a well-resolved
mesh run (`sph-verify reference PROBLEM --solver muscl`): a state given as a function of
position over the box domain^2, particles on a cubic lattice over it with each
particle's mass rho dx^2 (as the isentropic vortex's), v along x. A kind gives
`state(x, y)`: rho, vx, vy and p at t = 0."""
from dataclasses import dataclass, replace

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Problem, box_lattice, no_auto_domain


@dataclass(frozen=True, kw_only=True)
class BoxFlow(Problem):
    DIMS = (2,)
    fills_box = True
    has_exact = False

    @property
    def reference(self):
        return "mesh"

    def state(self, x, y):
        raise NotImplementedError

    def initial_at(self, pos):
        rho, vx, _, p = self.state(pos[0], pos[1])
        return np.array([rho, vx, p])

    def initial(self, x):
        raise InputError(f"problem = {self.name!r}: a {self.kind} problem is 2D; its state depends on x and y")

    def velocity(self, pos, v):
        _, vx, vy, _ = self.state(pos[0], pos[1])
        return np.array([vx, vy])

    def exact_at(self, pos, t):
        raise InputError(f"problem = {self.name!r}: a {self.kind} problem has no exact solution; its reference "
                         f"is a fine mesh run (sph-verify reference {self.name} --solver muscl --cells N)")

    def exact(self, x, t):
        return self.exact_at(x, t)

    def lattice(self, method):
        no_auto_domain(method, "")
        lattice = box_lattice(self, method, 1.0)
        rho = self.initial_at(np.vstack([lattice.x[None], lattice.transverse]))[0]
        return replace(lattice, mass=rho * lattice.mass)
