"""Batched sweeps: three Sod scenes of different sizes advanced together in the batch
kernel give the same numbers (1e-12) and step counts as each run alone in the one-block
loop, and that loop agrees with the CPU; under numba's simulator, in a separate process."""

import pytest
import background

from sph import batch, engine
from studies import scenes


SIM_SCRIPT = "batch_sim_compare.py"  # started by conftest when collection ends


@pytest.fixture(scope="module")
def result():
    return background.result(SIM_SCRIPT)


def test_batched_cases_match_lone_runs(result):
    steps = [r["steps"][2] for r in result.values()]
    assert len(set(steps)) == 3  # each case kept its own time step
    for n, r in result.items():
        assert r["batch_size"] == 3 and r["blocks_per_case"] == 1  # the simulator's group
        assert r["steps"][0] == r["steps"][1] == r["steps"][2] > 1, n
        assert r["batch_vs_alone"] <= 1e-12, n
        assert r["cuda_vs_cpu"] <= 1e-12, n


def test_blocks_a_case_fill_the_sms_once_and_no_more_than_the_particles():
    assert batch.group_size(32, 4096, 132) == 4   # 128 of 132 SMs
    assert batch.group_size(16, 4096, 132) == 4   # 4 blocks of 1024 threads give each particle one
    assert batch.group_size(64, 4096, 132) == 2
    assert batch.group_size(32, 1000, 132) == 1   # a seed-sized case fills one block
    assert batch.group_size(200, 4096, 132) == 1  # more cases than SMs: a block each, as before
    assert batch.group_size(3, 140, 1) == 1       # the simulator


def test_mixed_specifications_do_not_batch():
    a = scenes.build(*scenes.method_for("sod", {"n": 100}))
    method = scenes.method_for("sod", {"n": 100})[1]
    b = scenes.build(*scenes.method_for("sod", {"n": 100, "terms": method["terms"] + ["artificial-conductivity"]}))
    # coefficients are read at run time: a case with another alpha batches with a
    assert batch.batch_key(scenes.build(*scenes.method_for("sod", {"n": 100, "alpha": 0.5}))) == batch.batch_key(a)
    assert batch.batch_key(a) != batch.batch_key(b)
    with pytest.raises(engine.SceneError, match="one compiled specification"):
        batch.run_batch([a, b])
    groups, alone = batch.groups([a, b, a])
    assert sorted(map(sorted, groups)) == [[0, 2], [1]] and alone == []
