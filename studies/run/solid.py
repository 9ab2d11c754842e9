"""Run a solid scene: the Solution of the final state with its stress, and what the
problem's measures need from the way there (the piston: the waves' positions at half
time, so that their speeds come from two frames)."""
import numpy as np
import xarray as xr

from sph import engine
from studies import scenes
from studies.report.solid import wave_positions
from studies.run import particles


def run_piston(problem, method, backend="auto"):
    """(Solution, engine result) of the piston, with attrs dx, t_mid and the waves'
    positions then (x_precursor_mid, x_plastic_mid)."""
    scene = scenes.build(problem, method)
    result = engine.run(scene, backend=backend, snapshots=1)
    sol = particles.to_solution(result, problem, method, scene)
    dx = problem.spacing(method["n"])
    mid = result["frames"][0]
    fluid = mid["kind"] == 0
    p = engine.pressure(mid, problem.gamma, scene.terms)[fluid]
    sigma = particles.solid_fields(mid, p, scene.dim, fluid)["sigma_xx"]
    xe, xp = wave_positions(mid["pos"][0][fluid], sigma, dx, problem.solution)
    return sol.assign_attrs(dx=dx, t_mid=float(mid["t"]), x_precursor_mid=xe, x_plastic_mid=xp), result


# samples of the plate's tip over the run: some 150 a period over two and a half
FRAMES = 400


def run_plate(problem, method, backend="auto", frames=FRAMES):
    """(Solution, engine result) of the plate, with its tip's deflection along `time`:
    tip_y, the mean height of the free end's column of particles."""
    scene = scenes.build(problem, method)
    dx = problem.spacing(method["n"])
    tip = scene.pos[0] > problem.plate["length"] - dx
    times, heights = [0.0], [float(np.mean(scene.pos[1][tip]))]

    def take(frame):
        times.append(frame["t"])
        heights.append(float(np.mean(frame["pos"][1][tip])))

    result = engine.run(scene, backend=backend, snapshots=frames - 2, on_frame=take)
    take(dict(result["state"], t=result["t"]))
    sol = particles.to_solution(result, problem, method, scene)
    tip_y = xr.DataArray(np.array(heights) - heights[0], dims="time", coords={"time": np.array(times)},
                         attrs={"long_name": "tip deflection: the free end's mean height", "units": "m"})
    return sol.assign(tip_y=tip_y).assign_attrs(dx=dx, period_thin_plate=problem.period,
                                                tip_speed=problem.tip_speed), result
