"""Bad input raises InvalidInput (a ValueError and a DdmrError) with the
Rust message; other failures raise their own DdmrError subclasses."""

import math

import numpy as np
import pytest

import ddmr


def test_the_exception_hierarchy():
    assert issubclass(ddmr.InvalidInput, ddmr.DdmrError) and issubclass(ddmr.InvalidInput, ValueError)
    assert issubclass(ddmr.MapFileError, ddmr.InvalidInput)
    assert issubclass(ddmr.MapIoError, OSError) and issubclass(ddmr.MapIoError, ddmr.DdmrError)
    assert issubclass(ddmr.NoPathFound, RuntimeError) and issubclass(ddmr.NoPathFound, ddmr.DdmrError)
    assert ddmr.InvalidInput.__module__ == "ddmr"


@pytest.fixture
def world():
    grid = ddmr.Grid(50, 50, 0.2)
    grid.fill_rect((4.0, 0.0), (5.0, 10.0))  # a wall across the map
    return ddmr.World(grid, robot_radius=0.2)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: ddmr.Grid(0, 10, 0.1), "at least one cell"),
        (lambda: ddmr.Grid(10, 10, -0.1), "resolution"),
        (lambda: ddmr.Grid(10, 10, 0.1, origin=(math.nan, 0.0)), "origin x"),
        (lambda: ddmr.Grid.from_array(np.zeros((3, 3)), 0.1), "bool or uint8"),
        (lambda: ddmr.Grid.from_array(np.zeros(9, bool), 0.1), "bool or uint8"),
        (lambda: ddmr.Grid.from_array([[0, 1]], 0.1), "bool or uint8"),
        (lambda: ddmr.Grid(10, 10, 0.1).set_cell(10, 0), "outside the 10 x 10 grid"),
        (lambda: ddmr.World(ddmr.Grid(10, 10, 0.1), robot_radius=-1.0), "robot_radius"),
        (lambda: ddmr.Shape.disc(0.0), "radius"),
        (lambda: ddmr.Shape.polygon([(0, 0), (1, 0)]), "shape"),
        (lambda: ddmr.MovingObstacle(ddmr.Shape.disc(1.0), (0, 0), (1, 1), -1.0), "speed"),
        (lambda: ddmr.MovingObstacle(ddmr.Shape.disc(1.0), (0, 0), policy="bounce"), "policy"),
        (lambda: ddmr.Planner("Nope"), "registered planners: Rrt, BiRrt"),
        (lambda: ddmr.Planner.rrt(goal_bias=2.0), "probability"),
        (lambda: ddmr.Planner.birrt(max_connection_distance=0.0), "max_connection_distance"),
        (lambda: ddmr.Planner.hybrid_astar(turning_radius=0.0), "turning radius"),
        (lambda: ddmr.Planner.hybrid_astar(motion_model="car"), "motion_model"),
        (lambda: ddmr.reeds_shepp((0, 0, 0), (1, 1, 0), 0.0), "turning_radius"),
        (lambda: ddmr.dubins((0, 0, math.inf), (1, 1, 0), 1.0), "finite"),
        (lambda: ddmr.reeds_shepp((0, 0, 0, 0), (1, 1, 0), 1.0), "start must be (x, y)"),
        (lambda: ddmr.reeds_shepp((0, 0, 0), (1, 1, 0), 1.0).sample(0.0), "step"),
        (lambda: ddmr.DiffDrive(wheel_radius=-0.1), "wheel radius"),
        (lambda: ddmr.DiffDrive(integrator="midpoint"), "integrator"),
        (lambda: ddmr.TrackingController([1.0] * 5), "needs 6 values"),
        (lambda: ddmr.TrackingController([1.0] * 6, standoff=-1.0), "standoff"),
        (lambda: ddmr.TrackingController([1.0] * 6, anti_windup="sometimes"), "anti_windup"),
        (lambda: ddmr.Reference.circle(radius=0.0), "radius"),
        (lambda: ddmr.Reference.step(height=0.0), "step"),
        (lambda: ddmr.simulate(ddmr.Reference.circle(), [1.0] * 6, dt=0.0), "dt"),
        (lambda: ddmr.simulate(ddmr.Reference.circle(), "pid"), "controller must be"),
        (lambda: ddmr.TrackingCost(ddmr.Reference.circle(), duration=-1.0), "duration"),
        (lambda: ddmr.Path(np.zeros((0, 3))), "pose"),
        (lambda: ddmr.Path([(0, 0, 0), (1, 0, 0)], times=[1.0, 0.0]), "time"),
        (lambda: ddmr.Path([(0, 0, 0), (1, 0, 0)], directions=[0]), "direction"),
        (lambda: ddmr.minimize(lambda x: 0.0, [(1.0, 0.0)]), "bound"),
        (lambda: ddmr.minimize(lambda x: 0.0, [(0.0, 1.0)], population=0), "population"),
        (lambda: ddmr.minimize(lambda x: 0.0, [(0.0, 1.0)], optimizer="GA"), "registered optimizers: PSO"),
        (lambda: ddmr.minimize(lambda x: 0.0, [(0.0, 1.0)], parallel=True), "native cost"),
        (lambda: ddmr.minimize(lambda x: 0.0, [0.0, 1.0]), "(low, high) pair"),
        (lambda: ddmr.minimize(42, [(0.0, 1.0)]), "callable"),
        (lambda: ddmr.minimize(lambda x: math.nan, [(0.0, 1.0)], population=5, iterations=2), "NaN"),
        (lambda: ddmr.minimize(ddmr.TestFunction("sphere", 3), [(0.0, 1.0)] * 2), "dimension"),
        (lambda: ddmr.TestFunction("bukin", 2), "known: sphere"),
        (lambda: ddmr.mann_whitney_u([], [1.0]), "empty"),
        (lambda: ddmr.mann_whitney_u([math.nan], [1.0]), "NaN"),
        (lambda: ddmr.summary([]), "empty"),
        (lambda: ddmr.step_metrics([0.0, 1.0], [0.0], 0.0, 1.0), "one value per sample time"),
        (lambda: ddmr.ise([1.0, 2.0], -1.0), "dt"),
    ],
)
def test_bad_input_raises_invalid_input_with_the_rust_message(call, message):
    with pytest.raises(ddmr.InvalidInput) as info:
        call()
    assert isinstance(info.value, ValueError)
    assert message.lower() in str(info.value).lower(), str(info.value)


