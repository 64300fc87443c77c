//! Unit tests of the dense check and the world generators.

use super::worlds::RESOLUTION;
use super::*;
use crate::{MovingObstacle, ObstacleShape, OccupancyGrid, Path, PlanRequest, Point, Pose2, World};
fn world() -> World {
    let mut g = OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap();
    g.fill_rect(Point::new(4.0, 4.0), Point::new(6.0, 6.0), true).unwrap();
    let o = MovingObstacle::new(
        ObstacleShape::disc(0.5).unwrap(),
        Point::new(8.0, 0.0),
        Point::new(8.0, 10.0),
        1.0,
    )
    .unwrap();
    World::new(g, 0.25).unwrap().with_obstacle(o)
}

#[test]
fn flags_each_kind_once() {
    let w = world();
    let req = PlanRequest::new(&w, Pose2::new(1.0, 5.0, 0.0), Pose2::new(9.5, 5.0, 0.0));
    // Through the block, then across the disc's track at t ~ 5.5-8: the disc is at y ~ 5.5-8.
    let p = Path::from_points(&[Point::new(1.0, 5.0), Point::new(9.5, 5.0)], 0.0, 1.0).unwrap();
    let v = check_path(&req, &p, &PathCheck::default());
    assert!(matches!(v[..], [PathViolation::StaticCollision { .. }]), "{v:?}");
    // Crossing the disc's track: x = 8 at t = 1, when the disc is at (8, 1).
    let req2 = PlanRequest::new(&w, Pose2::new(7.0, 1.5, 0.0), Pose2::new(9.5, 1.5, 0.0));
    let p = Path::from_points(&[Point::new(7.0, 1.5), Point::new(9.5, 1.5)], 0.0, 1.0).unwrap();
    let v = check_path(&req2, &p, &PathCheck::default());
    assert!(
        matches!(v[..], [PathViolation::MovingCollision { obstacle: 0, .. }]),
        "{v:?}"
    );
    let unchecked = PathCheck {
        moving_obstacles: false,
        ..PathCheck::default()
    };
    assert_eq!(check_path(&req2, &p, &unchecked), vec![]);
    // Wrong timing, start and goal.
    let p = Path::from_points(&[Point::new(1.0, 4.0), Point::new(1.0, 2.0)], 3.0, 2.0).unwrap();
    let v = check_path(&req, &p, &PathCheck::default());
    assert!(v.iter().any(|x| matches!(x, PathViolation::WrongStart { .. })));
    assert!(v.iter().any(|x| matches!(x, PathViolation::WrongStartTime { .. })));
    assert!(v.iter().any(|x| matches!(x, PathViolation::GoalNotReached { .. })));
    assert!(v.iter().any(|x| matches!(x, PathViolation::Timing { index: 0, .. })));
}

#[test]
fn a_clear_path_passes_and_grazing_within_the_allowance_is_tolerated() {
    let w = world();
    let req = PlanRequest::new(&w, Pose2::new(1.0, 1.0, 0.0), Pose2::new(1.0, 9.0, 0.0));
    let p = Path::from_points(&[Point::new(1.0, 1.0), Point::new(1.0, 9.0)], 0.0, 1.0).unwrap();
    assert_eq!(check_path(&req, &p, &PathCheck::default()), vec![]);
    // The world calls x = 3.79 free (its cell's centre, 3.75, is 0.3 from the
    // block's nearest centre, 4.05), though the disc reaches 0.04 m into the block.
    let x = 3.79;
    assert!(w.is_free_static(Point::new(x, 5.0)));
    let req = PlanRequest::new(&w, Pose2::new(x, 1.0, 0.0), Pose2::new(x, 9.0, 0.0));
    let p = Path::from_points(&[Point::new(x, 1.0), Point::new(x, 9.0)], 0.0, 1.0).unwrap();
    assert!(w.path_is_free(&p, 0.01));
    assert_eq!(check_path(&req, &p, &PathCheck::default()), vec![]);
}
#[test]
fn generated_queries_are_valid_and_reproducible() {
    for seed in 0..40 {
        let q = random_query(seed).unwrap();
        assert_eq!(q.request().validate(), Ok(()), "seed {seed}");
        let again = random_query(seed).unwrap();
        assert_eq!(
            (q.start, q.goal, q.start_time),
            (again.start, again.goal, again.start_time)
        );
    }
    for q in [
        open_query(),
        detour_query(),
        walled_goal_query(10.0),
        walled_goal_query(40.0),
    ] {
        assert_eq!(q.unwrap().request().validate(), Ok(()));
    }
    assert!(walled_goal_query(3.0).is_err());
}

