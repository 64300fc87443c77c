"""Keyframe tracks, obstacles on them, and the scenario format and generator."""

import json
import math

import numpy as np
import pytest

import ddmr

SQUARE = [(0, 0, 0), (1, 1, 0), (2, 1, 1), (3, 0, 1)]


def test_catmull_rom_matches_its_closed_form():
    t = ddmr.Track(SQUARE)
    # Segment 1 at s = 1/2 with tangents (0.5, 0.5) and (-0.5, 0.5): (1.125, 0.5).
    x, y = t.position_at(1.5)
    assert x == pytest.approx(1.125, abs=1e-12) and y == pytest.approx(0.5, abs=1e-12)
    assert t.velocity_at(1.0) == pytest.approx((0.5, 0.5), abs=1e-12)
    assert t.keyframes.shape == (4, 3) and t.end == "stop" and t.interpolation == "catmull_rom"
    assert t.position_at(99.0) == (0.0, 1.0)


def test_closed_linear_loops_repeat_every_lap():
    t = ddmr.Track(SQUARE + [(4, 0, 0)], interpolation="linear", end="closed", time_offset=0.5)
    assert t.lap_time == 4.0 and t.max_speed == pytest.approx(1.0)
    assert t.position_at(1.0) == pytest.approx(t.position_at(5.0))
    assert t.position_at(0.0) == pytest.approx((0.5, 0.0))
    o = ddmr.MovingObstacle.on_track(ddmr.Shape.disc(0.5), t)
    assert o.track is not None and o.policy == "track"
    assert o.distance_at(0.5, 0.0, 0.0) == 0.0
    assert o.velocity_at(0.0) == pytest.approx((1.0, 0.0))
    assert ddmr.MovingObstacle(ddmr.Shape.disc(1.0), (0, 0)).track is None


@pytest.mark.parametrize(
    "keys, kwargs, words",
    [
        ([(0, 0, 0), (0, 1, 0)], {}, "increase strictly"),
        ([(0, 0, 0), (1, math.nan, 0)], {}, "finite"),
        ([(0, 3, 0)], {"end": "jump"}, "looping track"),
        ([(0, 0, 0), (1, 1, 0)], {"end": "closed"}, "closed track"),
        ([(0, 0, 0)], {"end": "round"}, "end must be"),
        ([(0, 0, 0)], {"interpolation": "cubic"}, "interpolation must be"),
        ([(0, 0, 0)], {"time_offset": math.inf}, "time offset"),
    ],
)
def test_bad_tracks_raise_invalid_input(keys, kwargs, words):
    with pytest.raises(ddmr.InvalidInput, match=words):
        ddmr.Track(keys, **kwargs)
    with pytest.raises(ddmr.InvalidInput):
        ddmr.Track(np.zeros((2, 2)))


def test_generated_worlds_follow_the_recipe_and_round_trip():
    s = ddmr.Scenario.dynabarn("hard", 3)
    assert 20 <= len(s.world.obstacles) <= 24
    assert s.start == pytest.approx((11.0, 0.0, math.pi))
    assert s.goal_at() == (-9.0, 0.0) and s.goal_tolerance == 1.0 and s.time_limit == 100.0
    again = ddmr.Scenario.from_json(s.to_json())
    for a, b in zip(s.world.obstacles, again.world.obstacles):
        assert a.position_at(12.3) == b.position_at(12.3)
    assert ddmr.Scenario.dynabarn("hard", 3).to_json() == s.to_json()
    assert ddmr.Scenario.dynabarn("hard", 4).to_json() != s.to_json()
    with pytest.raises(ddmr.InvalidInput, match="difficulty"):
        ddmr.Scenario.dynabarn("insane", 1)


def test_scenario_files_are_read_with_clear_errors(tmp_path):
    doc = {
        "arena": {"origin": [0, 0], "size": [10, 6], "resolution": 0.1},
        "robot_radius": 0.2,
        "start": [1, 3, 0],
        "goal": {"at": [9, 3], "tolerance": 0.5},
        "time_limit": 60,
        "obstacles": [
            {"shape": {"Disc": {"radius": 0.5}}, "track": {"keyframes": [[0, 5, 5], [4, 5, 1], [8, 5, 5]], "end": "closed"}}
        ],
    }
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    s = ddmr.Scenario.load(path)
    assert len(s.world.obstacles) == 1 and s.world.obstacles[0].track.end == "closed"
    doc["colour"] = "red"
    with pytest.raises(ddmr.InvalidInput, match="unknown field `colour`"):
        ddmr.Scenario.from_json(json.dumps(doc))
    with pytest.raises(ddmr.MapIoError):
        ddmr.Scenario.load(tmp_path / "missing.json")


def test_navigation_runs_are_reproducible_and_records_hold_the_trajectory():
    s = ddmr.Scenario.dynabarn("easy", 0)
    a = ddmr.navigate(s, ddmr.Planner("HybridAStar"), prediction="oracle", config={"nominal_speed": 1.5})
    b = ddmr.navigate(s, ddmr.Planner("HybridAStar"), prediction="oracle", config={"nominal_speed": 1.5})
    assert a.outcome == b.outcome and np.array_equal(a.trajectory, b.trajectory)
    traj = a.trajectory
    assert traj.shape[1] == 7 and traj[0, 0] == 0.0
    assert traj[0, 1:4] == pytest.approx(s.start)
    # Times step by the default 0.01 s; the run ends at the record's end time.
    assert np.allclose(np.diff(traj[:, 0]), 0.01)
    assert traj[-1, 0] == pytest.approx(a.t_end)
    if a.outcome == "reached":
        end = traj[-1, 1:3]
        assert np.hypot(*(end - np.array(s.goal_at(a.t_end)))) <= s.goal_tolerance + 1e-9
        assert a.time_to_goal == pytest.approx(a.t_end)
    # Speeds within the 60 rad/s wheel limit of the paper's 0.033 m wheels.
    assert np.all(np.abs(traj[:, 4]) <= 60 * 0.033 + 1e-9)
    assert json.loads(a.to_json())["outcome"]
    assert a.plans >= 1


def test_mppi_follows_as_a_registered_follower_and_is_reproducible():
    s = ddmr.Scenario.dynabarn("easy", 0)
    runs = [
        ddmr.navigate(s, ddmr.Planner("HybridAStar"), follower="mppi", prediction="oracle", config={"nominal_speed": 1.5})
        for _ in range(2)
    ]
    a, b = runs
    assert a.outcome == b.outcome and np.array_equal(a.trajectory, b.trajectory)
    assert json.loads(a.to_json())["follower"] == "mppi"
    # Speeds within the wheel limit.
    assert np.all(np.abs(a.trajectory[:, 4]) <= 60 * 0.033 + 1e-9)


def test_navigation_rejects_bad_arguments():
    s = ddmr.Scenario.dynabarn("easy", 0)
    p = ddmr.Planner("HybridAStar")
    with pytest.raises(ddmr.InvalidInput, match="follower"):
        ddmr.navigate(s, p, follower="joystick")
    with pytest.raises(ddmr.InvalidInput, match="prediction"):
        ddmr.navigate(s, p, prediction="psychic")
    with pytest.raises(ddmr.InvalidInput, match="sensing_period"):
        ddmr.navigate(s, p, config={"sensing_period": -1.0})
    with pytest.raises(ddmr.InvalidInput, match="unknown field"):
        ddmr.navigate(s, p, config={"nominal_sped": 1.0})
    with pytest.raises(ddmr.InvalidInput):
        ddmr.navigate(s, p, wheel_limit=math.nan)