def test_bad_requests(world):
    with pytest.raises(ddmr.InvalidInput, match="move the goal inside the map"):
        ddmr.birrt(world, (1, 1), (50, 1))
    with pytest.raises(ddmr.InvalidInput, match="start .* is in collision"):
        ddmr.birrt(world, (4.5, 5.0), (8, 5))
    with pytest.raises(ddmr.InvalidInput, match="goal_tolerance"):
        ddmr.birrt(world, (1, 1), (8, 5), goal_tolerance=-1.0)
    with pytest.raises(ddmr.InvalidInput, match="max_wall_time"):
        ddmr.birrt(world, (1, 1), (8, 5), max_wall_time=-1.0)
    with pytest.raises(TypeError):
        ddmr.birrt(world, (1, 1), (8, 5), not_an_option=1)


def test_no_path_found_carries_the_stop_reason(world):
    with pytest.raises(ddmr.NoPathFound) as info:
        ddmr.rrt(world, (1, 1), (8, 5), max_iterations=200)
    e = info.value
    assert e.reason in {"iteration_limit", "node_limit"} and e.iterations > 0 and e.nodes > 0
    assert "raise the limits" in str(e)
    with pytest.raises(ddmr.NoPathFound) as info:
        ddmr.hybrid_astar(world, (1, 1), (8, 5))
    assert info.value.reason == "exhausted"
    with pytest.raises(ddmr.NoPathFound) as info:
        ddmr.plan(world, (1, 1), (8, 5), "StraightLine")
    assert info.value.reason == "blocked"


def test_map_files(tmp_path):
    with pytest.raises(ddmr.MapIoError) as info:
        ddmr.Grid.from_ros_map(tmp_path / "missing.yaml")
    assert isinstance(info.value, OSError)
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n")
    with pytest.raises(ddmr.InvalidInput):
        ddmr.Grid.from_ros_map(bad)
    (tmp_path / "m.pgm").write_bytes(b"P5\n2 2\n255\n\x00")
    bad.write_text("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n")
    with pytest.raises(ddmr.MapFileError, match="truncated"):
        ddmr.Grid.from_ros_map(bad)
    outside = tmp_path / "out.yaml"
    outside.write_text("image: /etc/passwd\nresolution: 0.1\norigin: [0, 0, 0]\n")
    with pytest.raises(ddmr.MapFileError):
        ddmr.Grid.from_ros_map(outside)
