"""Bad arguments to the public functions and constructors: every call
returns or raises a documented exception (ValueError, TypeError, Python's
OverflowError for an int out of a Rust integer's range, or ddmr's own
DdmrError, or the exception a callable argument raised); none crashes the interpreter or raises pyo3's PanicException
(a BaseException, so it is not caught below and fails the test)."""

import math

import numpy as np
import pytest

import ddmr

class ObjectiveFailed(Exception):
    """Raised by a test objective; minimize re-raises it as it is."""


ACCEPTED = (ValueError, TypeError, OverflowError, ddmr.DdmrError, ObjectiveFailed)

NAN, INF = math.nan, math.inf

BAD_FLOATS = [NAN, INF, -INF, 0.0, -0.0, 5e-324, -5e-324, 1e308, -1e308, 1e-300, None, "1.0", [1.0], np.float32("nan"), 2**70]
BAD_INTS = [0, -1, 2**64, 2**63 - 1, 2**40, None, 1.5, NAN, "3"]
BAD_POINTS = [(NAN, 0.0), (INF, -INF), (1e308, 1e308), (1.0,), (1.0, 2.0, 3.0), (), None, "ab", np.array([1.0]), np.zeros((2, 2)), [None, 1.0]]
BAD_POSES = [(0.0, 0.0), (0.0, 0.0, NAN), (1e308, -1e308, 0.0), (0.0, 0.0, 1e308), (INF, 0.0, 0.0), None, (1.0, 2.0, 3.0, 4.0), "abc", np.zeros((3, 1))]


def _arrays_2d():
    """2-D (and not 2-D) arrays of every awkward kind."""
    base = np.zeros((6, 8), dtype=np.uint8)
    return [
        np.zeros((0, 0), dtype=np.uint8),
        np.zeros((0, 5), dtype=np.uint8),
        np.zeros((), dtype=np.uint8),
        np.zeros(7, dtype=np.uint8),
        np.zeros((2, 2, 2), dtype=np.uint8),
        np.zeros((4, 4), dtype=np.float64),
        np.full((4, 4), np.nan),
        np.zeros((4, 4), dtype=np.int64) - 1,
        np.zeros((4, 4), dtype=object),
        np.array([["a", "b"], ["c", "d"]]),
        base[::-1],
        base[:, ::-2],
        base[::2, 1::3],
        np.asfortranarray(base),
        np.broadcast_to(np.uint8(1), (1 << 21, 1 << 21)),
        np.broadcast_to(np.uint8(1), (1, 1 << 40)),
        [[0, 1], [1, 0]],
        [[0, 1], [1]],
        None,
        "grid",
    ]


def _arrays_1d():
    return [
        np.zeros(0),
        np.zeros(()),
        np.zeros((2, 2, 2)),
        np.array([NAN, 1.0, 2.0]),
        np.array([INF, -INF, 1.0]),
        np.array([1e308, 1e308, -1e308]),
        np.arange(10.0)[::-1],
        np.arange(10.0)[::3],
        np.array(["a", "b"]),
        np.zeros(3, dtype=object),
        np.broadcast_to(np.float64(1.0), (1 << 40,)),
        [1.0, None],
        None,
        "values",
    ]


def _points_arrays():
    return [
        np.zeros((0, 2)),
        np.zeros((1, 2)),
        np.zeros((3, 3)),
        np.zeros((3,)),
        np.zeros((2, 2, 2)),
        np.array([[0.0, 0.0], [NAN, 1.0]]),
        np.array([[0.0, 0.0], [INF, 1.0]]),
        np.array([[0.0, 0.0], [1e308, -1e308], [-1e308, 1e308]]),
        np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])[::-1],
        np.array([[0.0, 0.0, 9.0], [1.0, 0.0, 9.0], [1.0, 1.0, 9.0]])[:, ::2],
        np.zeros((4, 2)),
        np.broadcast_to(np.float64(0.0), (1 << 40, 2)),
        [[0.0, 0.0], [1.0]],
        None,
    ]


def _raising(x):
    raise ObjectiveFailed("objective failed")


