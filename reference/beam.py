"""The first bending period of a clamped-free plate in plane strain: the thin-plate
(Euler-Bernoulli) formula and Timoshenko's beam, which adds shear deformation and rotary
inertia and so says how far the thin-plate period is from a plate as thick as Gray's
(thickness a tenth of its length).

Timoshenko's equations per unit width, A = H, I = H^3 / 12, the plate modulus E / (1 -
nu^2) and the shear modulus G with the shear factor kappa:
rho A w_tt = kappa G A (w_xx - psi_x), rho I psi_tt = E' I psi_xx + kappa G A (w_x - psi),
clamped (w = psi = 0) at x = 0 and free at x = L. Solved by Rayleigh-Ritz on the energies,
w and psi each a sum of x P_k(2 x / L - 1) (Legendre polynomials, zero at the clamp; the
free end's conditions are natural), integrated by Gauss-Legendre quadrature; the lowest
eigenvalue converges from above as the degree grows."""
import math

import numpy as np
from numpy.polynomial import legendre
from scipy.linalg import eigh

KL1 = 1.8751040687119611  # the first root of 1 + cos(kL) cosh(kL) = 0


def thin_plate_period(young, nu, rho, length, thickness, kl=KL1):
    """2 pi / omega, omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), k = kl / L."""
    k = kl / length
    return 2.0 * math.pi / math.sqrt(young * thickness**2 * k**4 / (12.0 * rho * (1.0 - nu * nu)))


def _basis(xi, degree):
    """phi_k(xi) = xi P_k(2 xi - 1) and d phi_k / d xi, k < degree, at points xi in [0, 1]."""
    s = 2.0 * xi - 1.0
    phi = np.empty((degree, xi.size))
    dphi = np.empty((degree, xi.size))
    for k in range(degree):
        c = np.zeros(k + 1)
        c[k] = 1.0
        p, dp = legendre.legval(s, c), legendre.legval(s, legendre.legder(c))
        phi[k], dphi[k] = xi * p, p + 2.0 * xi * dp
    return phi, dphi


def timoshenko_period(young, nu, rho, length, thickness, kappa=5.0 / 6.0, degree=16, rotary=True):
    """The first clamped-free period of Timoshenko's plate strip (rotary=False drops the
    rotary inertia; kappa -> inf with it gives the thin-plate period)."""
    area, inertia = thickness, thickness**3 / 12.0
    bending = young / (1.0 - nu * nu) * inertia
    shear = kappa * young / (2.0 * (1.0 + nu)) * area
    xi, wq = legendre.leggauss(2 * degree + 8)
    xi, wq = 0.5 * (xi + 1.0), 0.5 * wq  # on [0, 1]
    phi, dphi = _basis(xi, degree)
    dphi = dphi / length  # d/dx
    wq = wq * length

    def gram(a, b):
        return (a * wq) @ b.T

    kww = shear * gram(dphi, dphi)
    kwp = -shear * gram(dphi, phi)
    kpp = bending * gram(dphi, dphi) + shear * gram(phi, phi)
    stiffness = np.block([[kww, kwp], [kwp.T, kpp]])
    mass_w = rho * area * gram(phi, phi)
    mass_p = (rho * inertia if rotary else 0.0) * gram(phi, phi)
    if not rotary:  # psi carries no mass: condense it out
        stiffness = kww - kwp @ np.linalg.solve(kpp, kwp.T)
        omega2 = eigh(stiffness, mass_w, eigvals_only=True)[0]
    else:
        mass = np.block([[mass_w, np.zeros_like(mass_w)], [np.zeros_like(mass_p), mass_p]])
        omega2 = eigh(stiffness, mass, eigvals_only=True)[0]
    return 2.0 * math.pi / math.sqrt(omega2)
