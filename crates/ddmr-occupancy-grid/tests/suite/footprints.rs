//! Property tests of footprint pose checks against brute force over every
//! occupied cell (static map) and independent separating-axis geometry
//! (moving obstacles).

use crate::strategies;

use ddmr_occupancy_grid::{
    Footprint, FootprintCheck, MovingObstacle, ObstacleShape, OccupancyGrid, Point, Pose2, TOUCH_TOLERANCE, World,
};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use strategies::{at, fraction_pair, small_grid};

/// A footprint sized in cells of `res`: a disc, a rectangle, a rectangle
/// about its rear axle, or a random convex polygon (the hull of points on a
/// circle), 0.3 to 8 cells across.
#[derive(Debug, Clone)]
enum Spec {
    Disc(f64),
    Rect(f64, f64),
    RearAxle(f64, f64, f64),
    Regular(usize, f64, f64),
}

impl Spec {
    fn build(&self, res: f64) -> Footprint {
        match *self {
            Spec::Disc(r) => Footprint::disc(r * res),
            Spec::Rect(l, w) => Footprint::rectangle(l * res, w * res),
            Spec::RearAxle(l, w, back) => {
                let (l, w, back) = (l * res, w * res, back * res);
                Footprint::polygon(&[
                    Point::new(-back, -w / 2.0),
                    Point::new(l - back, -w / 2.0),
                    Point::new(l - back, w / 2.0),
                    Point::new(-back, w / 2.0),
                ])
            }
            Spec::Regular(n, r, phase) => Footprint::polygon(
                &(0..n)
                    .map(|i| {
                        let a = phase + core::f64::consts::TAU * i as f64 / n as f64;
                        Point::new(r * res * libm::cos(a) + 0.3 * r * res, r * res * libm::sin(a))
                    })
                    .collect::<Vec<_>>(),
            ),
        }
        .expect("valid footprint")
    }
}

fn spec() -> impl Strategy<Value = Spec> {
    prop_oneof![
        (0.0f64..4.0).prop_map(Spec::Disc),
        (0.3f64..8.0, 0.3f64..8.0).prop_map(|(l, w)| Spec::Rect(l, w)),
        (0.5f64..8.0, 0.3f64..5.0, 0.0f64..1.0).prop_map(|(l, w, b)| Spec::RearAxle(l, w, b * l)),
        (3usize..9, 0.3f64..4.0, 0.0f64..6.3).prop_map(|(n, r, p)| Spec::Regular(n, r, p)),
    ]
}

