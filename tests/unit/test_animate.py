"""The animation's density axis covers what it draws, for any kind of problem."""
import numpy as np

from studies.report import animate
from studies import problems


def test_density_axis_covers_the_exact_peak_and_the_particles():
    sedov = problems.load("sedov")  # no left/right state; the shell is 6x the ambient density
    x = np.linspace(*sedov.domain, 2001)
    exact = [sedov.exact(x, t)["rho"] for t in (0.5, 1.0)]
    frame = {"rho": np.array([1.0, 7.0, 50.0]), "kind": np.array([0, 0, 1])}  # the frozen 50 is not drawn
    top = animate.density_top(exact, {"summation": [frame], "continuity": [frame]})
    assert top == 1.15 * 7.0
    top = animate.density_top(exact, {"summation": [dict(frame, rho=np.array([1.0, 2.0, 50.0]))]})
    assert top == 1.15 * max(e.max() for e in exact) and top > 6.0


def test_a_2d_animation_joins_both_densities_frame_by_frame(tmp_path, monkeypatch):
    """The 2D/3D animation's glue, with the engine's run replaced by one that hands over
    the initial particles as each snapshot (the renders are real): one GIF frame per
    snapshot and the final state, each the two runs side by side."""
    from PIL import Image
    from studies import scenes

    problem, method = scenes.method_for("sedov-2d", {"n": 24})
    calls = []

    def fake_run(scene, backend, snapshots, on_frame):
        calls.append(snapshots)
        state = {"pos": scene.pos, "rho": scene.rho, "m": scene.m, "kind": np.zeros(scene.n, np.int32)}
        for k in range(snapshots):
            on_frame(dict(state, t=problem.t_end * (k + 1) / (snapshots + 1)))
        return {"state": state, "t": problem.t_end}

    monkeypatch.setattr(animate.engine, "run", fake_run)
    path = animate.side_by_side(problem, method, "cpu", tmp_path / "blast.gif", frames=4)
    gif = Image.open(path)
    assert calls == [3, 3] and gif.n_frames == 4
    img = np.asarray(gif.convert("RGB")).astype(int)
    half = img.shape[1] // 2
    for side in (img[:, :half], img[:, half:]):  # each half holds a drawn box of particles
        assert np.mean(np.any(side < 230, axis=-1)) > 0.3
