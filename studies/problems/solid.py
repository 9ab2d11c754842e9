"""Solids with strength: a material table (density, bulk and shear moduli, von Mises'
yield and Johnson & Cook's hardening) and the elastic-plastic piston.

Piston: a bar of the problem's length, at rest in its own frame, struck by a piston at
`speed`; set up in the piston's frame, the bar moving at -speed onto the wall at x = 0
(boundary = "reflective": the wall is the bar's mirror image, the symmetry plane of two
bars colliding). Uniaxial strain: in 2D and 3D the bar is extruded along periodic
transverse axes, so that the d-dimensional stress must reproduce the 1D one. Reference:
the exact two-wave solution (reference.piston). Particles: a line of n at the centres of
equal cells over the bar, each of mass rho0 dx; the domain beyond the bar's far end is
empty (the waves never reach it)."""
from dataclasses import dataclass, field, replace
import math

import numpy as np

from studies.io.errors import InputError
from studies.problems.base import Lattice, Problem, extruded, no_auto_domain, number, table
from sph.kernels import SUPPORT

MATERIAL_KEYS = frozenset({"rho0", "bulk", "shear", "young", "poisson", "yield", "jc_b", "jc_n", "jc_c", "jc_m",
                           "t_melt", "t_room", "heat_capacity"})
# what Johnson & Cook's strain-rate and thermal factors take where the table has no value:
# no rate hardening, no softening
JC_DEFAULTS = {"jc_c": 0.0, "jc_m": 1.0, "t_melt": 0.0, "t_room": 294.0, "heat_capacity": 0.0}
BAR_KEYS = frozenset({"length", "speed"})


def material(data):
    """The checked material table: rho0, the moduli as bulk (K) and shear (G) or as young
    (E) and poisson (nu), and for plasticity yield (Y, Johnson & Cook's A; 0 where the
    table has none: an elastic solid) with the optional hardening jc_b (B, default 0)
    and jc_n (n, default 1), and for the term johnson-cook the strain-rate coefficient
    jc_c (C), the thermal exponent jc_m (m), t_melt and t_room (K) and heat_capacity
    (J / (kg K)) (JC_DEFAULTS where absent)."""
    table_ = table(data, "material", MATERIAL_KEYS,
                   "rho0 and bulk, shear or young, poisson (yield, jc_b, jc_n, jc_c, jc_m, t_melt, t_room, heat_capacity)")
    out = {"rho0": number(table_, "rho0", "material.", positive=True)}
    if "young" in table_ or "poisson" in table_:
        if "bulk" in table_ or "shear" in table_:
            raise InputError("material: give the moduli as bulk and shear or as young and poisson, not both")
        young = number(table_, "young", "material.", positive=True)
        nu = number(table_, "poisson", "material.")
        if not -1.0 < nu < 0.5:
            raise InputError(f"material.poisson = {nu!r}: must lie in (-1, 0.5)")
        out["bulk"], out["shear"] = young / (3.0 * (1.0 - 2.0 * nu)), young / (2.0 * (1.0 + nu))
    else:
        out.update({k: number(table_, k, "material.", positive=True) for k in ("bulk", "shear")})
    out["yield"] = number(table_, "yield", "material.", positive=True) if "yield" in table_ else 0.0
    out["jc_b"] = number(table_, "jc_b", "material.", nonneg=True) if "jc_b" in table_ else 0.0
    out["jc_n"] = number(table_, "jc_n", "material.", positive=True) if "jc_n" in table_ else 1.0
    for key, default in JC_DEFAULTS.items():
        out[key] = number(table_, key, "material.", positive=key == "jc_m", nonneg=True) if key in table_ else default
    return out


def engine_constants(mat):
    """The engine's Scene constants of a material."""
    return {"rho0": mat["rho0"], "c0": math.sqrt(mat["bulk"] / mat["rho0"]), "shear": mat["shear"],
            "yield_stress": mat["yield"], "jc_b": mat["jc_b"], "jc_n": mat["jc_n"],
            **{key: mat[key] for key in JC_DEFAULTS}}


@dataclass(frozen=True, kw_only=True)
class Solid(Problem):
    """What the solid kinds share: the material, its bulk sound speed and moduli, a body
    at rest at rho0 unless a kind moves it, no internal energy (a solid's pressure does
    not depend on it) and the engine's constants."""
    material: dict = field(default_factory=dict)

    @property
    def c0(self):
        return math.sqrt(self.material["bulk"] / self.material["rho0"])

    @property
    def young_poisson(self):
        k, g = self.material["bulk"], self.material["shear"]
        return 9.0 * k * g / (3.0 * k + g), (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g))

    def initial(self, x):
        x = np.asarray(x, dtype=np.float64)
        return np.array([np.full_like(x, self.material["rho0"]), np.zeros_like(x), np.zeros_like(x)])

    def particle_energy(self, x, e, lattice, method):
        return np.zeros_like(x)

    def constants(self):
        return engine_constants(self.material)


@dataclass(frozen=True, kw_only=True)
class Piston(Solid):
    bar: dict = field(default_factory=dict)  # length, speed

    kind = "piston"
    KEYS = frozenset({"material", "bar"})
    DIMS = (1, 2, 3)

    @classmethod
    def from_data(cls, data, common):
        mat = material(data)
        if mat["yield"] == 0.0:
            raise InputError("material.yield: missing (the piston's plastic wave needs a yield stress)")
        bar = table(data, "bar", BAR_KEYS, "length, speed")
        bar = {k: number(bar, k, "bar.", positive=True) for k in BAR_KEYS}
        if common["boundary"] != "reflective":
            raise InputError(f"boundary = {common['boundary']!r}: the piston is the wall at x = 0 (reflective)")
        a, b = common["domain"]
        if a != 0.0 or b < bar["length"]:
            raise InputError(f"domain = {[a, b]}: must start at the wall, x = 0, and hold the bar "
                             f"(length {bar['length']})")
        return cls(material=mat, bar=bar, **common)

    def at_speed(self, v):
        return replace(self, bar=dict(self.bar, speed=float(v)))

    @property
    def reference(self):
        return "piston"

    @property
    def solution(self):
        from reference.piston import piston
        mat = self.material
        return piston(mat["rho0"], self.c0, mat["shear"], mat["yield"], self.bar["speed"])

    def initial(self, x):
        rho, v, p = super().initial(x)
        return np.array([rho, v - self.bar["speed"], p])

    def exact(self, x, t):
        out = self.solution.profile(x, t)
        out["p"] = self.c0**2 * (out["rho"] - self.material["rho0"])
        out["e"] = np.zeros_like(out["rho"])
        return out

    def spacing(self, n):
        return self.bar["length"] / n

    def lattice(self, method):
        no_auto_domain(method, "")
        n = method["n"]
        dx = self.spacing(n)
        x = (np.arange(n) + 0.5) * dx
        line = Lattice(x, np.full(n, dx), np.zeros(n, bool), self.material["rho0"] * dx, n)
        h = method["h"] or method["eta"] * dx
        return extruded(line, self.dim, SUPPORT * h)
