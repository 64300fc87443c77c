//! A polygon footprint in the sampling planners: the fast validator agrees
//! with the world's dense sweep and turn checks, every returned path is
//! free for the footprint under an independent dense pose check, and a
//! long robot passes a corridor lengthwise only.

use crate::strategies;

use ddmr_occupancy_grid::{Footprint, OccupancyGrid, Path, PlanRequest, Planner, PlannerSettings, Point, Pose2, World};
use ddmr_sampling_planners::{PLANNERS, SegmentValidator};
use proptest::prelude::*;
use strategies::{SIDE, START_TIME, Scenario, scenario};

const VD: f64 = 0.05;

/// The signed turn from `from` to `to` the short way round.
fn short_turn(from: f64, to: f64) -> f64 {
    let mut d = (to - from).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d -= std::f64::consts::TAU;
    }
    d
}

/// An independent dense check of a timed path for the world's footprint:
/// every segment's states at spacing at most `vd` (both ends) heading
/// along the segment, and at every interior pose the turn from the
/// incoming to the outgoing heading at angular steps that move no point
/// of the footprint more than `vd`, each pose at its time through
/// [`World::is_pose_free_at`]. Calls `visit` with every pose checked.
fn dense_footprint_free(world: &World, path: &Path, vd: f64, mut visit: impl FnMut(Pose2)) -> bool {
    let (poses, times) = (path.poses(), path.times());
    let r = world.footprint().circumscribed_radius();
    let mut free = true;
    for i in 0..poses.len().saturating_sub(1) {
        let (a, b) = (poses[i].position(), poses[i + 1].position());
        let d = b - a;
        let theta = libm::atan2(d.y, d.x);
        let n = ((d.norm() / vd).ceil() as usize).max(1);
        for k in 0..=n {
            let s = k as f64 / n as f64;
            let p = a + d * s;
            let pose = Pose2::new(p.x, p.y, theta);
            visit(pose);
            free &= world.is_pose_free_at(pose, times[i] + (times[i + 1] - times[i]) * s);
        }
        if i > 0 {
            let from = poses[i - 1].theta;
            let turn = short_turn(from, theta);
            let m = ((turn.abs() * r / vd).ceil() as usize).max(1);
            for k in 0..=m {
                let pose = Pose2::new(a.x, a.y, from + turn * (k as f64 / m as f64));
                visit(pose);
                free &= world.is_pose_free_at(pose, times[i]);
            }
        }
    }
    free
}

fn settings() -> PlannerSettings {
    PlannerSettings::default()
        .with_validation_distance(VD)
        .and_then(|s| s.with_max_connection_distance(1.0))
        .expect("valid settings")
}

