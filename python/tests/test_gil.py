"""Every run releases the GIL: Python threads go on while a crossing runs.

A speed-up ratio of two threads against one is not asserted: it is a wall-clock time, and on
a machine shared with other work it says more about the load than about the GIL."""

import time
from concurrent.futures import ThreadPoolExecutor

import vbi


def test_python_threads_run_while_a_crossing_runs():
    # independent of free cores: with the GIL held, the main thread would stand still for
    # the whole crossing; released, it only waits for its time slices
    case = vbi.Case.seed().with_(bridge={"elements_per_span": 200}, run={"dt": 5e-4})
    with ThreadPoolExecutor(max_workers=1) as pool:
        t0 = time.perf_counter()
        job = pool.submit(vbi.simulate, case)
        last, gap = time.perf_counter(), 0.0
        while not job.done():
            now = time.perf_counter()
            gap, last = max(gap, now - last), now
        run = time.perf_counter() - t0
        job.result()
    assert gap < 0.5 * run, f"the main thread stood still for {gap:.3f} s of a {run:.3f} s run"
