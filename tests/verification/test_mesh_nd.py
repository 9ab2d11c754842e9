"""The 2D/3D split MUSCL-Hancock mesh against exact solutions and its own invariants:
its order on the smooth isentropic vortex, Sedov's front, mirror symmetry and
conservation to round-off, and the 1D solver's answer on a planar problem."""
import numpy as np
import pytest

from reference import finite_volume, finite_volume_nd
from studies import problems
from studies.io import norms
from studies.run import mesh, mesh_nd


def grid(sol, problem, field):
    """A 2D Solution's field on its (ny, nx) cell grid."""
    dx, a = sol.attrs["dx"], problem.domain[0]
    i = np.rint((sol["x"].values - a) / dx - 0.5).astype(int)
    j = np.rint((sol["y"].values - a) / dx - 0.5).astype(int)
    out = np.full((j.max() + 1, i.max() + 1), np.nan)
    out[j, i] = sol[field].values
    return out


def test_second_order_on_the_isentropic_vortex():
    """The issue's target: order >= 1.9 in L1(rho) (a second-order scheme on a smooth
    flow), here over 32^2 ... 128^2; the vortex carried once across its box."""
    problem = problems.load("isentropic-vortex")
    cells = (32, 64, 128)
    errs = [norms.errors(mesh.run_reference(problem, "muscl", n), problem)["L1"]["rho"] for n in cells]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders >= 1.9), (errs, orders)


def test_sedov_2d_front_at_256_squared():
    """The issue's target: the shock radius within 0.5% of the similarity solution at
    256^2 (reference/sedov.py; the front as the shells' half-height point)."""
    problem = problems.load("sedov-2d")
    sol = mesh.run_reference(problem, "muscl", 256)
    front, _ = norms.blast_front(sol, problem)
    exact = norms.exact_front(problem, sol.attrs["t"])
    assert abs(front / exact - 1.0) <= 0.005, (front, exact)


def test_a_symmetric_blast_stays_mirror_symmetric():
    """Sedov's blast is symmetric under x -> -x and y -> -y: the split scheme keeps both
    to round-off (x <-> y it does not: the sweeps' order differs between the axes)."""
    problem = problems.load("sedov-2d")
    sol = mesh.run_reference(problem, "muscl", 48)
    rho, vx, vy = (grid(sol, problem, q) for q in ("rho", "v", "vy"))
    scale = np.abs(rho).max()
    assert np.abs(rho - rho[:, ::-1]).max() <= 1e-13 * scale
    assert np.abs(rho - rho[::-1, :]).max() <= 1e-13 * scale
    assert np.abs(vx + vx[:, ::-1]).max() <= 1e-13 * np.abs(vx).max()
    assert np.abs(vy + vy[::-1, :]).max() <= 1e-13 * np.abs(vy).max()


def totals(w, g):
    rho, v, p = w[0], w[1:4], w[4]
    return np.array([rho.sum(), *(rho * v).sum(axis=1), (p / (g - 1.0) + 0.5 * rho * (v * v).sum(axis=0)).sum()])


@pytest.mark.parametrize("scheme", ["muscl", "godunov"])
def test_periodic_box_conserves_mass_momentum_and_energy(scheme):
    """Every face's flux leaves one cell and enters the other: with periodic boundaries
    the totals stay to round-off (relative to each total's scale)."""
    problem = problems.load("isentropic-vortex")
    pos, shape, dx, boundary = mesh_nd.cells_of(problem, 32)
    w0 = mesh_nd.initial_state(problem, pos, dx)
    out = finite_volume_nd.solve(w0, shape, dx, 100.0, problem.gamma, scheme=scheme, boundary=boundary,
                                 max_steps=60)
    before, after = totals(w0, problem.gamma), totals(out["w"], problem.gamma)
    scale = np.array([before[0], before[0], before[0], before[0], before[4]])  # momenta: the mass times |v| ~ 1
    assert np.all(np.abs(after - before) <= 1e-13 * scale), (before, after)


@pytest.mark.parametrize("dim", [2, 3])
def test_planar_problem_gives_the_1d_solution(dim):
    """Sod's tube along x, uniform across periodic rows: the split mesh gives the 1D
    solver's cells to round-off (its transverse sweeps change a cell only by the round
    trip through the conserved variables)."""
    problem = problems.load("sod")
    n, rows = 100, 4
    a, b = problem.domain
    dx = (b - a) / n
    w1 = problem.initial(a + dx * (np.arange(n) + 0.5))
    one = finite_volume.solve(w1, dx, problem.t_end, problem.gamma)
    shape = (n,) + (rows,) * (dim - 1)
    w0 = np.zeros((5, n * rows ** (dim - 1)))
    w0[[0, 1, 4]] = np.tile(w1, rows ** (dim - 1))
    boundary = (("transmissive",) * 2,) + (("periodic",) * 2,) * (dim - 1)
    out = finite_volume_nd.solve(w0, shape, dx, problem.t_end, problem.gamma, boundary=boundary)
    assert out["steps"] == one["steps"]
    w = out["w"][[0, 1, 4]].reshape(3, -1, n)
    assert np.abs(out["w"][2:4]).max() == 0.0
    assert np.abs(w - one["w"][:, None, :]).max() <= 1e-12 * np.abs(one["w"]).max()
