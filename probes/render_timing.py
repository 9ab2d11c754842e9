"""What a render and an animation cost on this machine: the exact Sedov 3D and Gresho
solutions on lattices of about 1e5 and 1e6 particles (studies.io.solution.exact_on_lattice),
each drawn `--repeats` times to a PNG (pyvista off screen, studies.report.render), and a 40-frame GIF's cost: 40 renders
to images at that size plus joining and writing them. Prints a table (median, min, max)
and writes a dataset.

    python -m probes.render_timing [--sizes 1e5 1e6] [--repeats 3] [--out FILE.nc]
"""
import argparse
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from studies import problems
from studies.io.errors import script
from studies.io.solution import exact_on_lattice, write_netcdf

FRAMES = 40


def timed(fn, repeats):
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e5, 1e6])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="render_timing.nc")
    args = ap.parse_args(argv)
    from PIL import Image
    from studies.io.solution import positions, volumes
    from studies.report import render
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("sedov-3d", "gresho"):
            for size in args.sizes:
                problem = problems.load(name)
                sol = exact_on_lattice(problem, round(size ** (1.0 / problem.dim)))
                n = sol.sizes["x"]
                png = timed(lambda: render.render(sol, problem, Path(tmp) / "frame.png"), args.repeats)
                pos, rho = positions(sol), sol["rho"].values
                spacing = volumes(sol) ** (1.0 / pos.shape[0])
                start = time.perf_counter()
                shots = [Image.fromarray(render.draw(pos, rho, spacing, sol.attrs["t"], problem, "density"))
                         .reduce(2).quantize(colors=128) for _ in range(FRAMES)]
                shots[0].save(Path(tmp) / "movie.gif", save_all=True, append_images=shots[1:], duration=150)
                movie = time.perf_counter() - start
                rows.append((name, n, png, movie))
                print(f"{name:9s} {n:8d} particles: render {np.median(png):6.2f} s "
                      f"(min {min(png):.2f}, max {max(png):.2f}), {FRAMES}-frame GIF {movie:7.1f} s", flush=True)
    ds = xr.Dataset({"render_s": (("case", "repeat"), [r[2] for r in rows]),
                     "gif_s": ("case", [r[3] for r in rows]), "particles": ("case", [r[1] for r in rows]),
                     "problem": ("case", [r[0] for r in rows])},
                    attrs={"machine": platform.processor() or platform.machine(), "frames": FRAMES,
                           "note": "render: one PNG; gif: FRAMES renders to images, joined and written"})
    print(f"wrote {write_netcdf(ds, args.out)}")


if __name__ == "__main__":
    script(main)
