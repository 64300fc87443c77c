"""minimize on Python callables and native costs; the statistics against SciPy."""

import numpy as np
import pytest
from scipy import stats

import ddmr
from conftest import shifted_sphere

NAMES = [n for n, _ in ddmr.optimizers()]


def test_the_six_optimizers_are_registered():
    assert NAMES == ["PSO", "FPA", "CSA", "SSA", "BWOA", "HBPO"]


@pytest.mark.parametrize("name", NAMES)
def test_each_optimizer_converges_within_its_budget(name):
    result = ddmr.minimize(shifted_sphere, [(-5.0, 5.0)] * 3, optimizer=name, population=20, iterations=60, seed=3)
    assert result.optimizer == name
    assert result.best_value < 1.0  # from about 20 for a random point of the box
    assert result.best_value == shifted_sphere(result.best_position)
    assert result.evaluations == 20 * 61
    assert result.stop_reason == "iterations" and result.iterations == 60
    conv = result.convergence
    assert len(conv) == 61 and np.all(np.diff(conv) <= 0) and conv[-1] == result.best_value
    h = result.history
    np.testing.assert_array_equal(h["best_value"], conv)
    assert h["iteration"][-1] == 60


def test_same_seed_same_result_and_another_seed_another():
    run = lambda seed: ddmr.minimize(shifted_sphere, [(-5.0, 5.0)] * 3, optimizer="CSA", seed=seed, iterations=20)  # noqa: E731
    a, b, c = run(1), run(1), run(2)
    assert a.best_value == b.best_value and a.best_position.tolist() == b.best_position.tolist()
    assert c.best_value != a.best_value


def test_early_stops_and_callback():
    seen = []
    result = ddmr.minimize(
        shifted_sphere,
        [(-5.0, 5.0)] * 3,
        optimizer="PSO",
        population=10,
        iterations=500,
        target=1e-3,
        callback=seen.append,
    )
    assert result.stop_reason == "target" and result.best_value <= 1e-3
    assert seen[0]["iteration"] == 0 and seen[-1]["best_value"] == result.best_value
    assert seen[-1]["best_position"].shape == (3,)
    limited = ddmr.minimize(shifted_sphere, [(-5.0, 5.0)] * 3, population=10, iterations=500, max_evaluations=55)
    assert limited.stop_reason == "max_evaluations" and limited.evaluations <= 55
    stalled = ddmr.minimize(lambda x: 1.0, [(-5.0, 5.0)] * 3, population=10, iterations=500, stall_limit=3)
    assert stalled.stop_reason == "stall"


def test_exceptions_from_the_objective_or_callback_propagate():
    calls = []

    def failing(x):
        calls.append(1)
        if len(calls) == 7:
            raise ZeroDivisionError("boom")
        return 1.0

    with pytest.raises(ZeroDivisionError, match="boom"):
        ddmr.minimize(failing, [(0.0, 1.0)] * 2, population=10, iterations=50)
    assert len(calls) == 7  # not called again after raising
    with pytest.raises(TypeError, match="must return a float"):
        ddmr.minimize(lambda x: "no", [(0.0, 1.0)] * 2, population=5, iterations=2)

    def bad_callback(progress):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        ddmr.minimize(shifted_sphere, [(0.0, 1.0)] * 2, population=5, iterations=3, callback=bad_callback)


def test_the_native_cost_in_parallel_equals_serial_and_releases_the_gil():
    import threading

    cost = ddmr.TrackingCost(ddmr.Reference.circle(), robot=ddmr.DiffDrive(max_wheel_speed=40.0), duration=5.0)
    kwargs = dict(optimizer="PSO", population=16, iterations=4, seed=8)
    serial = ddmr.minimize(cost, [(0.0, 20.0)] * 6, **kwargs)
    parallel = ddmr.minimize(cost, [(0.0, 20.0)] * 6, parallel=True, **kwargs)
    assert serial.best_value == parallel.best_value
    assert serial.best_position.tolist() == parallel.best_position.tolist()
    # While a native run holds no GIL, another Python thread keeps running.
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(1)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        ddmr.minimize(cost, [(0.0, 20.0)] * 6, optimizer="HBPO", population=16, iterations=10, seed=1)
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 100


