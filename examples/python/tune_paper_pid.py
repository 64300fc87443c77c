"""Tunes the paper's PID tracker with HBPO, from Python.

The paper's set-up (Hassan, Abed and Al-Hussaibi, section V): its robot
(wheel radius 0.033 m, track 0.105 m) with wheels limited to 40 rad/s, the
circle of eq. 25 for one lap (62.8 s at dt = 0.01 s), the ISE of eq. 24 as
the cost, every gain in [0, 100], population 30 and 100 iterations. The cost
is the native `ddmr.TrackingCost`, so each population is evaluated in Rust
without the GIL (in parallel with --parallel); the same seed gives the same
gains as `ddmr-experiments` in Rust. PSO runs with the same seed and budget
for comparison, then the tuned gains are simulated and their metrics printed.

    pip install ./crates/ddmr-python
    python examples/python/tune_paper_pid.py [--quick] [--parallel] [--seed N]
"""

import argparse
import time

import numpy as np

import ddmr


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="population 10, 10 iterations")
    parser.add_argument("--parallel", action="store_true", help="evaluate each population on every core")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    population, iterations = (10, 10) if args.quick else (30, 100)

    robot = ddmr.DiffDrive(max_wheel_speed=40.0)
    circle = ddmr.Reference.circle()  # eq. 25: centre (1, 0), radius 1 m, 0.1 rad/s
    cost = ddmr.TrackingCost(circle, robot=robot, dt=0.01)
    bounds = [(0.0, 100.0)] * 6
    print(f"circle, one lap: {cost.steps} steps per evaluation, population {population}, {iterations} iterations")

    results = {}
    for name in ["HBPO", "PSO"]:
        t0 = time.perf_counter()
        r = ddmr.minimize(
            cost,
            bounds,
            optimizer=name,
            population=population,
            iterations=iterations,
            seed=args.seed,
            parallel=args.parallel,
        )
        elapsed = time.perf_counter() - t0
        results[name] = r
        gains = np.array2string(r.best_position, precision=3, separator=", ")
        print(f"{name:>5}: ISE {r.best_value:.6f} with gains {gains} ({r.evaluations} evaluations, {elapsed:.2f} s)")

    best = results["HBPO"]
    trace = ddmr.simulate(circle, best.best_position, robot=robot, metrics_from=circle.duration / 4)
    m = trace["metrics"]
    print(
        f"HBPO gains simulated: ISE {ddmr.simulate(circle, best.best_position, robot=robot)['metrics']['ise']:.6f}; "
        f"after the first quarter lap mean position error {m['mean_position_error'] * 100:.2f} cm, "
        f"RMS heading error {np.degrees(m['rms_heading_error']):.2f} deg, "
        f"largest wheel speed {np.abs(np.stack([trace['wheel_left'], trace['wheel_right']])).max():.1f} rad/s"
    )


if __name__ == "__main__":
    main()
