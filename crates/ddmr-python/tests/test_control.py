"""References, simulate, the tracking costs and the metrics."""

import csv
import math

import numpy as np
import pytest
from scipy import signal

import ddmr
from conftest import DATA

ROBOT = ddmr.DiffDrive(max_wheel_speed=40.0)
GAINS = [2.0, 0.5, 0.0, 6.0, 0.0, 0.1]


def test_references_follow_their_equations():
    t = np.linspace(0.0, 60.0, 7)
    circle = ddmr.Reference.circle().sample_many(t)
    np.testing.assert_allclose(circle["x"], 1.0 + np.cos(0.1 * t), atol=1e-12)
    np.testing.assert_allclose(circle["y"], np.sin(0.1 * t), atol=1e-12)
    np.testing.assert_allclose(circle["v"], 0.1, atol=1e-12)
    assert ddmr.Reference.circle().duration == pytest.approx(20 * math.pi)
    one = ddmr.Reference.infinity().sample(3.0)
    many = ddmr.Reference.infinity().sample_many([3.0])
    assert one["x"] == many["x"][0] and set(one) == set(many)
    step = ddmr.Reference.step(speed=0.0, step_time=1.0, height=2.0, duration=5.0)
    assert step.sample(0.5)["y"] == 0.0 and step.sample(1.5)["y"] == 2.0
    assert step.kind == "step" and step.duration == 5.0


def test_simulate_returns_arrays_and_metrics():
    trace = ddmr.simulate(ddmr.Reference.circle(), GAINS, robot=ROBOT, initial_pose=(1.8, 0.0, 1.5))
    n = len(trace["t"])
    assert n == round(20 * math.pi / 0.01) + 1
    for key in ["x", "y", "theta", "ref_x", "ref_y", "e_d", "e_theta", "v", "omega", "wheel_left", "wheel_right"]:
        assert trace[key].shape == (n,) and trace[key].dtype == np.float64
    assert not trace["diverged"]
    assert np.abs(np.stack([trace["wheel_left"], trace["wheel_right"]])).max() <= 40.0 + 1e-9
    m = trace["metrics"]
    # The ISE is the trapezoidal integral of the two error signals.
    e2 = trace["e_d"] ** 2 + trace["e_theta"] ** 2
    assert m["ise"] == pytest.approx(0.01 * (e2.sum() - 0.5 * (e2[0] + e2[-1])), rel=1e-12)
    assert m["ise"] == pytest.approx(m["ise_distance"] + m["ise_heading"])
    late = ddmr.simulate(
        ddmr.Reference.circle(), GAINS, robot=ROBOT, initial_pose=(1.8, 0.0, 1.5), metrics_from=15.7
    )["metrics"]
    assert late["samples"] < m["samples"] and late["mean_position_error"] < 0.1


def test_controllers_and_the_paper_defaults():
    pid = ddmr.TrackingController(GAINS, standoff=0.1, anti_windup="clamping", drive=ROBOT)
    assert pid.gains == GAINS and pid.standoff == 0.1
    kanayama = ddmr.Kanayama()
    assert kanayama.gains == (2.0, 25.0, 10.0)
    for controller in [pid, kanayama, ddmr.TrackingController(GAINS, anti_windup=("back_calculation", 1.0))]:
        trace = ddmr.simulate(ddmr.Reference.infinity(), controller, robot=ROBOT, duration=20.0)
        assert not trace["diverged"] and np.isfinite(trace["metrics"]["ise"])


def test_the_cost_is_the_simulated_ise():
    reference = ddmr.Reference.circle()
    cost = ddmr.TrackingCost(reference, robot=ROBOT, duration=10.0)
    assert cost.dim == 6 and cost.steps == 1000
    trace = ddmr.simulate(reference, GAINS, robot=ROBOT, duration=10.0)
    assert cost(GAINS) == pytest.approx(trace["metrics"]["ise"], rel=1e-9)
    assert cost.evaluate_reference(GAINS) == pytest.approx(cost(GAINS), rel=1e-9)
    rows = np.random.default_rng(0).uniform(0, 20, size=(37, 6))
    batch = cost.evaluate_batch(rows)
    np.testing.assert_array_equal(batch, [cost(r) for r in rows])  # the same bits, batch or not
    assert cost([math.nan] * 6) == math.inf and cost([1.0] * 5) == math.inf


def test_a_planned_path_as_reference():
    world = ddmr.World(ddmr.Grid(100, 100, 0.1), robot_radius=0.2)
    plan = ddmr.birrt(world, (1, 1), (9, 9), seed=4, shortcut=True)
    reference = ddmr.Reference.path(plan, 0.2, acceleration=0.5, tangent_headings=True)
    assert reference.kind == "path" and reference.duration > plan.length / 0.2
    trace = ddmr.simulate(reference, ddmr.Kanayama(), robot=ROBOT, initial_pose=tuple(plan.poses[0]))
    end = np.array([trace["x"][-1], trace["y"][-1]])
    assert np.linalg.norm(end - plan.poses[-1, :2]) < 0.05


def test_integral_criteria():
    rng = np.random.default_rng(5)
    v, dt = rng.normal(size=101), 0.02
    trap = lambda y: dt * (y.sum() - 0.5 * (y[0] + y[-1]))  # noqa: E731
    assert ddmr.ise(v, dt) == pytest.approx(trap(v**2))
    assert ddmr.iae(v, dt) == pytest.approx(trap(np.abs(v)))
    assert ddmr.itae(v, dt) == pytest.approx(trap(np.arange(101) * dt * np.abs(v)))


def test_step_metrics_against_python_control():
    """tests/data/step_metrics.csv: python-control 0.10.2's step_info on
    first- and second-order responses (regenerated here with numpy / SciPy);
    python-control does not interpolate, so times agree to one sample."""
    with open(DATA / "step_metrics.csv") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    for r in rows:
        dt, k = r["dt"], r["final_value"]
        t = np.arange(0.0, r["t_end"] + dt / 2, dt)
        if not math.isnan(r["tau"]):
            y = k * (1.0 - np.exp(-t / r["tau"]))
        else:
            wn, z = r["omega_n"], r["zeta"]
            _, y = signal.step(signal.lti([k * wn**2], [1.0, 2 * z * wn, wn**2]), T=t)
        m = ddmr.step_metrics(t, y, 0.0, k)
        assert m["rise_time"] == pytest.approx(r["rise_time_10_90"], abs=dt * 1.01)
        assert m["settling_time"] == pytest.approx(r["settling_time_2pct"], abs=dt * 1.01)
        assert m["overshoot_percent"] == pytest.approx(r["overshoot_percent"], abs=1e-6)
        assert m["peak"] == pytest.approx(r["peak"], rel=1e-6)
