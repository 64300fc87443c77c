"""ddmr: planning and control for two-wheel differential-drive mobile robots.

Python bindings of the ddmr Rust workspace: occupancy grids and worlds with
moving obstacles on numpy arrays, the registered planners (RRT, BiRRT, RRT*,
Hybrid A*), Reeds-Shepp and Dubins curves, the paper's PID tracker and
Kanayama's controller with closed-loop simulation and tracking costs, and
the six metaheuristic optimizers (PSO, FPA, CSA, SSA, BWOA, HBPO).

Plan on a numpy grid in three lines::

    import numpy as np, ddmr
    world = ddmr.World(ddmr.Grid.from_array(np.zeros((100, 100), bool), 0.1), robot_radius=0.2)
    plan = ddmr.birrt(world, (1, 1), (9, 9), seed=42)   # plan.poses: N x 3 array

Every randomised call takes a ``seed`` and gives the same result as the
Rust API with that seed. Errors are :class:`DdmrError` subclasses carrying
the Rust message; bad input raises :class:`InvalidInput`, a ``ValueError``.
"""

import typing as _t

from ._ddmr import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    NO_INFORMATION,
    Costmap,
    Curve,
    DdmrError,
    DiffDrive,
    Footprint,
    Grid,
    InvalidInput,
    Kanayama,
    KanayamaCost,
    MapFileError,
    MapIoError,
    MovingObstacle,
    NavigationRecord,
    NoPathFound,
    OptimizationResult,
    Path,
    Plan,
    Planner,
    PlanStats,
    Reference,
    Scenario,
    Shape,
    TestFunction,
    Track,
    TrackingController,
    TrackingCost,
    World,
    __version__,
    dubins,
    dubins_length,
    iae,
    inflation_cost,
    ise,
    itae,
    mann_whitney_u,
    minimize,
    navigate,
    optimizers,
    planners,
    reeds_shepp,
    reeds_shepp_length,
    simulate,
    step_metrics,
    summary,
)

PoseLike = _t.Union[_t.Sequence[float], _t.Any]

_REQUEST_KEYS = frozenset(
    {
        "goal_tolerance",
        "goal_heading_tolerance",
        "start_time",
        "nominal_speed",
        "max_iterations",
        "max_wall_time",
    }
)


def _split(kwargs: dict) -> "tuple[dict, dict]":
    request = {k: v for k, v in kwargs.items() if k in _REQUEST_KEYS}
    config = {k: v for k, v in kwargs.items() if k not in _REQUEST_KEYS}
    return config, request


def plan(
    world: World,
    start: PoseLike,
    goal: PoseLike,
    planner: str = "BiRrt",
    *,
    seed: int = 0,
    validation_distance: _t.Optional[float] = None,
    max_connection_distance: _t.Optional[float] = None,
    **request: _t.Any,
) -> Plan:
    """Plans with a registered planner (see :func:`planners`) built with
    its defaults and seeded with ``seed``; ``request`` takes the keyword
    arguments of :meth:`Planner.plan` (``goal_tolerance``,
    ``goal_heading_tolerance``, ``start_time``, ``nominal_speed``,
    ``max_iterations``, ``max_wall_time``)."""
    p = Planner(
        planner,
        seed=seed,
        validation_distance=validation_distance,
        max_connection_distance=max_connection_distance,
    )
    return p.plan(world, start, goal, **request)


def rrt(world: World, start: PoseLike, goal: PoseLike, *, seed: int = 0, **kwargs: _t.Any) -> Plan:
    """RRT (MATLAB ``plannerRRT``). Keyword arguments: those of
    :meth:`Planner.rrt` (configuration) and of :meth:`Planner.plan` (request)."""
    config, request = _split(kwargs)
    return Planner.rrt(seed=seed, **config).plan(world, start, goal, **request)


def birrt(world: World, start: PoseLike, goal: PoseLike, *, seed: int = 0, **kwargs: _t.Any) -> Plan:
    """BiRRT / RRT-Connect (MATLAB ``plannerBiRRT``). Keyword arguments:
    those of :meth:`Planner.birrt` and of :meth:`Planner.plan`."""
    config, request = _split(kwargs)
    return Planner.birrt(seed=seed, **config).plan(world, start, goal, **request)


def rrt_star(world: World, start: PoseLike, goal: PoseLike, *, seed: int = 0, **kwargs: _t.Any) -> Plan:
    """RRT* (choose-parent and rewiring). Keyword arguments: those of
    :meth:`Planner.rrt_star` and of :meth:`Planner.plan`."""
    config, request = _split(kwargs)
    return Planner.rrt_star(seed=seed, **config).plan(world, start, goal, **request)


def hybrid_astar(world: World, start: PoseLike, goal: PoseLike, **kwargs: _t.Any) -> Plan:
    """Hybrid A* (deterministic). Keyword arguments: those of
    :meth:`Planner.hybrid_astar` and of :meth:`Planner.plan`."""
    config, request = _split(kwargs)
    return Planner.hybrid_astar(**config).plan(world, start, goal, **request)


__all__ = [
    "FREE_SPACE",
    "INSCRIBED_INFLATED_OBSTACLE",
    "LETHAL_OBSTACLE",
    "NO_INFORMATION",
    "Costmap",
    "Curve",
    "DdmrError",
    "DiffDrive",
    "Footprint",
    "Grid",
    "InvalidInput",
    "Kanayama",
    "KanayamaCost",
    "MapFileError",
    "MapIoError",
    "MovingObstacle",
    "NavigationRecord",
    "NoPathFound",
    "OptimizationResult",
    "Path",
    "Plan",
    "PlanStats",
    "Planner",
    "Reference",
    "Scenario",
    "Shape",
    "TestFunction",
    "Track",
    "TrackingController",
    "TrackingCost",
    "World",
    "__version__",
    "birrt",
    "dubins",
    "dubins_length",
    "hybrid_astar",
    "iae",
    "inflation_cost",
    "ise",
    "itae",
    "mann_whitney_u",
    "minimize",
    "navigate",
    "optimizers",
    "plan",
    "planners",
    "reeds_shepp",
    "reeds_shepp_length",
    "rrt",
    "rrt_star",
    "simulate",
    "step_metrics",
    "summary",
]
