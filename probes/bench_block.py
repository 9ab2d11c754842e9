"""Run on the GPU machine: the one-block time loop (k_block_loop) on sod-seed against
the threads in its block, with the registers and local (spilled) memory per thread of
the loop and of the per-phase force kernel. The block size is a compile-time constant
(shared arrays of the scan and the minimum, launch bounds), so each size runs in its own
process:

    PYTHONPATH=. python3 -m probes.bench_block THREADS [REPEATS]
"""
import statistics
import sys


def main(threads, repeats=7):
    from sph import cuda as sph_cuda
    from sph import cuda_loops, cuda_reduce, cuda_sort
    for module in (sph_cuda, cuda_loops, cuda_reduce, cuda_sort):  # each reads it when first compiled
        module.SCAN_THREADS = threads
    cuda_loops.ONE_BLOCK_JIT = {"launch_bounds": (threads,)}
    sph_cuda.SMALL_SCENE_LOOP = "block"
    from sph import engine
    from studies import scenes
    problem, method = scenes.method_for("sod-seed")
    scene = scenes.build(problem, method)
    first = engine.run(scene, backend="cuda")
    walls = [engine.run(scene, backend="cuda")["wall_s"] for _ in range(repeats)]
    built = engine.compiled_bodies(scene)["cuda"]
    loop, forces = sph_cuda.resources(built["k_block_loop"]), sph_cuda.resources(built["k_forces"])
    print(f"threads {threads:5d}  steps {first['steps']}  time loop median {statistics.median(walls) * 1e3:8.3f} ms "
          f"(min {min(walls) * 1e3:.3f}, max {max(walls) * 1e3:.3f})  per step "
          f"{statistics.median(walls) / first['steps'] * 1e6:7.1f} us  loop regs {loop['registers']} "
          f"local {loop['local_bytes']} B  | forces kernel regs {forces.get('registers', '-')}  {first['device']}",
          flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]) if len(sys.argv) > 2 else 7)
