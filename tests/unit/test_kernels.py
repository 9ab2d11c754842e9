"""Kernels: unit normalisation in 1, 2, 3 dimensions, dW/dr is the derivative of W,
compact support 2h."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from sph.kernels import KERNELS, make_kernel

SURFACE = {1: lambda r: 2.0, 2: lambda r: 2 * math.pi * r, 3: lambda r: 4 * math.pi * r * r}


@pytest.mark.parametrize("name", KERNELS)
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_normalised_and_derivative_consistent(name, dim):
    w, dwdr = make_kernel(name, dim)
    h = 0.37
    x = 1.0 / h  # both take the inverse length
    total, _ = quad(lambda r: w(r, x) * SURFACE[dim](r), 0.0, 2 * h, points=[h], epsabs=1e-14)
    assert total == pytest.approx(1.0, abs=1e-10)
    for r in np.linspace(0.01, 1.99, 37) * h:
        fd = (w(r + 1e-7, x) - w(r - 1e-7, x)) / 2e-7
        assert dwdr(r, x) == pytest.approx(fd, rel=1e-5, abs=1e-6 / h ** (dim + 1))
    assert w(2 * h, x) == 0.0 and dwdr(2.5 * h, x) == 0.0 and w(0.0, x) > 0.0


def test_unknown_kernel_is_named():
    with pytest.raises(ValueError, match="kernel = 'gauss'"):
        make_kernel("gauss", 1)
