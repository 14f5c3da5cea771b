"""The engine computes with the GIL released: another Python thread keeps running."""

import threading
import time

import numpy as np

import allan_studio


def test_other_threads_run_while_a_curve_is_computed():
    x = np.random.default_rng(5).normal(size=1 << 22)
    # Many taus: a long computation on the same buffer (the GIL-held conversion is short).
    t0 = time.perf_counter()
    allan_studio.allan_variance(x, 0.01, taus=60, input="rate")
    one_call = time.perf_counter() - t0
    assert one_call > 0.05, "a call long enough to see"
    done = threading.Event()

    def work():
        for _ in range(2):
            allan_studio.allan_variance(x, 0.01, taus=60, input="rate")
        done.set()

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    worker.start()
    longest, turns = 0.0, 0
    while not done.is_set():
        now = time.perf_counter()
        longest, last, turns = max(longest, now - last), now, turns + 1
    worker.join()
    # Held for a call, the GIL would stop this loop for the whole call; released, the loop
    # waits only for the scheduler (the engine's threads share the cores with it).
    assert turns > 1000
    assert longest < one_call / 4, (longest, one_call)
