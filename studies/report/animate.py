"""The seed article's two animations in one: summation and continuity density side by
side against the moving exact solution, as a GIF: in 1D the profiles (matplotlib), in 2D
and 3D the particles rendered (pyvista, studies.report.render) as each snapshot comes,
so that no run's states are held, on one colour scale, the exact shock drawn over them."""
from sph import engine
from studies import scenes
from studies.io.atomic import replacing

FRAMES = 40


def density_top(exact_rho, runs):
    """The y-axis top: 15% over all that is drawn, since shocks compress (Noh 4x, Sedov
    6x) and not every problem has a left and a right state to scale by."""
    import numpy as np
    shown = list(exact_rho) + [f["rho"][f["kind"] == 0] for frames in runs.values() for f in frames]
    return 1.15 * max(max(float(np.nanmax(a)) for a in shown if a.size), 1e-300)


def side_by_side(problem, method, backend, path, frames=FRAMES):
    if problem.dim > 1:
        return rendered_side_by_side(problem, method, backend, path, frames)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.animation import FuncAnimation, PillowWriter

    runs = {}
    for density in ("summation", "continuity"):
        scene = scenes.build(problem, scenes.with_density(method, density))
        result = engine.run(scene, backend=backend, snapshots=frames - 1)
        runs[density] = result["frames"] + [dict(result["state"], t=result["t"])]
    lo, hi = problem.domain
    x = np.linspace(lo, hi, 2001)
    times = [f["t"] for f in runs["summation"]]
    exact_rho = [problem.exact(x, t)["rho"] for t in times]
    top = density_top(exact_rho, runs)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    artists = []
    for ax, density in zip(axes, runs):
        ax.set_xlim(lo, hi)
        ax.set_ylim(0, top)
        ax.set_title(f"{density} density")
        ax.set_xlabel("x")
        exact, = ax.plot([], [], color="crimson", lw=1.5, label="exact")
        dots, = ax.plot([], [], ".", ms=3, color="C0" if density == "summation" else "C1", label="SPH")
        artists.append((exact, dots, runs[density]))
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_ylabel("density")
    stamp = fig.suptitle("")

    def draw(k):
        for exact, dots, frames_ in artists:
            frame = frames_[k]
            fluid = frame["kind"] == 0
            dots.set_data(frame["pos"][0][fluid], frame["rho"][fluid])
            exact.set_data(x, exact_rho[k])
        stamp.set_text(f"{problem.name}: t = {times[k]:.3f}")
        return [a for a3 in artists for a in a3[:2]] + [stamp]

    anim = FuncAnimation(fig, draw, frames=len(artists[0][2]), blit=False)
    with replacing(path) as tmp:
        anim.save(tmp, writer=PillowWriter(fps=8))
    plt.close(fig)
    return path


def rendered_side_by_side(problem, method, backend, path, frames=FRAMES):
    """The two densities' runs rendered frame by frame at half size, each pair of frames
    joined side by side, as a GIF. The colour scale is the exact density's range over
    the frames' times at the initial particles."""
    import numpy as np
    from PIL import Image
    from studies.report import render

    times = [problem.t_end * (k + 1) / frames for k in range(frames)]
    images = {}
    limits = None
    for density in ("summation", "continuity"):
        scene = scenes.build(problem, scenes.with_density(method, density))
        fluid = np.ones(scene.n, bool) if scene.frozen is None else ~np.asarray(scene.frozen, bool)
        if limits is None:
            exact = [problem.exact_at(scene.pos[:, fluid], t)["rho"] for t in [0.0] + times]
            limits = (float(min(e.min() for e in exact)), float(max(e.max() for e in exact)))
        shots = images[density] = []

        def shoot(frame, density=density, shots=shots):
            keep = frame["kind"] == 0
            spacing = (frame["m"][keep] / frame["rho"][keep]) ** (1.0 / problem.dim)
            img = render.draw(frame["pos"][:, keep], frame["rho"][keep], spacing, frame["t"], problem,
                              f"density ({density})", limits=limits)
            shots.append(Image.fromarray(img).reduce(2))

        result = engine.run(scene, backend=backend, snapshots=frames - 1, on_frame=shoot)
        shoot(dict(result["state"], t=result["t"]))
    joined = []
    for left, right in zip(images["summation"], images["continuity"]):
        pair = Image.new("RGB", (left.width + right.width, left.height), "white")
        pair.paste(left, (0, 0))
        pair.paste(right, (left.width, 0))
        joined.append(pair.quantize(colors=128))
    with replacing(path) as tmp:
        joined[0].save(tmp, save_all=True, append_images=joined[1:], duration=150, loop=0, optimize=True)
    return path


class LiquidFilm:
    """Frames of a liquid run as they come (`take(state)`, every `every`-th), rendered by
    pressure on one scale, 0 to rho0 g H (the hydrostatic range; an impact's peaks
    saturate it); `save_gif(path)`, and `save_strip(path, times)`: the frames nearest
    `times` side by side in one PNG."""

    def __init__(self, problem, every=1):
        self.problem, self.every, self.seen, self.shots = problem, every, 0, []

    def take(self, frame):
        from PIL import Image
        from studies.report import render
        self.seen += 1
        if (self.seen - 1) % self.every:
            return
        problem = self.problem
        keep = frame["kind"] == 0
        spacing = (frame["m"][keep] / frame["rho"][keep]) ** (1.0 / problem.dim)
        img = render.draw(frame["pos"][:, keep], frame["p"][keep], spacing, frame["t"], problem, "pressure",
                          limits=(0.0, problem.rho0 * problem.g * problem.H))
        self.shots.append((float(frame["t"]), Image.fromarray(img).reduce(2)))

    def save_gif(self, path):
        frames = [img.quantize(colors=128) for _, img in self.shots]
        with replacing(path) as tmp:
            frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:], duration=120, loop=0,
                           optimize=True)
        return path

    def save_strip(self, path, times):
        from PIL import Image
        chosen = [min(self.shots, key=lambda shot: abs(shot[0] - t))[1] for t in times]
        strip = Image.new("RGB", (sum(img.width for img in chosen), chosen[0].height), "white")
        x = 0
        for img in chosen:
            strip.paste(img, (x, 0))
            x += img.width
        with replacing(path) as tmp:
            strip.save(tmp, format="PNG")
        return path
