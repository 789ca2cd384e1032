"""Calls run from threads at once give the serial results, and release the GIL while they work."""
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import vkvr
from conftest import SPX, smooth_benchmark


def test_concurrent_compares_and_renders_equal_serial_ones():
    b = np.dstack([smooth_benchmark(96, 80)] * 3)
    rng = np.random.default_rng(5)
    tests = [b + rng.normal(0, s, b.shape).astype(np.float32) * (b > 0) for s in (0.01, 0.02, 0.03, 0.04)]
    serial = [vkvr.compare(t, b).to_dict() for t in tests]
    with ThreadPoolExecutor(4) as pool:
        assert list(pool.map(lambda t: vkvr.compare(t, b).to_dict(), tests)) == serial
        renders = list(pool.map(lambda m: vkvr.render(SPX, method=m, width=32, height=32), ["exact", "pt"] * 2))
    assert np.array_equal(renders[0], renders[2]) and np.array_equal(renders[1], renders[3])
    assert np.array_equal(renders[0], vkvr.render(SPX, method="exact", width=32, height=32))


def test_the_gil_is_released_during_a_comparison():
    b = np.dstack([smooth_benchmark(640, 512)] * 3)
    a = b + np.float32(0.01) * (b > 0)
    window = {}

    def work():
        window["start"] = time.perf_counter()
        vkvr.compare(a, b)
        window["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    # With the GIL held throughout, this thread could not run Python between
    # the worker's two clock readings (bar the switch just after the first).
    inside = [t for t in ticks if window["start"] + 0.02 < t < window["end"] - 0.02]
    assert window["end"] - window["start"] > 0.1, "the comparison is too short to tell"
    assert len(inside) > 100
