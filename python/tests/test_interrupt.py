"""A long run from Python stops cleanly: on an exception from the progress callback, and on Ctrl-C
(SIGINT) within a fraction of a second; the interpreter and the next run are unharmed."""
import os
import signal
import threading
import time

import pytest

import hysim

# About 60 s of Moreau steps if nothing stops it (1e8 steps, samples every 1e5).
LONG = dict(model="belt-friction", solver="moreau", h=1e-6, t_end=100, output_interval=0.1)


def test_progress_is_called_and_its_exception_ends_the_run():
    calls = []

    def progress(t, events, steps):
        calls.append((t, events, steps))
        if len(calls) == 3:
            raise RuntimeError("enough")

    start = time.monotonic()
    with pytest.raises(RuntimeError, match="enough"):
        hysim.simulate(progress=progress, progress_interval=0.05, **LONG)
    assert time.monotonic() - start < 5
    assert len(calls) == 3
    ts = [c[0] for c in calls]
    assert ts == sorted(ts) and 0 < ts[0] < 100
    assert hysim.simulate("bouncing-ball", t_end=1).ok


def test_ctrl_c_stops_a_long_run():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hysim.simulate(**LONG)
    elapsed = time.monotonic() - start
    timer.join()
    assert 0.4 < elapsed < 3
    assert hysim.simulate("bouncing-ball", t_end=1).ok


def test_the_gil_is_released_while_a_run_computes():
    # A Python thread keeps counting while the main thread is in a compiled run.
    counts = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counts[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = counts[0]
        hysim.simulate("belt-friction", solver="moreau", h=1e-5, t_end=20, output_interval=0.1)
        during = counts[0] - before
    finally:
        stop.set()
        worker.join()
    assert during > 1000
