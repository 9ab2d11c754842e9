"""The time step, written once: the phases of a kick-drift-kick step in their order,
which every time loop runs (the CPU's; on the card the one-block, cooperative-grid and
batched loops and the step launched per phase).

A loop supplies the phases as it runs them, each a function of (step, s, w) that does
its work for every particle and returns when the loop may go on (after a barrier, where
the loop has threads to wait for): `advance` (the first kick and the drift), `sort` (the
cells, and the carried fields in cell order), `density`, `forces` (and the least step
limit into ctl[DT_MIN]), `correct` (the second kick and the lowest failure code) and
`finish` (t, the next dt, the end); and `done(s)`, whether the run has ended. `s` is the
state record (sph.state), `w` what the loop's sort works in, `step` the step's number
within this call (clock marks)."""
from sph.state import DONE


def make_step_plan(jit, phases, density_pass):
    """(rates, time_loop) compiled with `jit` from a loop's phases (a mapping by name):
    rates(step, s, w) sorts and takes the density and the forces, True unless the run has
    ended (a run's first rates come from it); time_loop(steps, s, w) advances `steps` steps,
    fewer where the run ends."""
    advance, sort, density, forces, correct, finish, done = (
        phases[k] for k in ("advance", "sort", "density", "forces", "correct", "finish", "done"))

    @jit
    def rates(step, s, w):
        sort(step, s, w)
        if done(s):
            return False
        if density_pass:  # continuity density skips it, unless a term takes its sums
            density(step, s, w)
        forces(step, s, w)
        return True

    @jit
    def time_loop(steps, s, w):
        for step in range(steps):
            if step > 0:  # the previous step's close, here so that a loop can fold it into this step's start
                finish(step, s, w)
            advance(step, s, w)
            if not rates(step, s, w):
                break
            correct(step, s, w)
        finish(steps, s, w)

    return rates, time_loop


def ended(s):
    return s.ctl[DONE] != 0.0