CALLABLES = [
    _raising,
    lambda x: NAN,
    lambda x: INF,
    lambda x: -INF,
    lambda x: "not a number",
    lambda x: None,
    lambda x: [1.0, 2.0],
    lambda x: np.array([1.0, 2.0]),
    lambda x: 1e308,
    lambda: 1.0,
    42,
    None,
]


def call(f, *args, **kwargs):
    """Calls ``f`` and accepts a result or an accepted exception."""
    try:
        return f(*args, **kwargs)
    except ACCEPTED:
        return None


def each(values, f):
    for v in values:
        try:
            call(f, v)
        except BaseException as e:  # noqa: BLE001 - a PanicException is a BaseException
            if isinstance(e, (KeyboardInterrupt, SystemExit)):
                raise
            pytest.fail(f"{f} with {v!r}: {type(e).__name__}: {e}")


def small_world():
    grid = ddmr.Grid(40, 40, 0.25)
    grid.fill_rect((4.0, 0.0), (5.0, 6.0))
    return ddmr.World(grid, robot_radius=0.2)


def test_grid_constructors():
    each(BAD_INTS, lambda v: ddmr.Grid(v, 10, 0.1))
    each(BAD_INTS, lambda v: ddmr.Grid(10, v, 0.1))
    each(BAD_FLOATS, lambda v: ddmr.Grid(10, 10, v))
    each(BAD_POINTS, lambda v: ddmr.Grid(10, 10, 0.1, v))
    each([(1 << 32, 1 << 32), (1 << 14, (1 << 14) + 1), (2**63, 2)], lambda wh: ddmr.Grid(wh[0], wh[1], 0.1))
    each(_arrays_2d(), lambda a: ddmr.Grid.from_array(a, 0.1))
    each(_arrays_2d(), lambda a: ddmr.Grid.from_array(a, 0.1, flip_y=True))
    each(BAD_FLOATS, lambda v: ddmr.Grid.from_array(np.zeros((3, 3), dtype=bool), v))
    each(["", "x", ".#\n#", "\n\n", "#" * 10_000, None], lambda t: ddmr.Grid.from_text(t, 0.1))
    g = ddmr.Grid(10, 10, 0.5)
    each(BAD_FLOATS, lambda v: g.is_free(v, 1.0))
    each(BAD_INTS, lambda v: g.set_cell(v, 1))
    each(BAD_POINTS, lambda v: g.fill_rect(v, (1.0, 1.0)))
    each(BAD_FLOATS, lambda v: g.inflate(v))
    each(BAD_FLOATS, lambda v: g.world_to_cell(v, v))
    each(BAD_INTS, lambda v: g.cell_center(v, 0))


def test_shapes_obstacles_and_footprints():
    each(BAD_FLOATS, ddmr.Shape.disc)
    each(BAD_FLOATS, lambda v: ddmr.Shape.rectangle(v, 1.0))
    each(BAD_FLOATS, lambda v: ddmr.Shape.rectangle(1.0, v))
    each(_points_arrays(), ddmr.Shape.polygon)
    each(BAD_INTS, lambda v: ddmr.Shape.regular_polygon(v, 1.0))
    each(BAD_FLOATS, lambda v: ddmr.Shape.regular_polygon(6, v))
    each(BAD_INTS, lambda v: ddmr.Shape.disc(1.0).outline(v))
    each(BAD_FLOATS, ddmr.Footprint.disc)
    each(BAD_FLOATS, lambda v: ddmr.Footprint.rectangle(v, 0.3))
    each(BAD_FLOATS, lambda v: ddmr.Footprint.rectangle(0.5, v))
    each(_points_arrays(), ddmr.Footprint.polygon)
    fp = ddmr.Footprint.rectangle(0.5, 0.3)
    each(BAD_FLOATS, fp.padded)
    each(BAD_INTS, fp.outline)
    each(BAD_FLOATS, lambda v: fp.outline_at(v, 0.0, v))
    each(BAD_FLOATS, lambda v: fp.contains(v, 0.0))
    disc = ddmr.Shape.disc(0.5)
    each(BAD_POINTS, lambda v: ddmr.MovingObstacle(disc, v, (1.0, 1.0), 1.0))
    each(BAD_POINTS, lambda v: ddmr.MovingObstacle(disc, (0.0, 0.0), v, 1.0))
    each(BAD_FLOATS, lambda v: ddmr.MovingObstacle(disc, (0.0, 0.0), (1.0, 1.0), v))
    each(BAD_FLOATS, lambda v: ddmr.MovingObstacle(disc, (0.0, 0.0), (1.0, 1.0), 1.0, orientation=v))
    each(["", "bounce", None, 3], lambda v: ddmr.MovingObstacle(disc, (0.0, 0.0), (1.0, 1.0), 1.0, policy=v))
    each([None, 1.0, "disc", ddmr.Footprint.disc(1.0)], lambda v: ddmr.MovingObstacle(v, (0.0, 0.0)))
    o = ddmr.MovingObstacle(disc, (0.0, 0.0), (4.0, 0.0), 1.0, policy="ping_pong")
    each(BAD_FLOATS, o.position_at)
    each(BAD_FLOATS, lambda v: o.distance_at(1.0, 1.0, v))
    each(BAD_FLOATS, lambda v: o.contains_at(v, 1.0, 0.0))


