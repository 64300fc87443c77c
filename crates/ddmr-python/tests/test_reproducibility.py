"""The same seeds give the same results as the Rust API: every value here
is compared, exactly, with tests/data/golden.json, which tests/golden.rs
computes with the Rust crates directly and keeps up to date."""

import numpy as np
import pytest

import ddmr
from conftest import golden_world, shifted_sphere, shifted_sphere_rows

START, GOAL = (2.0, 2.0, 0.0), (18.0, 18.0, 0.0)


def check_plan(plan: ddmr.Plan, expected: dict) -> None:
    assert plan.length == expected["length"]
    assert plan.raw_length == expected["raw_length"]
    assert plan.stats.iterations == expected["iterations"]
    assert plan.stats.nodes == expected["nodes"]
    assert plan.stats.nodes_goal_tree == expected["nodes_goal_tree"]
    np.testing.assert_array_equal(plan.poses, np.array(expected["poses"]))
    np.testing.assert_array_equal(plan.times, np.array(expected["times"]))


def test_rrt(golden):
    world = golden_world()
    check_plan(ddmr.rrt(world, START, GOAL, seed=7, max_iterations=20_000), golden["plans"]["rrt"])


def test_birrt_with_shortcut(golden):
    check_plan(ddmr.birrt(golden_world(), START, GOAL, seed=42, shortcut=True), golden["plans"]["birrt"])


def test_rrt_star(golden):
    plan = ddmr.rrt_star(golden_world(), START, GOAL, seed=3, max_iterations=1500)
    check_plan(plan, golden["plans"]["rrt_star"])


def test_hybrid_astar(golden):
    check_plan(ddmr.hybrid_astar(golden_world(), START, GOAL, turning_radius=1.0), golden["plans"]["hybrid_astar"])


def test_registry_planner(golden):
    plan = ddmr.plan(golden_world(), START, GOAL, "BiRrt", seed=5, validation_distance=0.05)
    check_plan(plan, golden["plans"]["registry_birrt"])


def test_a_planner_object_repeats_with_a_new_seed_only():
    world = golden_world()
    a = ddmr.Planner.rrt(seed=9).plan(world, START, GOAL, max_iterations=20_000)
    planner = ddmr.Planner.rrt(seed=9)
    b = planner.plan(world, START, GOAL, max_iterations=20_000)
    np.testing.assert_array_equal(a.poses, b.poses)
    # The planner keeps its RNG: a second plan continues the random stream.
    c = planner.plan(world, START, GOAL, max_iterations=20_000)
    assert c.poses.shape != a.poses.shape or not np.array_equal(c.poses, a.poses)


CURVES = [
    ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 1.0),
    ((1.0, 2.0, 0.5), (-3.0, 4.0, -2.0), 1.5),
    ((0.0, 0.0, 0.0), (4.0, 0.0, 3.0), 0.7),
    ((-2.0, 1.0, 2.0), (5.0, -6.0, 0.1), 2.0),
]


@pytest.mark.parametrize("i", range(len(CURVES)))
def test_curves(golden, i):
    start, goal, r = CURVES[i]
    expected = golden["curves"][i]
    rs, db = ddmr.reeds_shepp(start, goal, r), ddmr.dubins(start, goal, r)
    assert rs.length == expected["reeds_shepp_length"]
    assert rs.word == expected["reeds_shepp_word"]
    assert db.length == expected["dubins_length"]
    assert db.word == expected["dubins_word"]
    # The length-only functions add the unit-radius lengths before scaling:
    # the same number to the last bit or two.
    assert ddmr.reeds_shepp_length(start, goal, r) == pytest.approx(rs.length, rel=1e-14)
    assert ddmr.dubins_length(start, goal, r) == pytest.approx(db.length, rel=1e-14)


@pytest.mark.parametrize("name", [n for n, _ in ddmr.optimizers()])
def test_every_optimizer_on_a_python_callable(golden, name):
    expected = golden["optimizers"]["shifted_sphere"][name]
    kwargs = dict(optimizer=name, population=15, iterations=30, seed=11)
    result = ddmr.minimize(shifted_sphere, [(-5.0, 5.0)] * 4, **kwargs)
    assert result.best_value == expected["best_value"]
    assert result.best_position.tolist() == expected["best_position"]
    assert result.evaluations == expected["evaluations"]
    assert result.convergence.tolist() == expected["convergence"]
    # One call per population gives the same run.
    batched = ddmr.minimize(shifted_sphere_rows, [(-5.0, 5.0)] * 4, vectorized=True, **kwargs)
    assert batched.best_value == expected["best_value"]
    assert batched.best_position.tolist() == expected["best_position"]


def test_native_test_function_matches_rust(golden):
    f = ddmr.TestFunction("rastrigin", 3)
    expected = golden["optimizers"]["rastrigin_pso"]
    native = ddmr.minimize(f, f.bounds, optimizer="PSO", population=20, iterations=40, seed=5)
    assert native.best_value == expected["best_value"]
    assert native.best_position.tolist() == expected["best_position"]
    # The same function called from Python: the same run.
    called = ddmr.minimize(lambda x: f(x), f.bounds, optimizer="PSO", population=20, iterations=40, seed=5)
    assert called.best_value == native.best_value


def tracking_cost() -> ddmr.TrackingCost:
    return ddmr.TrackingCost(ddmr.Reference.circle(), robot=ddmr.DiffDrive(max_wheel_speed=40.0), duration=10.0)


def test_tracking_cost_values(golden):
    cost = tracking_cost()
    expected = golden["tracking"]
    for gains, value in zip(expected["gains"], expected["costs"]):
        assert cost(gains) == value
    np.testing.assert_array_equal(cost.evaluate_batch(np.array(expected["gains"])), np.array(expected["costs"]))
    kanayama = ddmr.KanayamaCost(ddmr.Reference.circle(), robot=ddmr.DiffDrive(max_wheel_speed=40.0), duration=10.0)
    assert kanayama((2.0, 25.0, 10.0)) == expected["kanayama_default"]


@pytest.mark.parametrize("parallel", [False, True])
def test_hbpo_on_the_native_cost(golden, parallel):
    expected = golden["tracking"]["hbpo"]
    result = ddmr.minimize(
        tracking_cost(), [(0.0, 20.0)] * 6, optimizer="HBPO", population=10, iterations=5, seed=1, parallel=parallel
    )
    assert result.best_value == expected["best_value"]
    assert result.best_position.tolist() == expected["best_position"]
    assert result.evaluations == expected["evaluations"]


def test_the_native_cost_called_from_python_gives_the_same_run(golden):
    cost = tracking_cost()
    expected = golden["tracking"]["hbpo"]
    result = ddmr.minimize(lambda g: cost(g), [(0.0, 20.0)] * 6, optimizer="HBPO", population=10, iterations=5, seed=1)
    assert result.best_value == expected["best_value"]


def test_simulate(golden):
    expected = golden["tracking"]["simulate"]
    robot = ddmr.DiffDrive(max_wheel_speed=40.0)
    trace = ddmr.simulate(ddmr.Reference.circle(), [2.0, 0.5, 0.0, 6.0, 0.0, 0.1], robot=robot, initial_pose=(1.8, 0.0, 1.5))
    assert len(trace["t"]) == expected["samples"]
    assert trace["metrics"]["ise"] == expected["ise"]
    assert [trace["x"][-1], trace["y"][-1], trace["theta"][-1]] == expected["last_pose"]
