"""The Kelvin-Helmholtz instability in the well-posed form of McNally, Lyra & Passy
(ApJS 201, 2012): two shear layers in a periodic unit box, the density and velocity
changing smoothly across each over a width `width` (exponential ramps), a seeded
transverse velocity amplitude sin(4 pi x), uniform pressure. No exact solution: the
reference is the mesh at 2048^2 or finer, and the measure the seeded mode's amplitude
against time (`mode_amplitude`, every SERIES_EVERY on the mesh), whose growth in the
linear phase converges."""
from dataclasses import dataclass
import math

import numpy as np

from studies.io.errors import InputError
from studies.io.solution import volumes
from studies.problems.base import number, table
from studies.problems.box_flow import BoxFlow

SERIES_EVERY = 0.05  # the mode amplitude's sampling in time: ~40 samples over the linear phase's growth
LAYER_KEYS = frozenset({"rho1", "rho2", "u1", "u2", "width", "p0", "amplitude"})


@dataclass(frozen=True, kw_only=True)
class Shear(BoxFlow):
    layers: dict  # rho1, rho2 (outer and inner densities), u1, u2 (their x velocities), width, p0, amplitude

    kind = "kelvin-helmholtz"
    KEYS = frozenset({"layers"})

    @classmethod
    def from_data(cls, data, common):
        values = table(data, "layers", LAYER_KEYS, ", ".join(sorted(LAYER_KEYS)))
        values = {k: number(values, k, "layers.", positive=k in ("rho1", "rho2", "width", "p0", "amplitude"))
                  for k in LAYER_KEYS}
        if common["domain"] != (0.0, 1.0):
            raise InputError(f"domain = {list(common['domain'])}: the layers sit at y = 1/4 and 3/4 of the unit box "
                             "[0, 1]")
        if common["boundary"] != "periodic":
            raise InputError(f"boundary = {common['boundary']!r}: the shear layers run through a periodic box")
        return cls(layers=values, **common)

    def state(self, x, y):
        s = self.layers
        x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        rho_m, u_m = 0.5 * (s["rho1"] - s["rho2"]), 0.5 * (s["u1"] - s["u2"])
        # each quarter ramps from its outer value towards the middle of the layer it borders
        ramp = np.where(y < 0.25, np.exp((y - 0.25) / s["width"]),
                        np.where(y < 0.5, np.exp((0.25 - y) / s["width"]),
                                 np.where(y < 0.75, np.exp((y - 0.75) / s["width"]),
                                          np.exp((0.75 - y) / s["width"]))))
        outer = (y < 0.25) | (y >= 0.75)
        rho = np.where(outer, s["rho1"] - rho_m * ramp, s["rho2"] + rho_m * ramp)
        vx = np.where(outer, s["u1"] - u_m * ramp, s["u2"] + u_m * ramp)
        vy = s["amplitude"] * np.sin(4.0 * math.pi * x)
        return rho, vx, vy, np.full_like(x, s["p0"])

    def mode_amplitude(self, solution):
        """McNally et al.'s measure of the seeded mode, of a Solution (`amplitude_of`)."""
        return amplitude_of(*(solution[q].values for q in ("x", "y", "vy")), volumes(solution))


def amplitude_of(x, y, vy, vol):
    """McNally et al.'s measure of the seeded mode: the y velocity's sin and cos
    projections on 4 pi x, weighted by e^(-4 pi |y - 1/4|) about the nearer layer and by
    the volume; 2 sqrt(S^2 + C^2) / D. Equal to the seed's amplitude at t = 0."""
    d = np.where(y < 0.5, np.exp(-4.0 * math.pi * np.abs(y - 0.25)),
                 np.exp(-4.0 * math.pi * np.abs(1.0 - y - 0.25))) * vol
    s = np.sum(vy * np.sin(4.0 * math.pi * x) * d)
    c = np.sum(vy * np.cos(4.0 * math.pi * x) * d)
    return 2.0 * math.sqrt(s * s + c * c) / np.sum(d)