def test_worlds_and_costmaps():
    grid = ddmr.Grid(40, 40, 0.25)
    each(BAD_FLOATS, lambda v: ddmr.World(grid, robot_radius=v))
    each([None, 3, "grid", ddmr.Shape.disc(1.0)], lambda v: ddmr.World(v, 0.2))
    each([[None], [1.0], "x", 5, [ddmr.Shape.disc(1.0)]], lambda v: ddmr.World(grid, 0.2, v))
    each([None, 3, ddmr.Shape.disc(1.0)], lambda v: ddmr.World(grid, footprint=v))
    w = small_world()
    each(BAD_FLOATS, w.with_padding)
    each(BAD_FLOATS, w.with_robot_radius)
    each(BAD_FLOATS, lambda v: w.with_inflation(inflation_radius=v))
    each(BAD_FLOATS, lambda v: w.with_inflation(cost_scaling_factor=v))
    each(BAD_FLOATS, lambda v: w.is_free(v, 1.0, 0.0))
    each(BAD_FLOATS, lambda v: w.is_free(1.0, 1.0, v))
    each(BAD_FLOATS, lambda v: w.is_pose_free(1.0, 1.0, v, 0.0))
    each(BAD_FLOATS, lambda v: w.clearance(1.0, v))
    each(BAD_POINTS, lambda v: w.segment_is_free(v, (1.0, 1.0)))
    each(BAD_FLOATS, lambda v: w.segment_is_free((0.5, 0.5), (9.0, 9.0), v))
    each(BAD_POINTS, w.nearest_free)
    each(BAD_INTS, w.sample_free)
    each(BAD_FLOATS, w.snapshot)
    each(BAD_FLOATS, lambda v: ddmr.Costmap(grid, inscribed_radius=v))
    each(BAD_FLOATS, lambda v: ddmr.Costmap(grid, inflation_radius=v))
    each(BAD_FLOATS, lambda v: ddmr.Costmap(grid, cost_scaling_factor=v))
    each([None, "x", ddmr.Grid(3, 3, 0.25)], lambda v: ddmr.Costmap(grid, unknown=v))
    each(["", "free", None], lambda v: ddmr.Costmap(grid, unknown_cells=v))
    each(_arrays_2d(), lambda a: ddmr.Costmap.from_array(a, 0.1))
    each(_arrays_2d(), lambda a: ddmr.Costmap.from_array(a, 0.1, flip_y=True))
    each(BAD_FLOATS, lambda v: ddmr.Costmap.from_array(np.zeros((3, 3), dtype=np.uint8), v))
    each(BAD_POINTS, lambda v: ddmr.Costmap.from_array(np.zeros((3, 3), dtype=np.uint8), 0.1, v))
    each(BAD_FLOATS, lambda v: ddmr.inflation_cost(v))
    each(BAD_FLOATS, lambda v: ddmr.inflation_cost(0.3, inflation_radius=v))
    c = ddmr.Costmap(grid)
    each(BAD_FLOATS, lambda v: c.cost_at(v, 0.0))
    each(BAD_INTS, lambda v: c.cell_cost(v, v))
    each(BAD_INTS, c.threshold)
    each([None, "x", c], w.with_costmap)


