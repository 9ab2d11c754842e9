"""numba-cuda's simulator (0.30.4, pinned) waits on a block's threads by polling them
round after round (BlockManager.run asks every live thread is_alive()), a loop that
holds the GIL against the threads it waits on: in sim_compare's sod-every-term, 29
million polls took 110 of its 193 s. install(), which the simulator scripts call before
any kernel runs, makes each poll first give up the GIL, so the simulated threads run:
sod-every-term 187 -> 84 s, sod-summation 126 -> 85 s on the 2-core VM. What the
threads compute and when the simulator releases a barrier are unchanged."""
import time

from numba.cuda.simulator import kernel


def install():
    is_alive = kernel.BlockThread.is_alive

    def yielding_is_alive(thread):
        time.sleep(0)  # releases the GIL
        return is_alive(thread)

    kernel.BlockThread.is_alive = yielding_is_alive
