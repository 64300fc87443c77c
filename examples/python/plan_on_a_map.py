"""Plans across Nav2's depot map with ddmr's planners, from Python.

The map (maps/depot.pgm and depot.yaml, a ROS map_server map of a simulated
depot, 30 m x 15 m at 5 cm; from Nav2, Apache License 2.0, see
maps/README.md) is loaded with `ddmr.Grid.from_ros_map`; the robot is a
0.25 m disc. Hybrid A* (Reeds-Shepp, 1 m turning radius), a seeded BiRRT
with shortcutting and a seeded RRT* plan from the depot's open floor to an
aisle between the shelves; each path is checked against the map and, if
matplotlib is installed, all three are drawn over the map.

    pip install ./crates/ddmr-python matplotlib
    python examples/python/plan_on_a_map.py [OUT.png]
"""

import pathlib
import sys

import numpy as np

import ddmr

HERE = pathlib.Path(__file__).resolve().parent


def main() -> None:
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path("plan_on_a_map.png")
    grid = ddmr.Grid.from_ros_map(HERE / "maps" / "depot.yaml")
    (x0, y0), (x1, y1) = grid.bounds
    print(f"map: {grid.width} x {grid.height} cells at {grid.resolution} m, {grid.count_occupied()} occupied")
    world = ddmr.World(grid, robot_radius=0.25)

    start, goal = (2.0, 8.0, 0.0), (21.5, 4.4, 0.0)
    request = dict(goal_tolerance=0.2, nominal_speed=0.5)
    plans = {
        "Hybrid A*": ddmr.hybrid_astar(world, start, goal, turning_radius=1.0, **request),
        "BiRRT": ddmr.birrt(world, start, goal, seed=42, shortcut=True, validation_distance=0.02, **request),
        "RRT*": ddmr.rrt_star(world, start, goal, seed=42, validation_distance=0.02, max_iterations=3000, **request),
    }
    for name, plan in plans.items():
        assert world.path_is_free(plan, 0.01), f"{name}: the path collides"
        print(
            f"{name:>9}: {plan.length:6.2f} m (raw {plan.raw_length:6.2f} m), {len(plan.poses):4d} poses, "
            f"{plan.path.cusps} cusps, clearance >= {world.path_clearance(plan.path.resample(0.02)):.2f} m, "
            f"planned in {plan.stats.wall_time * 1e3:7.1f} ms"
        )

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(12, 6.5))
    ax.imshow(grid.to_array(), origin="lower", extent=[x0, x1, y0, y1], cmap="Greys", interpolation="nearest")
    for name, plan in plans.items():
        poses = plan.poses
        ax.plot(poses[:, 0], poses[:, 1], lw=1.8, label=f"{name} ({plan.length:.1f} m)")
    ax.plot(*start[:2], "go", ms=8, label="start")
    ax.plot(*goal[:2], "r*", ms=12, label="goal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Nav2 depot map, 0.25 m robot")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
