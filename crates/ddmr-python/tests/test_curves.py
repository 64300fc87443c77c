"""Reeds-Shepp lengths against the independent `rsplan` package and OMPL
2.0.1 (tests/data/reeds_shepp.csv, dubins.csv: copies of
shared/reference/), and the sampled curves' geometry."""

import csv
import math

import numpy as np
import pytest
import rsplan

import ddmr
from conftest import DATA


def rsplan_length(start, goal, radius: float) -> float:
    # length_tolerance=0: the shortest path (rsplan otherwise prefers fewer
    # segments within 2 m).
    return rsplan.path(tuple(start), tuple(goal), radius, 0.0, 10.0, length_tolerance=0.0).total_length


def random_pairs(n: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        start = (rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-math.pi, math.pi))
        goal = (rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-math.pi, math.pi))
        yield start, goal, float(rng.uniform(0.3, 3.0))


def test_reeds_shepp_lengths_match_rsplan():
    worst = 0.0
    for start, goal, r in random_pairs(300, seed=17):
        ours = ddmr.reeds_shepp(start, goal, r).length
        theirs = rsplan_length(start, goal, r)
        # rsplan solves a subset of the words (and rounds its segment
        # lengths through angle wrapping), so it is never shorter than the
        # true optimum: ours is at most rsplan's, and equal where rsplan has
        # the optimal word.
        assert ours <= theirs + 1e-9 * max(1.0, theirs)
        worst = max(worst, abs(ours - theirs) / theirs)
    assert worst < 1e-9, f"largest relative difference from rsplan: {worst:.3e}"


def reference_rows(name: str):
    with open(DATA / name) as f:
        for row in csv.DictReader(f):
            v = {k: float(x) for k, x in row.items()}
            yield (v["x0"], v["y0"], v["theta0"]), (v["x1"], v["y1"], v["theta1"]), v["turning_radius"], v["length"]


def test_reeds_shepp_lengths_match_ompl_and_rsplan_on_the_shared_reference():
    for start, goal, r, length in reference_rows("reeds_shepp.csv"):
        assert ddmr.reeds_shepp(start, goal, r).length == pytest.approx(length, rel=1e-9, abs=1e-9)
        assert ddmr.reeds_shepp_length(start, goal, r) == pytest.approx(length, rel=1e-9, abs=1e-9)


def test_dubins_lengths_match_ompl():
    for start, goal, r, length in reference_rows("dubins.csv"):
        assert ddmr.dubins(start, goal, r).length == pytest.approx(length, rel=1e-9, abs=1e-9)
        assert ddmr.dubins_length(start, goal, r) == pytest.approx(length, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("family", [ddmr.reeds_shepp, ddmr.dubins])
def test_sampled_curves_are_continuous_and_end_at_the_goal(family):
    start, goal, r = (1.0, -2.0, 0.3), (-4.0, 3.0, 2.5), 1.2
    curve = family(start, goal, r)
    poses = curve.sample(0.05)
    np.testing.assert_allclose(poses[0], start, atol=1e-12)
    np.testing.assert_allclose(poses[-1], goal, atol=1e-12)
    steps = np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1)
    assert steps.max() <= 0.05 + 1e-9
    # Arc length of the polyline is the curve length to chord accuracy.
    assert steps.sum() == pytest.approx(curve.length, rel=1e-3)
    assert sum(seg[2] for seg in curve.segments) == pytest.approx(curve.length)
    detail = curve.sample_detailed(0.05)
    np.testing.assert_array_equal(detail["poses"], poses)
    assert detail["distance"][-1] == pytest.approx(curve.length)
    assert curve.pose_at(curve.length) == pytest.approx(goal)
    if family is ddmr.dubins:
        assert curve.cusps == 0 and all(seg[1] == 1 for seg in curve.segments)
    assert curve.family == ("dubins" if family is ddmr.dubins else "reeds_shepp")
