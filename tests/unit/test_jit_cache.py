"""What is compiled once and kept on disk: the CPU backend's loops (sph/jit_cache.py) load
bit for bit and their key moves with anything they are compiled from, and numba's own
`cache=True` serves only functions it can tell are stale."""
import importlib
import inspect
import pkgutil
import shutil
from pathlib import Path

import numba
import numpy as np
from numba.core.caching import FunctionCache

import sph
from sph import cpu, engine, jit_cache
from sph.bodies import make_bodies
from sph.state import DONE, STEPS


def _scene(terms=("summation-density", "momentum", "energy", "monaghan-viscosity")):
    x = np.linspace(0.0, 1.0, 40)
    rho = np.where(x < 0.5, 1.0, 0.5)
    scene = engine.Scene(pos=x[None, :], vel=np.zeros((1, 40)), rho=rho, e=np.full(40, 1.5),
                         m=rho / 40, h=np.full(40, 0.06), gamma=1.4, t_end=0.1, domain=(0.0, 1.0), terms=terms)
    scene.validate()
    return scene


def _run(bodies, scene, compiled):
    be = cpu.CpuBackend(dict(bodies, cpu=compiled), scene.n)
    be.load(engine.initial_state(scene))
    be.init()
    be.run_steps(500)
    return be.fetch(("pos", "vel", "rho", "e", "h", "ctl"))


def test_a_second_build_loads_the_loops_and_runs_bit_for_bit(tmp_path, monkeypatch):
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("SPH_VERIFY_JIT_CACHE", "1")  # on even where the suite runs with it off
    scene = _scene()
    bodies = engine.compiled_bodies(scene)
    first = cpu.build(bodies)
    folder = Path(first[1]._cache._cache_path)
    folder.mkdir(parents=True, exist_ok=True)
    stale = folder / "step.make_step_plan.locals.time_loop-40.py311-0123456789ab-0123456789abcdef.1.nbc"
    stale.write_bytes(b"an older engine's loop")
    compiled = _run(bodies, scene, first)
    assert not stale.exists()  # the first save in a folder removes other tags' files
    assert sum(first[1].stats.cache_misses.values()) == 1 and not first[1].stats.cache_hits
    assert len(list(tmp_path.rglob("*time_loop*.nbc"))) == 1
    second = cpu.build(bodies)
    loaded = _run(bodies, scene, second)
    assert sum(second[1].stats.cache_hits.values()) == 1 and not second[1].stats.cache_misses
    assert sum(second[0].stats.cache_hits.values()) == 1
    for k in compiled:
        np.testing.assert_array_equal(loaded[k], compiled[k], err_msg=k)
    assert compiled["ctl"][DONE] == 1.0 and compiled["ctl"][STEPS] > 10  # ran to t_end


def test_the_key_moves_with_the_scene_the_function_and_the_sources(tmp_path):
    spec = engine.compiled_bodies(_scene())["spec"]
    key = jit_cache.key_of(spec, "time_loop")
    assert key == jit_cache.key_of(spec, "time_loop")
    assert key != jit_cache.key_of(spec, "rates")
    assert key != jit_cache.key_of(engine.compiled_bodies(_scene(("summation-density", "momentum", "energy")))["spec"], "time_loop")
    # free and open ends compile alike, so they share a key whichever a process met first
    free, open_ends = (make_bodies(1, "cubic", frozenset(_scene().terms), (b,), 4)["spec"] for b in ("free", "open"))
    assert free == open_ends
    copy = tmp_path / "sph"
    shutil.copytree(Path(sph.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert jit_cache.sources_digest(copy) == jit_cache.sources_digest(Path(sph.__file__).parent)
    kernels = copy / "kernels.py"
    kernels.write_text(kernels.read_text().replace("2.0", "2.0 ", 1))
    assert jit_cache.sources_digest(copy) != jit_cache.sources_digest(Path(sph.__file__).parent)


def test_pruning_removes_only_this_caches_files_of_other_tags(tmp_path):
    tag = jit_cache.build_tag()
    names = [f"cpu.build.locals.evaluate-98.py311-{tag}-{'a' * 16}.1.nbc",
             f"cpu.build.locals.evaluate-98.py311-{tag}-{'a' * 16}.nbi",
             "fluxes.hllc_flux-28.py311.1.nbc", "fluxes.hllc_flux-28.py311.nbi", "cpu.cpython-311.pyc"]
    old = [f"cpu.build.locals.evaluate-97.py311-{'0' * 12}-{'a' * 16}.1.nbc",
           f"bodies.make_bodies.locals.finish-490.py311-{'f' * 12}-{'b' * 16}.nbi"]
    for name in names + old:
        (tmp_path / name).write_bytes(b"x")
    jit_cache.prune(tmp_path, tag)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


def test_without_a_writable_folder_it_compiles_as_before(monkeypatch):
    monkeypatch.setenv("SPH_VERIFY_JIT_CACHE", "1")
    monkeypatch.setattr(jit_cache._KeyedCache._impl_class, "_locator_classes", [])
    compiled = numba.njit(lambda a: a + 1)
    jit_cache.install(compiled, ("any",))
    assert not isinstance(compiled._cache, jit_cache._KeyedCache) and compiled(1) == 2


def test_it_is_off_when_asked(monkeypatch):
    monkeypatch.setenv("SPH_VERIFY_JIT_CACHE", "0")
    compiled = numba.njit(lambda a: a)
    jit_cache.install(compiled, ("any",))
    assert not isinstance(compiled._cache, jit_cache._KeyedCache)


def _calls(dispatcher):
    """The dispatchers a compiled function names: globals, and attributes of modules it names."""
    func = dispatcher.py_func
    names = func.__code__.co_names
    found = []
    for name in names:
        value = func.__globals__.get(name)
        if isinstance(value, numba.core.registry.CPUDispatcher):
            found.append(value)
        elif inspect.ismodule(value):
            found += [getattr(value, n) for n in names
                      if isinstance(getattr(value, n, None), numba.core.registry.CPUDispatcher)]
    return found


def test_a_function_numba_caches_calls_only_its_own_file():
    # numba checks only the defining file's stamp, so a cached caller keeps a callee from
    # another file as it was compiled (reference/fluxes.exact_flux kept riemann.py's old
    # star state once riemann.py was edited: L1(rho) 0.039 against 0.055 from a clean cache)
    import reference
    cached = []
    for info in pkgutil.iter_modules(reference.__path__):
        module = importlib.import_module(f"reference.{info.name}")
        cached += [f for f in vars(module).values()
                   if isinstance(f, numba.core.registry.CPUDispatcher) and type(f._cache) is FunctionCache
                   and f.py_func.__module__ == module.__name__]
    assert len(cached) >= 10
    for f in cached:
        for callee in _calls(f):
            assert callee.py_func.__module__ == f.py_func.__module__, \
                f"{f.py_func.__module__}.{f.py_func.__name__} is cached and calls {callee.py_func.__module__}.{callee.py_func.__name__}"


def test_two_processes_name_their_compiled_functions_apart():
    """Code from two processes' compiles, loaded into one, must not define one symbol
    twice (numba's names carry a per-process counter): each process starts it at its own
    random offset. Before, loading a 2D pressure-energy scene's loops and a 1D Sod's,
    compiled in different processes, into one crashed it."""
    import subprocess
    import sys
    probe = ("import sph.jit_cache; from numba.core.bytecode import FunctionIdentity; "
             "print(next(FunctionIdentity._unique_ids))")
    first, second = (int(subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                                        check=True).stdout) for _ in range(2))
    assert first != second and min(first, second) >= 1 << 20