def test_paths_and_curves():
    each(_points_arrays(), ddmr.Path.from_points)
    each(BAD_FLOATS, lambda v: ddmr.Path.from_points([(0.0, 0.0), (1.0, 0.0)], v))
    each(BAD_FLOATS, lambda v: ddmr.Path.from_points([(0.0, 0.0), (1.0, 0.0)], 0.0, v))
    each(_points_arrays(), ddmr.Path)
    each([[1.0], [NAN], [2.0], None, "x"], lambda d: ddmr.Path(np.zeros((2, 3)), d))
    each([[0.0, NAN], [1.0, 0.0], [0.0], None], lambda t: ddmr.Path(np.array([[0.0, 0, 0], [1, 0, 0]]), None, t))
    each(["", "x,y\n", "a,b,c\n1,2", "\0", None], ddmr.Path.from_csv)
    p = ddmr.Path.from_points([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)])
    each(BAD_FLOATS, p.resample)
    each(BAD_FLOATS, p.point_at)
    for f in (ddmr.reeds_shepp, ddmr.dubins, ddmr.reeds_shepp_length, ddmr.dubins_length):
        each(BAD_POSES, lambda v: f(v, (1.0, 1.0, 0.0), 1.0))
        each(BAD_POSES, lambda v: f((0.0, 0.0, 0.0), v, 1.0))
        each(BAD_FLOATS, lambda v: f((0.0, 0.0, 0.0), (1.0, 1.0, 0.0), v))
    curve = ddmr.reeds_shepp((0.0, 0.0, 0.0), (3.0, 1.0, 1.0), 1.0)
    each(BAD_FLOATS, curve.pose_at)
    each(BAD_FLOATS, curve.sample)
    each(BAD_FLOATS, curve.sample_detailed)