/// A random scenario with a rectangular robot (circumscribed radius at
/// most about 0.4 m) whose start pose is free.
fn rectangle_scenario(max_movers: usize) -> impl Strategy<Value = Scenario> {
    (scenario(max_movers), 0.2f64..0.7, 0.1f64..0.4).prop_filter_map(
        "the rectangle does not fit at the start",
        |(sc, length, width)| {
            let footprint = Footprint::rectangle(length, width).ok()?;
            let world = sc.world.clone().with_footprint(footprint);
            let start = Pose2::new(sc.start.x, sc.start.y, 0.0);
            world
                .is_pose_free_at(start, START_TIME)
                .then_some(Scenario { world, ..sc })
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    /// The validator's sweeps and turns give exactly the world's dense answers.
    #[test]
    fn validator_agrees_with_the_dense_footprint_checks(
        sc in rectangle_scenario(3),
        segments in prop::collection::vec(
            ((0.0..SIDE, 0.0..SIDE), 0.0f64..std::f64::consts::TAU, 0.0f64..3.0, 0.0f64..30.0, 0.0f64..8.0, 0.01f64..0.3, -7.0f64..7.0),
            16,
        ),
    ) {
        let v = SegmentValidator::new(&sc.world);
        prop_assert!(v.checks_turns());
        for ((x, y), angle, len, t_a, dt, vd, turn_to) in segments {
            let a = Point::new(x, y);
            let b = Point::new(x + len * libm::cos(angle), y + len * libm::sin(angle));
            let want = sc.world.segment_pose_free_at(a, t_a, b, t_a + dt, vd);
            prop_assert_eq!(v.is_free_at(a, t_a, b, t_a + dt, vd), want, "{:?} -> {:?} at {} vd {}", a, b, t_a, vd);
            prop_assert_eq!(v.is_free_static(a, b, vd) && v.is_free_moving(a, t_a, b, t_a + dt, vd), want);
            let turn = sc.world.turn_is_free_at(a, angle, turn_to, t_a, vd);
            prop_assert_eq!(v.turn_is_free_at(a, angle, turn_to, t_a, vd), turn, "turn at {:?} {} -> {}", a, angle, turn_to);
            prop_assert_eq!(
                v.turn_is_free_static(a, angle, turn_to, vd) && v.turn_is_free_moving(a, angle, turn_to, t_a, vd),
                turn
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Every registered planner's path is free for the rectangle, poses and
    /// turns, under the independent dense check.
    #[test]
    fn every_planner_path_is_footprint_free(sc in rectangle_scenario(2), seed in 0u64..1000) {
        let req = PlanRequest::new(&sc.world, sc.start_pose(), sc.goal_pose())
            .with_goal_tolerance(0.3)
            .with_nominal_speed(0.8)
            .with_start_time(START_TIME)
            .with_max_iterations(3000);
        for entry in PLANNERS {
            let mut planner = (entry.build)(&settings(), seed).expect("the registry builds");
            if let Ok(plan) = planner.plan(&req) {
                prop_assert!(
                    dense_footprint_free(&sc.world, &plan.path, VD, |_| ()),
                    "{}: the dense check finds the rectangle in collision",
                    entry.id
                );
                prop_assert!(sc.world.path_footprint_is_free(&plan.path, VD), "{}", entry.id);
            }
        }
    }
}

/// A 1.0 m x 0.4 m robot and a 0.7 m wide, 1.5 m long corridor through a
/// wall: the robot fits lengthwise (its half-width 0.2 m within the 0.35 m
/// half-corridor) but neither crosswise nor as its circumscribed disc
/// (radius 0.54 m), so every planner must drive it through heading along
/// the corridor.
#[test]
fn a_long_robot_passes_a_corridor_lengthwise() {
    let mut grid = OccupancyGrid::new(200, 120, 0.05, Point::origin()).expect("valid grid");
    grid.fill_rect(Point::new(4.25, 0.0), Point::new(5.75, 2.65), true)
        .expect("in the map");
    grid.fill_rect(Point::new(4.25, 3.35), Point::new(5.75, 6.0), true)
        .expect("in the map");
    let footprint = Footprint::rectangle(1.0, 0.4).expect("valid rectangle");
    let world = World::from_footprint(grid, footprint);
    // The disc robot of the circumscribed radius cannot enter the corridor.
    assert!(!world.is_free_static(Point::new(5.0, 3.0)));
    // The rectangle fits lengthwise, not crosswise.
    assert!(world.is_pose_free_static(Pose2::new(5.0, 3.0, 0.0)));
    assert!(!world.is_pose_free_static(Pose2::new(5.0, 3.0, std::f64::consts::FRAC_PI_2)));

    let req = PlanRequest::new(&world, Pose2::new(1.5, 3.0, 0.0), Pose2::new(8.5, 3.0, 0.0))
        .with_goal_tolerance(0.2)
        .with_max_iterations(30_000);
    for entry in PLANNERS {
        let mut solved = 0;
        for seed in 0..3 {
            let mut planner = (entry.build)(&settings(), seed).expect("the registry builds");
            let Ok(plan) = planner.plan(&req) else { continue };
            solved += 1;
            let mut in_corridor = 0;
            let free = dense_footprint_free(&world, &plan.path, VD, |pose| {
                if (4.25..=5.75).contains(&pose.x) {
                    in_corridor += 1;
                    // About 22 degrees off the corridor's axis is the most that
                    // fits (0.5 |sin| + 0.2 |cos| <= 0.375, the occupied cell
                    // centres' half-gap); 30 degrees is far from crosswise.
                    assert!(
                        libm::sin(pose.theta).abs() < 0.5,
                        "{} seed {seed}: heading {} in the corridor at ({}, {})",
                        entry.id,
                        pose.theta,
                        pose.x,
                        pose.y
                    );
                }
            });
            assert!(free, "{} seed {seed}: the dense check finds a collision", entry.id);
            assert!(
                in_corridor > 0,
                "{} seed {seed}: the path must pass the corridor",
                entry.id
            );
        }
        assert!(solved >= 1, "{}: no seed solved the corridor", entry.id);
    }
}
