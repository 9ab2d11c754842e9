"""Which time loop the CUDA backend gives a scene of n particles: a host-side choice,
so no GPU is needed. A grid loop that cannot launch sets the preference to "block"."""
import pytest

from sph import cuda as sph_cuda


@pytest.mark.parametrize("preferred, n, loop", [
    ("grid", 800, "grid"), ("grid", sph_cuda.GRID_LOOP_MAX, "grid"), ("grid", sph_cuda.GRID_LOOP_MAX + 1, "phases"),
    ("block", 800, "block"), ("block", sph_cuda.ONE_BLOCK_MAX, "block"),
    ("block", sph_cuda.ONE_BLOCK_MAX + 1, "phases"), ("phases", 800, "phases")])
def test_loop_for_a_scene_size(monkeypatch, preferred, n, loop):
    monkeypatch.setattr(sph_cuda, "SMALL_SCENE_LOOP", preferred)
    assert sph_cuda._loop_for(n) == loop