#[test]
fn the_wall_ring_is_closed() {
    let q = walled_goal_query(10.0).unwrap();
    // Every straight ray from the goal to the map border crosses the wall.
    for k in 0..64 {
        let a = f64::from(k) * core::f64::consts::TAU / 64.0;
        let far = q.goal.position() + nalgebra::Vector2::new(libm::cos(a), libm::sin(a)) * 2.0;
        assert!(
            !q.world.segment_is_free_at(q.goal.position(), 0.0, far, 0.0, 0.01),
            "ray {k}"
        );
    }
}

#[test]
fn suite_worlds_use_the_documented_resolution() {
    assert_eq!(open_query().unwrap().world.grid().resolution(), RESOLUTION);
}

#[test]
fn the_independent_static_rule_agrees_with_the_world() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for seed in 0..20 {
        let q = random_query(seed).unwrap();
        let (lo, hi) = q.world.bounds();
        let mut blocked = 0;
        for _ in 0..2000 {
            let p = Point::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y));
            let mine = super::check::static_overlap(&q.world, p, 0.0).is_none();
            // Points on a cell border may see the neighbour's rule: skip them.
            let (fx, fy) = (p.x / RESOLUTION, p.y / RESOLUTION);
            if (fx - fx.round()).abs() < 1e-6 || (fy - fy.round()).abs() < 1e-6 {
                continue;
            }
            assert_eq!(mine, q.world.is_free_static(p), "seed {seed} at {p:?}");
            blocked += usize::from(!mine);
        }
        assert!(blocked > 0 || q.world.grid().count_occupied() == 0, "seed {seed}");
    }
}

/// A 1.0 m x 0.4 m robot beside a wall (x >= 5): heading along the wall 0.3 m
/// away it fits, heading at the wall 0.4 m away it does not, though its
/// centre is as far from the wall either way; and a turn at a vertex next to
/// the wall is checked too.
#[test]
fn a_polygon_footprint_is_checked_pose_by_pose() {
    let mut g = OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap();
    g.fill_rect(Point::new(5.0, 0.0), Point::new(10.0, 10.0), true).unwrap();
    let w = World::from_footprint(g, crate::Footprint::rectangle(1.0, 0.4).unwrap());
    let check = PathCheck::default().with_footprint_spacing(0.05);
    let along = [Point::new(4.65, 2.0), Point::new(4.65, 8.0)];
    let req = PlanRequest::new(&w, Pose2::new(4.65, 2.0, 0.0), Pose2::new(4.65, 8.0, 0.0));
    let p = Path::from_points(&along, 0.0, 1.0).unwrap();
    assert_eq!(check_path(&req, &p, &check), vec![]);
    // Toward the wall, ending with the front 0.1 m into it.
    let req = PlanRequest::new(&w, Pose2::new(2.0, 5.0, 0.0), Pose2::new(4.6, 5.0, 0.0));
    let p = Path::from_points(&[Point::new(2.0, 5.0), Point::new(4.6, 5.0)], 0.0, 1.0).unwrap();
    let v = check_path(&req, &p, &check);
    assert!(
        matches!(v[..], [PathViolation::FootprintCollision { obstacle: None, .. }]),
        "{v:?}"
    );
    // Along the wall, a corner away from it: both segments fit, the turn at
    // the vertex swings the robot's front into the wall.
    let pts = [Point::new(4.65, 2.0), Point::new(4.65, 5.0), Point::new(3.0, 5.0)];
    let req = PlanRequest::new(&w, Pose2::new(4.65, 2.0, 0.0), Pose2::new(3.0, 5.0, 0.0));
    let p = Path::from_points(&pts, 0.0, 1.0).unwrap();
    let v = check_path(&req, &p, &check);
    assert!(
        matches!(v[..], [PathViolation::FootprintCollision { obstacle: None, at, .. }] if (at.x - 4.65).abs() < 1e-12 && (at.y - 5.0).abs() < 1e-12),
        "{v:?}"
    );
}
