"""The CPU loop's thread choice, on a stand-in loop whose speed depends on its thread
count as a real loop's does alone (faster on all threads) or beside busy processes
(far slower on all threads). The stand-in advances a clock of its own, which the choice
reads instead of the wall clock: what it chooses then depends on the speeds alone, not
on what else the machine runs."""
import types

import numba
import pytest

from sph import threads
from sph.threads import ThreadChoice

pytestmark = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="one thread: nothing to choose")


class StandIn:
    """A loop of `total` steps taking `on_all` or `on_one` seconds a step on its clock."""

    def __init__(self, on_all, on_one, total):
        self.on_all, self.on_one, self.left, self.done, self.now = on_all, on_one, total, 0, 0.0

    def run(self, steps):
        steps = min(steps, self.left)
        many = numba.get_num_threads() > 1
        self.now += steps * (self.on_all if many else self.on_one)
        self.left -= steps
        self.done += steps


@pytest.fixture
def stand_in(monkeypatch):
    """make(on_all, on_one, total): a StandIn whose clock the thread choice reads."""
    def make(on_all, on_one, total):
        loop = StandIn(on_all, on_one, total)
        monkeypatch.setattr(threads, "time", types.SimpleNamespace(perf_counter=lambda: loop.now))
        return loop
    return make


def drive(choice, loop, chunk=64):
    while loop.left > 0:
        choice.run(loop.run, chunk, lambda: loop.done)


@pytest.mark.parametrize("on_all,on_one,most_on", [(2e-4, 1e-3, "all"), (4e-3, 4e-4, "one")])
def test_the_loop_runs_mostly_on_the_faster_count(monkeypatch, stand_in, on_all, on_one, most_on):
    monkeypatch.setattr(ThreadChoice, "_crowded", lambda self: False)
    choice, loop = ThreadChoice(), stand_in(on_all, on_one, 1500)
    drive(choice, loop)
    assert loop.done == 1500 and sum(choice.used.values()) == 1500
    faster = choice.most if most_on == "all" else 1
    assert choice.used[faster] >= 0.9 * 1500, choice.used


def test_a_crowded_machine_never_tries_all_threads(monkeypatch, stand_in):
    monkeypatch.setattr(ThreadChoice, "_crowded", lambda self: True)
    choice, loop = ThreadChoice(), stand_in(2e-4, 4e-4, 600)
    drive(choice, loop)
    assert choice.used == {1: 600, choice.most: 0}


@pytest.mark.parametrize("policy,count", [("all", "most"), ("one", 1)])
def test_a_fixed_policy_keeps_its_count(stand_in, policy, count):
    choice, loop = ThreadChoice(policy), stand_in(1e-5, 1e-5, 200)
    drive(choice, loop)
    assert choice.used[choice.most if count == "most" else count] == 200


def test_an_unknown_policy_is_named():
    with pytest.raises(ValueError, match="threads = 'some'"):
        ThreadChoice("some")