/// Brute force over every occupied cell: the footprint at the centre of the
/// pose's cell collides when an occupied centre lies within the
/// circumscribed radius (touching counts) and inside every edge grown by
/// `TOUCH_TOLERANCE` times that radius. `None` outside the map.
fn brute_free(grid: &OccupancyGrid, fp: &Footprint, pose: Pose2) -> Option<bool> {
    let (ix, iy) = grid.world_to_cell(pose.position())?;
    let res = grid.resolution();
    let r = fp.circumscribed_radius();
    let tol = TOUCH_TOLERANCE * r;
    let (s, c) = libm::sincos(pose.theta);
    // Edge normals and offsets from the public vertices, rotated to the world.
    let edges: Vec<(f64, f64, f64)> = fp.vertices().map_or_else(Vec::new, |v| {
        (0..v.len())
            .map(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                let len = (b - a).norm();
                let (nx, ny) = ((b.y - a.y) / len, -(b.x - a.x) / len);
                (c * nx - s * ny, s * nx + c * ny, nx * a.x + ny * a.y)
            })
            .collect()
    });
    for jy in 0..grid.height() {
        for jx in 0..grid.width() {
            if !grid.is_occupied_cell(jx, jy) {
                continue;
            }
            let (di, dj) = (jx as f64 - ix as f64, jy as f64 - iy as f64);
            let d = (di * di + dj * dj).sqrt() * res;
            if d > r + r * TOUCH_TOLERANCE {
                continue;
            }
            let (qx, qy) = (di * res, dj * res);
            if edges.iter().all(|&(nx, ny, off)| nx * qx + ny * qy <= off + tol) {
                return Some(false);
            }
        }
    }
    Some(true)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The distance-field fast paths and the exact test agree with the
    /// brute force, on random small grids and random poses.
    #[test]
    fn static_pose_checks_match_brute_force(
        grid in small_grid(), spec in spec(), uv in fraction_pair(-0.1, 1.1), theta in -4.0f64..4.0,
    ) {
        let fp = spec.build(grid.resolution());
        let world = World::from_footprint(grid.clone(), fp.clone());
        let pose = Pose2::new(at(&grid, uv).x, at(&grid, uv).y, theta);
        let want = brute_free(&grid, &fp, pose);
        let check = world.check_pose_static(pose);
        match want {
            None => prop_assert_eq!(check, FootprintCheck::OutsideMap),
            Some(free) => {
                prop_assert_eq!(check.is_free(), free, "{:?}", check);
                prop_assert_eq!(world.is_pose_free_static_exact(pose), free);
            }
        }
        prop_assert_eq!(world.is_pose_free_static(pose), want == Some(true));
    }

    /// `World::from_footprint` builds the world the two-step pattern
    /// `World::new(grid, r)?.with_footprint(fp)` builds, whatever `r`: the
    /// radius is the circumscribed one and the inflated grid is the
    /// distance field thresholded by it.
    #[test]
    fn from_footprint_is_new_then_with_footprint(
        grid in small_grid(), spec in spec(), radius in 0.0f64..2.0,
    ) {
        let fp = spec.build(grid.resolution());
        let direct = World::from_footprint(grid.clone(), fp.clone());
        let two_step = World::new(grid.clone(), radius).unwrap().with_footprint(fp.clone());
        prop_assert_eq!(direct.robot_radius(), fp.circumscribed_radius());
        prop_assert_eq!(direct.robot_radius(), two_step.robot_radius());
        prop_assert_eq!(direct.footprint(), &fp);
        prop_assert_eq!(direct.inflated_grid(), &grid.distance_field().threshold(fp.circumscribed_radius()));
        prop_assert_eq!(direct.inflated_grid(), two_step.inflated_grid());
        prop_assert!(direct.obstacles().is_empty() && !direct.has_costmap());
        let disc = World::from_footprint(grid.clone(), Footprint::disc(radius).unwrap());
        let new = World::new(grid, radius).unwrap();
        prop_assert_eq!(disc.robot_radius(), radius);
        prop_assert_eq!(disc.footprint(), new.footprint());
        prop_assert_eq!(disc.inflated_grid(), new.inflated_grid());
    }

    /// Against a moving obstacle, the footprint check equals a
    /// separating-axis test (or a point-to-polygon distance for a disc
    /// obstacle), away from touching.
    #[test]
    fn moving_obstacle_checks_match_separating_axes(
        spec in spec(), kind in 0usize..3, size in 0.1f64..1.5, angle in -4.0f64..4.0,
        ox in -2.0f64..2.0, oy in -2.0f64..2.0, theta in -4.0f64..4.0, t in 0.0f64..3.0,
    ) {
        let fp = spec.build(0.2);
        let shape = match kind {
            0 => ObstacleShape::disc(size),
            1 => ObstacleShape::rectangle(size, 0.6 * size),
            _ => ObstacleShape::regular_polygon(5, size),
        }.unwrap();
        let o = MovingObstacle::new(shape.clone(), Point::new(ox, oy), Point::new(ox + 3.0, oy - 1.0), 0.5)
            .unwrap()
            .with_orientation(angle)
            .unwrap();
        let robot = Pose2::new(0.0, 0.0, theta);
        let c = o.position_at(t);
        let outline = fp.outline_at(robot.position(), theta, 0);
        let separation = if kind == 0 {
            polygon_point_distance(&outline, fp.is_disc(), fp.circumscribed_radius(), c) - size
        } else {
            sat_separation(&outline, fp.is_disc(), fp.circumscribed_radius(), &shape.outline(0).iter().map(|v| {
                let (s, k) = libm::sincos(angle);
                Point::new(c.x + k * v.x - s * v.y, c.y + s * v.x + k * v.y)
            }).collect::<Vec<_>>())
        };
        prop_assume!(separation.abs() > 1e-6);
        prop_assert_eq!(o.collides_with_footprint(&fp, robot, t), separation < 0.0, "separation {}", separation);
    }
}

