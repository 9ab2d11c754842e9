"""Riemann problems: left and right states (rho, v and p or e) meeting at x0. Reference:
the exact Riemann solver. Particles: equal masses on a regular lattice per side, with
buffer ends and the option to keep only the particles that can reach the window. In 2D
and 3D the problem is planar (the states meet at the plane x = x0, the other axes
periodic), and its reference the same 1D solution."""
from dataclasses import dataclass
import math

import numpy as np

from reference import riemann
from sph.engine import H_GROWTH
from sph.kernels import SUPPORT
from studies.io.errors import InputError
from studies.problems.base import AUTO_MARGIN, AUTO_SUPPORTS, Lattice, Problem, extruded, number, state

# the fewest particles a side of the jump may have
MIN_PER_SIDE = 8


@dataclass(frozen=True, kw_only=True)
class Riemann(Problem):
    x0: float
    left: tuple   # (rho, v, p)
    right: tuple

    kind = "riemann"
    KEYS = frozenset({"x0", "left", "right"})
    DIMS = (1, 2, 3)

    @classmethod
    def from_data(cls, data, common):
        x0 = number(data, "x0")
        a, b = common["domain"]
        if not a < x0 < b:
            raise InputError(f"x0 = {x0}: must lie inside domain = {[a, b]}")
        gamma = common["gamma"]
        return cls(x0=x0, left=state(data.get("left"), "left", gamma), right=state(data.get("right"), "right", gamma),
                   **common)

    @property
    def reference(self):
        return "exact-riemann"

    def initial(self, x):
        x = np.asarray(x, dtype=np.float64)
        return np.where(x[None, :] < self.x0, np.array(self.left)[:, None], np.array(self.right)[:, None])

    def exact(self, x, t):
        return riemann.sample(np.asarray(x, dtype=np.float64), t, self.left, self.right, self.gamma, self.x0)

    def reach(self, h):
        """Half-width added to the window by domain = "auto": the fastest characteristic
        speed |v| + c of the exact solution (or a faster wave front) times t_end, with the
        AUTO_MARGIN factor, plus AUTO_SUPPORTS kernel supports."""
        x = np.linspace(*self.domain, 20001)
        s = self.exact(x, self.t_end)
        ok = s["rho"] > 0
        c_max = np.max(np.abs(s["v"][ok]) + np.sqrt(self.gamma * s["p"][ok] / s["rho"][ok]))
        c_max = max(c_max, riemann.max_signal_speed(self.left, self.right, self.gamma))
        return AUTO_MARGIN * c_max * self.t_end + AUTO_SUPPORTS * SUPPORT * h

    def lattice(self, method):
        """Equal masses (the total mass over n), spacing m / rho per side: left particles
        at x0 - k dx_L and right ones at x0 + k dx_R (k = 1, 2, ...), the seed article's
        layout (`lattice = "seed"`), or at x0 -+ (k - 1/2) dx (`centred`), each particle
        at the centre of its own volume so that the volumes tile the tube: at a contact the
        seed layout leaves a gap of (dx_L + dx_R) / 2 that no particle covers, and kernel
        sums across the jump come out short by up to a quarter (stationary contact)."""
        (a, b), x0 = self.domain, self.x0
        rl, rr = self.left[0], self.right[0]
        mass = (rl * (x0 - a) + rr * (b - x0)) / method["n"]
        dxl, dxr = mass / rl, mass / rr
        nl, nr = round((x0 - a) / dxl), round((b - x0) / dxr)
        if min(nl, nr) < MIN_PER_SIDE:
            lightest = min(rl * (x0 - a), rr * (b - x0)) / (rl * (x0 - a) + rr * (b - x0))
            need = math.ceil(MIN_PER_SIDE / lightest)
            raise InputError(f"n = {method['n']}: gives {nl} + {nr} particles; equal masses need "
                             f"n >= about {need} for {MIN_PER_SIDE} on each side of the jump")
        h = method["h"] or method["eta"] * max(dxl, dxr)
        full = nl + nr
        buffer = method["boundary"] == "buffer"
        if method["domain"] == "auto":
            r = self.reach(h)
            nl = min(nl, math.floor((x0 - (self.window[0] - r)) / dxl))
            nr = min(nr, math.floor((self.window[1] + r - x0) / dxr))
            buffer = True  # the cut ends see the undisturbed state, as the waves never get there
        # a buffer is two kernel supports, plus the distance its side's flow covers by
        # t_end: it drifts with that flow, so an inflow end stays fed and an outflow end
        # stays covered
        extra_l = math.ceil((2 * SUPPORT * h + abs(self.left[1]) * self.t_end) / dxl) if buffer else 0
        extra_r = math.ceil((2 * SUPPORT * h + abs(self.right[1]) * self.t_end) / dxr) if buffer else 0
        kl = np.arange(nl + extra_l, 0, -1)
        kr = np.arange(1, nr + extra_r + 1)
        off = 0.5 if method["lattice"] == "centred" else 0.0
        x = np.concatenate([x0 - (kl - off) * dxl, x0 + (kr - off) * dxr])
        spacing = np.concatenate([np.full(kl.size, dxl), np.full(kr.size, dxr)])
        line = Lattice(x, spacing, np.concatenate([kl > nl, kr > nr]), mass, full)
        growth = H_GROWTH if "adaptive-h" in method["terms"] else 1.0
        return extruded(line, self.dim, SUPPORT * growth * h)
