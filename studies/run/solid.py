"""Run a solid scene: the Solution of the final state with its stress, and what the
problem's measures need from the way there (the piston: the waves' positions at half
time, so that their speeds come from two frames)."""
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