/// Signed distance from `q` to a convex polygon (negative inside), or to a
/// disc of `radius` about the origin when `disc`.
fn polygon_point_distance(poly: &[Point], disc: bool, radius: f64, q: Point) -> f64 {
    if disc {
        return q.coords.norm() - radius;
    }
    let n = poly.len();
    let mut inside = f64::NEG_INFINITY;
    let mut outside = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let e = b - a;
        let u = ((q - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
        outside = outside.min((q - (a + e * u)).norm());
        let normal = nalgebra::Vector2::new(e.y, -e.x) / e.norm();
        inside = inside.max((q - a).dot(&normal));
    }
    if inside <= 0.0 { inside } else { outside }
}

/// The largest separation of two convex polygons along the edge normals of
/// both (negative when they overlap); a disc robot uses the obstacle's
/// distance to its centre less the radius.
fn sat_separation(robot: &[Point], disc: bool, radius: f64, obstacle: &[Point]) -> f64 {
    if disc {
        return polygon_point_distance(obstacle, false, 0.0, Point::origin()) - radius;
    }
    let mut best = f64::NEG_INFINITY;
    for (a, b) in [(robot, obstacle), (obstacle, robot)] {
        for i in 0..a.len() {
            let (p, q) = (a[i], a[(i + 1) % a.len()]);
            let e = q - p;
            let normal = nalgebra::Vector2::new(e.y, -e.x) / e.norm();
            let gap = b.iter().map(|v| (v - p).dot(&normal)).fold(f64::INFINITY, f64::min);
            best = best.max(gap);
        }
    }
    // Positive SAT gaps along edge normals bound the distance from below;
    // only the sign is used.
    best
}

/// Seeded coverage check: on cluttered maps, random rectangle poses reach
/// every branch of the check, and each agrees with the brute force.
#[test]
fn every_branch_of_the_check_is_reached_and_agrees() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut seen = std::collections::HashMap::new();
    for map in 0..20 {
        let res = [0.05, 0.1, 0.25][map % 3];
        let grid = OccupancyGrid::from_fn(40, 30, res, Point::new(-1.0, 2.0), |_, _| rng.random_bool(0.006)).unwrap();
        let fp = Footprint::rectangle(14.0 * res, 6.0 * res).unwrap();
        let world = World::from_footprint(grid.clone(), fp.clone());
        for _ in 0..400 {
            let p = Point::new(
                -1.0 + rng.random_range(0.0..40.0) * res,
                2.0 + rng.random_range(0.0..30.0) * res,
            );
            let pose = Pose2::new(p.x, p.y, rng.random_range(-3.2..3.2));
            let check = world.check_pose_static(pose);
            assert_eq!(
                Some(check.is_free()),
                brute_free(&grid, &fp, pose),
                "{pose:?} {check:?}"
            );
            *seen.entry(check).or_insert(0usize) += 1;
        }
    }
    for branch in [
        FootprintCheck::FreeByClearance,
        FootprintCheck::CollidesByClearance,
        FootprintCheck::FreeExact,
        FootprintCheck::CollidesExact,
    ] {
        assert!(seen.get(&branch).copied().unwrap_or(0) >= 100, "{branch:?}: {seen:?}");
    }
}

/// A 0.8 m x 0.3 m rectangle in a corridor 0.5 m wide (cells of 0.05 m):
/// its circumscribed disc (radius 0.427 m) does not fit, the rectangle along
/// the corridor does. The default rule validates start and goal with the
/// disc; the exact rule with the footprint, at the start's heading and at
/// some heading at the goal.
#[test]
fn the_exact_rule_lets_a_rectangle_start_where_only_it_fits() {
    use ddmr_occupancy_grid::{FootprintRule, PlanError, PlanRequest};
    let mut grid = OccupancyGrid::new(120, 40, 0.05, Point::origin()).unwrap();
    grid.fill_rect(Point::new(0.0, 0.0), Point::new(6.0, 0.75), true)
        .unwrap();
    grid.fill_rect(Point::new(0.0, 1.25), Point::new(6.0, 2.0), true)
        .unwrap();
    let rect = Footprint::rectangle(0.8, 0.3).unwrap();
    let exact = World::from_footprint(grid.clone(), rect.clone()).with_footprint_rule(FootprintRule::CellSquares);
    let centres = World::from_footprint(grid, rect);
    let along = Pose2::new(1.5, 1.0, 0.0);
    let across = Pose2::new(1.5, 1.0, std::f64::consts::FRAC_PI_2);
    let goal_across = Pose2::new(4.5, 1.0, std::f64::consts::FRAC_PI_2);
    assert!(exact.is_pose_free_static(along) && !exact.is_pose_free_static(across));
    assert!(!centres.is_free_static(along.position()));
    assert!(matches!(
        PlanRequest::new(&centres, along, goal_across).validate(),
        Err(PlanError::StartInCollision { .. })
    ));
    // The goal's own heading does not fit, heading 0 does.
    PlanRequest::new(&exact, along, goal_across).validate().unwrap();
    assert!(matches!(
        PlanRequest::new(&exact, across, goal_across).validate(),
        Err(PlanError::StartInCollision { .. })
    ));
    // With a heading tolerance of 10 degrees about the goal's heading, it does not.
    assert!(matches!(
        PlanRequest::new(&exact, along, goal_across)
            .with_goal_heading_tolerance(Some(10f64.to_radians()))
            .validate(),
        Err(PlanError::GoalInCollision { .. })
    ));
}
