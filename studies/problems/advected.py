"""What problems whose exact solution is their initial state carried at a uniform
velocity through a periodic box share: the state at a point is the initial state at the
point it came from (wrapped into the box), the profile figure's line runs through the
moving centre parallel to x, and v (the norms' and the profiles') is the x velocity. A
kind gives `state(dx, dy)`: rho, vx, vy and p at offsets from the centre at t = 0."""
from dataclasses import dataclass

import numpy as np

from studies.io.errors import InputError
from studies.io.solution import volumes
from studies.problems.base import Problem, primitive_dict


@dataclass(frozen=True, kw_only=True)
class Advected(Problem):
    DIMS = (2,)

    @staticmethod
    def check_box(common):
        if common["boundary"] != "periodic":
            raise InputError(f"boundary = {common['boundary']!r}: the state is carried through a periodic box")

    @property
    def bulk(self):
        """The velocity (vx, vy) the state is carried at."""
        raise NotImplementedError

    def state(self, dx, dy):
        raise NotImplementedError

    def offset(self, coordinate, t, axis):
        """Displacement from the centre at time t along an axis, wrapped into the box."""
        a, b = self.domain
        return (coordinate - self.bulk[axis] * t - a) % (b - a) + a

    def exact_at(self, pos, t):
        pos = np.atleast_2d(pos)
        rho, vx, _, p = self.state(self.offset(pos[0], t, 0), self.offset(pos[1], t, 1))
        return primitive_dict(rho, vx, p, self.gamma)

    def exact(self, x, t):
        """Along the line through the centre, parallel to x."""
        x = np.asarray(x, dtype=np.float64)
        return self.exact_at(np.array([x, np.full_like(x, self.bulk[1] * t)]), t)

    def initial_at(self, pos):
        rho, vx, _, p = self.state(pos[0], pos[1])
        return np.array([rho, vx, p])

    def initial(self, x):
        exact = self.exact(x, 0.0)
        return np.array([exact["rho"], exact["v"], exact["p"]])

    def velocity(self, pos, v):
        _, vx, vy, _ = self.state(pos[0], pos[1])
        return np.array([vx, vy])

    def in_cut(self, solution):
        """The particles within a spacing of the line through the centre."""
        dy = self.offset(solution["y"].values, solution.attrs["t"], 1)
        return np.abs(dy) < np.sqrt(volumes(solution))