def test_kanayama_cost_and_test_functions():
    kanayama = ddmr.KanayamaCost(ddmr.Reference.circle(), robot=ddmr.DiffDrive(max_wheel_speed=40.0), duration=5.0)
    r = ddmr.minimize(kanayama, [(0.1, 50.0)] * 3, optimizer="SSA", population=10, iterations=5, seed=2)
    assert r.best_value == kanayama(r.best_position)
    for name in ["sphere", "rosenbrock", "rastrigin", "ackley", "griewank", "schwefel-2.26"]:
        f = ddmr.TestFunction(name, 2)
        x, v = f.optimum
        assert f(x) == pytest.approx(v, abs=1e-9) and len(f.bounds) == 2


def test_mann_whitney_against_scipy():
    rng = np.random.default_rng(11)
    for n_a, n_b, ties in [(5, 7, False), (20, 30, False), (60, 45, False), (30, 30, True)]:
        a, b = rng.normal(size=n_a), rng.normal(0.5, size=n_b)
        if ties:
            a, b = np.round(a, 1), np.round(b, 1)
        u, p, method = ddmr.mann_whitney_u(a, b)
        ref = stats.mannwhitneyu(a, b, alternative="two-sided", method=method, use_continuity=True)
        assert u == pytest.approx(ref.statistic, rel=1e-12)
        assert p == pytest.approx(ref.pvalue, rel=1e-9)
        assert method == ("asymptotic" if ties or max(n_a, n_b) >= 50 else "exact")
    a, b = rng.normal(size=12), rng.normal(size=9)
    u, p, _ = ddmr.mann_whitney_u(a, b, method="asymptotic")
    ref = stats.mannwhitneyu(a, b, alternative="two-sided", method="asymptotic", use_continuity=True)
    assert p == pytest.approx(ref.pvalue, rel=1e-9)


def test_summary_against_numpy():
    v = np.random.default_rng(2).normal(size=31)
    s = ddmr.summary(v)
    assert s["n"] == 31
    assert s["mean"] == pytest.approx(np.mean(v)) and s["sd"] == pytest.approx(np.std(v, ddof=1))
    assert s["median"] == pytest.approx(np.median(v))
    assert s["q1"] == pytest.approx(np.quantile(v, 0.25)) and s["q3"] == pytest.approx(np.quantile(v, 0.75))
    assert (s["best"], s["worst"]) == (v.min(), v.max())


@pytest.mark.parametrize("name", NAMES)
def test_memo_gives_the_same_result_with_fewer_calls_when_points_repeat(name):
    # The optimum lies outside the box: candidates pile onto its corner.
    calls = []

    def beyond(x):
        calls.append(tuple(x))
        return float(np.sum((x - 10.0) ** 2))

    box = [(-5.0, 5.0)] * 3
    plain = ddmr.minimize(beyond, box, optimizer=name, population=10, iterations=30, seed=4)
    plain_calls, distinct = len(calls), len(set(calls))
    assert distinct < plain_calls  # every optimizer repeats the corner here
    calls.clear()
    memo = ddmr.minimize(beyond, box, optimizer=name, population=10, iterations=30, seed=4, memo=True)
    assert memo.best_value == plain.best_value
    np.testing.assert_array_equal(memo.best_position, plain.best_position)
    np.testing.assert_array_equal(memo.convergence, plain.convergence)
    assert memo.evaluations == plain.evaluations == plain_calls
    # Each distinct point once.
    assert len(calls) == len(set(calls)) == distinct


def test_memo_on_a_native_cost_is_the_same_run():
    f = ddmr.TestFunction("rastrigin", 4)
    box = [(-5.12, 5.12)] * 4
    for parallel in (False, True):
        a = ddmr.minimize(f, box, optimizer="CSA", population=12, iterations=20, seed=9, parallel=parallel)
        b = ddmr.minimize(f, box, optimizer="CSA", population=12, iterations=20, seed=9, parallel=parallel, memo=True)
        assert a.best_value == b.best_value
        np.testing.assert_array_equal(a.convergence, b.convergence)
