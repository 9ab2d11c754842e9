"""The elastic-plastic piston in uniaxial strain: the exact two-wave solution of the model
sph-verify's solids solve (linear equation of state, hypoelastic deviatoric stress,
von Mises' perfect plasticity).

A bar at rest is driven by a piston at speed u_p (here seen from the piston: the bar moves
at -u_p onto a rigid wall at x = 0). In uniaxial strain the stress is a function of the
density alone along a path of compression: dS_xx/dt = (4G/3) dv/dx and drho/dt = -rho
dv/dx give S_xx = -(4G/3) ln(rho / rho0) until von Mises' limit |S_xx| = 2Y/3, reached at
rho1 = rho0 exp(Y / (2G)) (the Hugoniot elastic limit), then S_xx = -2Y/3. The axial
stress sigma = -c0^2 (rho - rho0) + S_xx steepens both the elastic precursor and the
plastic wave into shocks, whose states follow from the jump conditions for mass and
momentum, rho_a w_a = rho_b w_b and rho_a w_a (u_b - u_a) = -(sigma_b - sigma_a) (w the
speed relative to the material). The plastic wave exists when u_p exceeds the precursor's
particle speed and is slower than the precursor (checked). Wilkins' radial return gives
the same plateau, so the states are exact for the scheme's model at any strain; only
the waves' width is the scheme's."""
from dataclasses import dataclass
import math

import numpy as np


@dataclass(frozen=True)
class PistonSolution:
    """States 0 (ahead, at rest in the bar's frame), 1 (behind the elastic precursor) and 2
    (behind the plastic wave, moving with the piston): density, particle speed in the bar's
    frame, axial stress sigma_xx (tension positive) and deviatoric S_xx; the waves' speeds
    relative to the bar ahead (U1, the precursor; U2, the plastic wave)."""

    rho: tuple
    u: tuple
    sigma: tuple
    s_xx: tuple
    U1: float
    U2: float
    up: float

    def profile(self, x, t):
        """rho, v, sigma_xx, S_xx at positions x > 0 and time t, in the frame of the wall
        (the bar arriving at -u_p): the plastic wave at (U2 - u_p) t, the precursor at
        (U1 - u_p) t."""
        x = np.asarray(x, dtype=np.float64)
        state = np.where(x < (self.U2 - self.up) * t, 2, np.where(x < (self.U1 - self.up) * t, 1, 0))
        pick = np.array
        return {"rho": pick(self.rho)[state], "v": pick(self.u)[state] - self.up,
                "sigma_xx": pick(self.sigma)[state], "s_xx": pick(self.s_xx)[state]}


def piston(rho0, c0, shear, yield_stress, up):
    """The two-wave solution for a bar of density rho0, bulk sound speed c0 (K = rho0 c0^2),
    shear modulus G and yield stress Y under a piston at speed up; ValueError where up
    does not drive a plastic wave behind the precursor."""
    for name, value in (("rho0", rho0), ("c0", c0), ("shear", shear), ("yield_stress", yield_stress), ("up", up)):
        if not value > 0.0:
            raise ValueError(f"{name} = {value!r}: must be > 0")
    rho1 = rho0 * math.exp(yield_stress / (2.0 * shear))
    s1 = -2.0 * yield_stress / 3.0
    sigma1 = -c0 * c0 * (rho1 - rho0) + s1
    # precursor: u1 = U1 (1 - rho0 / rho1) and rho0 U1 u1 = -sigma1
    U1 = math.sqrt(-sigma1 / (rho0 * (1.0 - rho0 / rho1)))
    u1 = U1 * (1.0 - rho0 / rho1)
    if not up > u1:
        raise ValueError(f"up = {up!r}: at most the precursor's particle speed {u1:.6g}, the wave stays elastic")
    # plastic wave, relative to state 1: (rho2 - rho1)^2 = rho1 rho2 du^2 / c0^2 (sigma jumps by
    # -c0^2 (rho2 - rho1) at fixed S_xx), the root above rho1 of a quadratic in rho2
    du = up - u1
    a = du * du / (c0 * c0)
    b = 2.0 * rho1 + rho1 * a
    rho2 = 0.5 * (b + math.sqrt(b * b - 4.0 * rho1 * rho1))
    w1 = rho2 * du / (rho2 - rho1)  # the wave's speed relative to state 1
    U2 = u1 + w1
    if not U2 < U1:
        raise ValueError(f"up = {up!r}: the plastic wave ({U2:.6g}) overtakes the precursor ({U1:.6g})")
    sigma2 = -c0 * c0 * (rho2 - rho0) + s1
    return PistonSolution(rho=(rho0, rho1, rho2), u=(0.0, u1, up), sigma=(0.0, sigma1, sigma2), s_xx=(0.0, s1, s1),
                          U1=U1, U2=U2, up=up)
