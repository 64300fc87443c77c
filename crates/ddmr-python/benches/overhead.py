"""What a call from Python costs on top of the Rust time (docs/benchmarks.md,
"Python bindings"). Run after `pip install ./crates/ddmr-python` (a release
build): `python crates/ddmr-python/benches/overhead.py`.

- plan: `Planner.plan` (and the `ddmr.birrt` shortcut, which also builds the
  planner) on a small empty map, minus the planner's own `stats.wall_time`
  measured inside Rust (which covers the search only:
  `cargo run --release -p ddmr-python --example rust_timing` times the
  whole call from Rust); reading `plan.poses` is included.
- optimizer: `minimize` with a Python callable against the same run on a
  native objective (`TestFunction`, no Python per evaluation), per
  evaluation; reported with and without the callable's own body, timed by
  calling it from a Python loop with the same kind of argument.
"""

import statistics
import timeit

import numpy as np

import ddmr


def best_of(fn, number: int, repeat: int = 7) -> float:
    """Seconds per call: the median of `repeat` runs of `number` calls."""
    return statistics.median(timeit.repeat(fn, number=number, repeat=repeat)) / number


def plan_overhead() -> None:
    world = ddmr.World(ddmr.Grid(50, 50, 0.1), robot_radius=0.1)
    start, goal = (0.5, 0.5, 0.0), (4.5, 4.5, 0.0)
    for planner_id in ["StraightLine", "BiRrt"]:
        planner = ddmr.Planner(planner_id, seed=1)
        rust = []

        def call():
            p = planner.plan(world, start, goal)
            p.poses  # noqa: B018 (the result as numpy)
            rust.append(p.stats.wall_time)

        total = best_of(call, 2000)
        inside = statistics.median(rust)
        print(f"plan {planner_id:>12}: {total * 1e6:7.2f} us per call, {inside * 1e6:7.2f} us inside Rust, "
              f"overhead {(total - inside) * 1e6:5.2f} us")
    rust = []

    def shortcut():
        p = ddmr.birrt(world, start, goal, seed=1)
        p.poses  # noqa: B018
        rust.append(p.stats.wall_time)

    total = best_of(shortcut, 2000)
    inside = statistics.median(rust)
    print(f"ddmr.birrt(...) shortcut: {total * 1e6:7.2f} us per call, {inside * 1e6:7.2f} us inside Rust, "
          f"overhead {(total - inside) * 1e6:5.2f} us (builds the planner each call)")


def optimizer_overhead() -> None:
    dim, pop, iters = 6, 30, 100
    native = ddmr.TestFunction("sphere", dim)
    bounds = native.bounds

    def py_sphere(x):
        return float(x @ x)

    def py_zero(x):
        return 0.0

    run = dict(optimizer="PSO", population=pop, iterations=iters, seed=1)
    evals = ddmr.minimize(native, bounds, **run).evaluations
    t_native = best_of(lambda: ddmr.minimize(native, bounds, **run), 5)
    x = np.random.default_rng(0).uniform(-1, 1, dim)
    for name, fn in [("lambda x: 0.0", py_zero), ("float(x @ x)", py_sphere)]:
        t_py = best_of(lambda: ddmr.minimize(fn, bounds, **run), 5)
        body = best_of(lambda: fn(x), 200_000)
        per_eval = (t_py - t_native) / evals
        print(f"minimize {name:>14}: {t_py * 1e3:6.2f} ms for {evals} evaluations vs {t_native * 1e3:5.2f} ms native: "
              f"{per_eval * 1e6:5.3f} us per evaluation, {(per_eval - body) * 1e6:5.3f} us without the "
              f"callable's own {body * 1e6:5.3f} us")
    t_vec = best_of(lambda: ddmr.minimize(lambda X: np.einsum("ij,ij->i", X, X), bounds, vectorized=True, **run), 5)
    print(f"minimize vectorized=True: {t_vec * 1e3:6.2f} ms, {(t_vec - t_native) / evals * 1e6:5.3f} us per evaluation")


if __name__ == "__main__":
    plan_overhead()
    optimizer_overhead()
