"""Ctrl-C during a native run, and a huge array refused before its copy."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import ddmr


def _interrupted_after(delay, run):
    """Runs ``run()`` with SIGINT sent to this process after ``delay`` s;
    returns the seconds from the signal to the KeyboardInterrupt."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    sent = []

    def send():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, send)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run()
        raised = time.perf_counter()
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert sent, "the run ended before the signal was sent"
    return raised - sent[0]


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="needs POSIX signals")
@pytest.mark.parametrize("parallel", [False, True])
def test_ctrl_c_stops_a_native_tracking_cost_run(parallel):
    cost = ddmr.TrackingCost(ddmr.Reference.circle(), robot=ddmr.DiffDrive(max_wheel_speed=40.0), duration=5.0)
    # About a minute of work uninterrupted.
    run = lambda: ddmr.minimize(cost, [(0.0, 20.0)] * 6, optimizer="PSO", population=30, iterations=10_000, parallel=parallel)
    lag = _interrupted_after(0.3, run)
    assert lag < 1.0, f"KeyboardInterrupt {lag:.2f} s after the signal"


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
def test_ctrl_c_stops_a_cheap_native_run():
    f = ddmr.TestFunction("sphere", 30)
    run = lambda: ddmr.minimize(f, f.bounds, optimizer="CSA", population=50, iterations=100_000_000)
    lag = _interrupted_after(0.3, run)
    assert lag < 1.0, f"KeyboardInterrupt {lag:.2f} s after the signal"


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
def test_ctrl_c_stops_a_python_callable_run():
    run = lambda: ddmr.minimize(lambda x: float(np.sum(x * x)), [(-1.0, 1.0)] * 4, optimizer="PSO", iterations=100_000_000)
    lag = _interrupted_after(0.3, run)
    assert lag < 1.0, f"KeyboardInterrupt {lag:.2f} s after the signal"


def test_a_huge_costmap_array_is_refused_before_its_copy():
    # 2^21 x 2^21 = 2^42 cells that take one byte of memory.
    huge = np.broadcast_to(np.uint8(0), (1 << 21, 1 << 21))
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"2097152 x 2097152"):
        ddmr.Costmap.from_array(huge, 0.05)
    # A strided view of a small buffer: the same.
    base = np.zeros(16, dtype=np.uint8)
    strided = np.lib.stride_tricks.as_strided(base, shape=(1 << 20, 1 << 20), strides=(0, 0))
    with pytest.raises(ValueError, match=r"1048576 x 1048576"):
        ddmr.Costmap.from_array(strided, 0.05)
    # Just over the cap (2^28 cells + one row of 2^14).
    over = np.broadcast_to(np.uint8(0), ((1 << 14) + 1, 1 << 14))
    with pytest.raises(ValueError, match=r"more than the 268435456 cells"):
        ddmr.Costmap.from_array(over, 0.05)
    assert time.perf_counter() - start < 1.0