def test_planners():
    w = small_world()
    ids = [p[0] for p in ddmr.planners()]
    each(["", "nope", None, 3], ddmr.Planner)
    each(BAD_INTS, lambda v: ddmr.Planner(seed=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner(validation_distance=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner(max_connection_distance=v))
    each(BAD_INTS, lambda v: ddmr.Planner.rrt(max_nodes=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.rrt(goal_bias=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.rrt_star(rewire_factor=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.hybrid_astar(turning_radius=v))
    each(BAD_INTS, lambda v: ddmr.Planner.hybrid_astar(heading_bins=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.hybrid_astar(primitive_length=v))
    each(BAD_INTS, lambda v: ddmr.Planner.hybrid_astar(curvatures=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.hybrid_astar(position_bin_size=v))
    each(["", "car", None], lambda v: ddmr.Planner.hybrid_astar(motion_model=v))
    each(BAD_INTS, lambda v: ddmr.Planner.hybrid_astar(heuristic_downsample=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.grid_astar(cost_penalty=v))
    each(BAD_FLOATS, lambda v: ddmr.Planner.theta_star(cost_penalty=v))
    limits = dict(max_wall_time=0.05, max_iterations=2000)
    for pid in ids:
        planner = ddmr.Planner(pid)
        plan = lambda **kw: planner.plan(kw.pop("world", w), kw.pop("start", (1.0, 1.0, 0.0)), kw.pop("goal", (8.0, 8.0, 0.0)), **{**limits, **kw})
        each(BAD_POSES, lambda v: plan(start=v))
        each(BAD_POSES, lambda v: plan(goal=v))
        each(BAD_FLOATS, lambda v: plan(goal_tolerance=v))
        each(BAD_FLOATS, lambda v: plan(goal_heading_tolerance=v))
        each(BAD_FLOATS, lambda v: plan(start_time=v))
        each(BAD_FLOATS, lambda v: plan(nominal_speed=v))
        each(BAD_FLOATS, lambda v: planner.plan(w, (1.0, 1.0, 0.0), (8.0, 8.0, 0.0), max_wall_time=v, max_iterations=2000))
        each(BAD_INTS, lambda v: planner.plan(w, (1.0, 1.0, 0.0), (8.0, 8.0, 0.0), max_iterations=v, max_wall_time=0.05))
        each([None, "w", ddmr.Grid(4, 4, 0.5)], lambda v: plan(world=v))


def test_control():
    each(BAD_FLOATS, lambda v: ddmr.DiffDrive(wheel_radius=v))
    each(BAD_FLOATS, lambda v: ddmr.DiffDrive(track_width=v))
    each(BAD_FLOATS, lambda v: ddmr.DiffDrive(max_wheel_speed=v))
    each(["", "rk5", None], lambda v: ddmr.DiffDrive(integrator=v))
    tiny = ddmr.DiffDrive(wheel_radius=5e-324, max_wheel_speed=10.0)
    for robot in (ddmr.DiffDrive(max_wheel_speed=30.0), tiny):
        each(BAD_FLOATS, lambda v: robot.to_wheels(v, 1.0))
        each(BAD_FLOATS, lambda v: robot.to_twist(1.0, v))
        each(BAD_FLOATS, lambda v: robot.step((0.0, 0.0, 0.0), 1.0, 1.0, v))
        each(BAD_POSES, lambda v: robot.step(v, 1.0, 1.0, 0.1))
    x, y, th = tiny.step((0.0, 0.0, 0.0), 1.0, 1.0, 0.1)
    assert all(math.isfinite(c) for c in (x, y, th))
    each(BAD_POINTS, lambda v: ddmr.Reference.circle(v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.circle(radius=v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.circle(rate=v))
    each(BAD_POINTS, lambda v: ddmr.Reference.infinity(amplitude=v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.step(speed=v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.step(duration=v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.step(step_time=v))
    p = ddmr.Path.from_points([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)])
    each(BAD_FLOATS, lambda v: ddmr.Reference.path(p, v))
    each(BAD_FLOATS, lambda v: ddmr.Reference.path(p, 1.0, acceleration=v))
    each([None, "p", 3], lambda v: ddmr.Reference.path(v, 1.0))
    ref = ddmr.Reference.circle()
    each(BAD_FLOATS, ref.sample)
    each(_arrays_1d(), ref.sample_many)
    gains = [1.0, 0.1, 0.01, 2.0, 0.2, 0.02]
    each([[1.0], gains + [1.0], [NAN] * 6, [INF] * 6, [-1.0] * 6, [1e308] * 6, None, "gains", np.zeros((2, 6))], lambda g: ddmr.TrackingController(g))
    each(BAD_FLOATS, lambda v: ddmr.TrackingController(gains, standoff=v))
    each(["", "clamp", ("clamp",), ("back_calculation", NAN), ("x", 1.0), 3], lambda v: ddmr.TrackingController(gains, anti_windup=v))
    each([(1.0, 2.0), (NAN, 1.0, 1.0), (INF, 1.0, 1.0), None, (1.0, 2.0, 3.0, 4.0)], lambda g: ddmr.Kanayama(g))
    short = dict(duration=1.0)
    each([None, "c", 3, [1.0], [NAN] * 6, gains[:5]], lambda c: ddmr.simulate(ref, c, **short))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, dt=v, duration=1.0))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, duration=v))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, start_time=v, **short))
    each(BAD_POSES, lambda v: ddmr.simulate(ref, gains, initial_pose=v, **short))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, standoff=v, **short))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, divergence_distance=v, **short))
    each(BAD_FLOATS, lambda v: ddmr.simulate(ref, gains, metrics_from=v, **short))
    each([None, 3, "r"], lambda v: ddmr.simulate(ref, gains, robot=v, **short))
    each([tiny], lambda v: ddmr.simulate(ref, gains, robot=v, **short))
    each(BAD_FLOATS, lambda v: ddmr.TrackingCost(ref, dt=v, duration=1.0))
    each(BAD_FLOATS, lambda v: ddmr.TrackingCost(ref, duration=v))
    each(BAD_FLOATS, lambda v: ddmr.KanayamaCost(ref, dt=v, duration=1.0))
    each(BAD_FLOATS, lambda v: ddmr.KanayamaCost(ref, divergence_distance=v, duration=1.0))
    cost = ddmr.TrackingCost(ref, duration=1.0)
    kcost = ddmr.KanayamaCost(ref, duration=1.0)
    bad_gains = _arrays_1d() + [[1.0] * 5, [NAN] * 6, [-INF] * 6, [1e308] * 6, [5e-324] * 6]
    each(bad_gains, cost)
    each(bad_gains, kcost)
    each(bad_gains, cost.evaluate_reference)
    batches = _points_arrays() + [np.zeros((3, 6)) + NAN, np.zeros((0, 6)), np.zeros((2, 6))[:, ::-1], np.zeros((4, 7)), np.broadcast_to(np.float64(1.0), (1 << 40, 6))]
    each(batches, cost.evaluate_batch)
    each(batches, kcost.evaluate_batch)
    for metric in (ddmr.ise, ddmr.iae, ddmr.itae):
        each(_arrays_1d(), lambda v: metric(v, 0.01))
        each(BAD_FLOATS, lambda v: metric([1.0, 2.0], v))
    t = np.linspace(0.0, 1.0, 5)
    each(_arrays_1d(), lambda v: ddmr.step_metrics(t, v, 0.0, 1.0))
    each(_arrays_1d(), lambda v: ddmr.step_metrics(v, t, 0.0, 1.0))
    each(BAD_FLOATS, lambda v: ddmr.step_metrics(t, t, v, 1.0))
    each(BAD_FLOATS, lambda v: ddmr.step_metrics(t, t, 0.0, v))


def test_optimizers():
    bounds = [(0.0, 1.0)] * 2
    small = dict(population=6, iterations=3)
    each(CALLABLES, lambda f: ddmr.minimize(f, bounds, **small))
    each(CALLABLES, lambda f: ddmr.minimize(f, bounds, vectorized=True, **small))
    each(CALLABLES, lambda f: ddmr.minimize(f, bounds, memo=True, **small))
    each(CALLABLES[:-2], lambda f: ddmr.minimize(lambda x: 1.0, bounds, callback=f, **small))
    bad_bounds = [[], [(1.0, 0.0)], [(NAN, 1.0)], [(0.0, INF)], [(-1e308, 1e308)], [(0.0, 1.0, 2.0)], [(0.0,)], [None], None, "b", np.zeros((2, 3)), np.zeros((2, 2, 2)), np.array([[0.0, 1.0]] * 3)[::-1], [(0.0, 0.0)], [(5e-324, 1e-323)]]
    each(bad_bounds, lambda b: ddmr.minimize(lambda x: float(np.sum(x)), b, **small))
    each(["", "pso", "GA", None, 3], lambda o: ddmr.minimize(lambda x: 1.0, bounds, optimizer=o, **small))
    each(BAD_INTS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, population=v, iterations=2, max_evaluations=50))
    each(BAD_INTS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, population=6, iterations=v, max_evaluations=50))
    each(BAD_INTS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, max_evaluations=v, **small))
    each(BAD_INTS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, seed=v, **small))
    each(BAD_INTS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, stall_limit=v, **small))
    each(BAD_FLOATS, lambda v: ddmr.minimize(lambda x: 1.0, bounds, target=v, **small))
    f = ddmr.TestFunction("sphere", 2)
    each([True, False], lambda v: ddmr.minimize(f, bounds, parallel=v, vectorized=True, **small))
    each([("sphere", 0), ("sphere", -1), ("sphere", 2**64), ("nope", 2), (None, 2), ("sphere", 1 << 40)], lambda a: ddmr.TestFunction(*a))
    each(_arrays_1d() + [[NAN, 1.0], [1e308, 1e308]], f)
    each(_arrays_1d() + [[NAN, 1.0], [INF, -INF], [f64 for f64 in (1e308, -1e308)]], ddmr.summary)
    each(_arrays_1d(), lambda v: ddmr.mann_whitney_u(v, [1.0, 2.0]))
    each(["", "EXACT", None], lambda m: ddmr.mann_whitney_u([1.0, 2.0], [3.0, 4.0], m))
    assert ddmr.summary([1e308, 1e308])["mean"] == 1e308
    with pytest.raises(ValueError, match="inf"):
        ddmr.summary([INF, -INF])
