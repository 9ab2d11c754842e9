"""Run the SPH engine on a scene and return a Solution of its fluid particles."""
from sph import engine
from studies import scenes
from studies.solution import make_solution


def to_solution(result, problem, method, scene):
    st = result["state"]
    fluid = st["kind"] == 0
    rho, e = st["rho"][fluid], st["e"][fluid]
    fields = {"rho": rho, "v": st["vel"][0][fluid], "p": (problem.gamma - 1.0) * rho * e, "e": e,
              "m": st["m"][fluid], "h": st["h"][fluid]}
    return make_solution(st["pos"][0][fluid], fields, t=result["t"], solver="sph", method=method,
                         wall_s=result["wall_s"], steps=result["steps"], problem=problem.name,
                         backend=result["backend"], device=result["device"],
                         compile_s=result["compile_s"], n_particles=int(scene.n),
                         n_fluid=int(fluid.sum()))


def run_sph(problem, method, backend="auto", **kw):
    scene = scenes.build(problem, method)
    result = engine.run(scene, backend=backend, **kw)
    return to_solution(result, problem, method, scene), result
