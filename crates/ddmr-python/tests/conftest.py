"""Shared fixtures of the ddmr Python tests."""

import json
import pathlib

import numpy as np
import pytest

import ddmr

DATA = pathlib.Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def golden():
    """The Rust results of tests/golden.rs (checked there against the Rust crates)."""
    return json.loads((DATA / "golden.json").read_text())


def golden_world() -> ddmr.World:
    """The world of tests/golden.rs: a 20 m map at 0.1 m with a wall and a
    disc going back and forth across the goal side."""
    grid = ddmr.Grid(200, 200, 0.1)
    grid.fill_rect((9.5, 0.0), (10.5, 14.0))
    disc = ddmr.MovingObstacle(ddmr.Shape.disc(0.8), (15.0, 2.0), (15.0, 18.0), 0.5, policy="ping_pong")
    return ddmr.World(grid, robot_radius=0.3, obstacles=[disc])


def shifted_sphere(x) -> float:
    """tests/golden.rs's `shifted`, operation for operation."""
    s = 0.0
    for i, v in enumerate(x):
        w = float(i) + 1.0
        d = v - w * 0.25
        s += d * d * w
    return float(s)


def shifted_sphere_rows(xs: np.ndarray) -> np.ndarray:
    """`shifted_sphere` of every row, with the same operations per element."""
    s = np.zeros(xs.shape[0])
    for i in range(xs.shape[1]):
        w = float(i) + 1.0
        d = xs[:, i] - w * 0.25
        s += d * d * w
    return s
