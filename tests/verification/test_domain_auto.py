"""domain = "auto" models only the particles that can reach the analysis window by
t_end: the window's errors must not change (< 0.1% of their value), with fewer particles.
Noh's implosion in 2D keeps the disc of the gas that falls into the window by t_end."""
import pytest

from studies.io import norms
from studies.run import particles
from studies import scenes
from studies.cli import main


@pytest.mark.parametrize("name,n", [("sod-seed", None), ("liu-liu", None),
                                    pytest.param("noh-2d", 50, marks=pytest.mark.slow)])  # a compile of its own: 33 s
def test_trimmed_domain_keeps_the_window_errors(name, n):
    problem, method = scenes.method_for(name, {} if n is None else {"n": n})
    full, _ = particles.run_sph(problem, method, backend="cpu")
    auto, _ = particles.run_sph(problem, dict(method, domain="auto"), backend="cpu")
    ef, ea = norms.errors(full, problem)["L1"], norms.errors(auto, problem)["L1"]
    for q in ef:
        assert abs(ea[q] - ef[q]) < 1e-3 * ef[q], (q, ef[q], ea[q])
    assert auto.attrs["n_fluid"] < 0.9 * full.attrs["n_fluid"]
    assert auto.attrs["full_domain_particles"] == full.attrs["n_fluid"]


def test_auto_domain_needs_open_ends(capsys):
    assert main(["run", "density-wave", "--set", "domain=auto"]) == 2
    assert "domain = 'auto'" in capsys.readouterr().err
