//! Extreme inputs to shapes, inflation, motions and requests: each one gets
//! a typed error or a correct answer, never a panic, an abort or a wrong
//! answer.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{
    GridError, LinearMotion, MotionPolicy, MovingObstacle, ObstacleShape, OccupancyGrid, PlanError, PlanRequest, Point,
    Pose2, World,
};
use proptest::prelude::*;

// ---- (2) convex polygons that panicked inside parry2d ----

#[test]
fn identical_points_are_an_invalid_shape() {
    for n in 3..6 {
        let pts = vec![Point::new(1.0, 2.0); n];
        assert!(matches!(
            ObstacleShape::convex_polygon(&pts),
            Err(GridError::InvalidShape { .. })
        ));
    }
}

#[test]
fn tiny_triangle_is_an_invalid_shape() {
    let pts = [Point::new(0.0, 0.0), Point::new(1e-200, 0.0), Point::new(0.0, 1e-200)];
    assert!(matches!(
        ObstacleShape::convex_polygon(&pts),
        Err(GridError::InvalidShape { .. })
    ));
}

/// Coordinates of every scale, with duplicates and collinear points mixed in.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0f64..10.0,
        Just(0.0),
        Just(1.0),
        (-1.0f64..1.0, -320i32..300).prop_map(|(m, e)| m * 10f64.powi(e)),
        Just(1e-200),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
    ]
}

fn point_set() -> impl Strategy<Value = Vec<Point>> {
    let p = (coordinate(), coordinate()).prop_map(|(x, y)| Point::new(x, y));
    (proptest::collection::vec(p, 0..8), 0usize..4, -3.0f64..3.0).prop_map(|(mut pts, dups, k)| {
        // Duplicates of the first point, and a point collinear with the first two.
        if let Some(&a) = pts.first() {
            pts.extend(std::iter::repeat_n(a, dups));
            if let Some(&b) = pts.get(1) {
                pts.push(a + (b - a) * k);
            }
        }
        pts
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Any point set gives a usable shape or `InvalidShape` / `Param`, never a panic.
    #[test]
    fn convex_polygon_never_panics(pts in point_set(), q in (coordinate(), coordinate())) {
        match ObstacleShape::convex_polygon(&pts) {
            Ok(s) => {
                let outline = s.outline(8);
                prop_assert!(outline.len() >= 3);
                let r = s.bounding_radius();
                prop_assert!(r.is_finite() && r > 0.0, "bounding radius {r}");
                for v in &outline {
                    prop_assert!(v.x.is_finite() && v.y.is_finite());
                    prop_assert!(v.coords.norm() <= r * (1.0 + 1e-12));
                }
                // The vertex mean is inside, and distances are finite and non-negative.
                let n = outline.len() as f64;
                let c = outline.iter().fold(Point::origin(), |acc, v| acc + v.coords / n);
                prop_assert!(s.contains_point(Point::origin(), 0.0, c));
                let d = s.distance_to_point(Point::origin(), 0.0, Point::new(q.0, q.1));
                prop_assert!(!d.is_nan() && d >= 0.0, "distance {d}");
            }
            Err(GridError::InvalidShape { .. } | GridError::Param(_)) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

// ---- (7) regular polygons that aborted on allocation ----

#[test]
fn huge_side_counts_are_a_typed_error() {
    for sides in [1usize << 34, usize::MAX] {
        let e = ObstacleShape::regular_polygon(sides, 1.0).unwrap_err();
        assert!(
            matches!(
                e,
                GridError::Param(ParamError {
                    name: "sides",
                    expected: Expected::AtMost { .. },
                    ..
                })
            ),
            "{e}"
        );
        let m = e.to_string();
        assert!(m.contains("sides") && m.contains("disc"), "{m}");
    }
}

// ---- (12a) touching the static map is a collision ----

#[test]
fn a_cell_exactly_one_radius_away_is_inflated() {
    // 0.3 m radius on 0.05 m cells: the cell six cells away touches.
    let mut g = OccupancyGrid::new(20, 20, 0.05, Point::origin()).unwrap();
    g.set_cell(5, 5, true).unwrap();
    let w = World::new(g.clone(), 0.3).unwrap();
    for (ix, iy) in [(11, 5), (5, 11), (0, 5), (5, 0)] {
        let c = g.cell_center(ix, iy).unwrap();
        assert!(!w.is_free_static(c), "cell ({ix}, {iy}) touches the obstacle");
        assert!(!w.is_free_at(c, 0.0));
    }
    // One cell further is free; (9, 9) is sqrt(32) cells = 0.283 m away, inside.
    assert!(w.is_free_static(g.cell_center(12, 5).unwrap()));
    assert!(!w.is_free_static(g.cell_center(9, 9).unwrap()));
    assert!(g.inflate(0.3).unwrap().is_occupied_cell(11, 5));
    // 3-4-5: a 0.5 m radius on 0.1 m cells touches the cell at (+3, +4).
    let mut g = OccupancyGrid::new(12, 12, 0.1, Point::origin()).unwrap();
    g.set_cell(1, 1, true).unwrap();
    assert!(g.inflate(0.5).unwrap().is_occupied_cell(4, 5));
    assert!(!g.inflate(0.5).unwrap().is_occupied_cell(5, 5));
}

// ---- (12b) moving obstacles never get NaN positions ----

#[test]
fn huge_speeds_and_infinite_times_never_give_nan_positions() {
    let shape = ObstacleShape::disc(0.5).unwrap();
    for policy in [MotionPolicy::StopAtTarget, MotionPolicy::PingPong, MotionPolicy::Loop] {
        for speed in [1e308, f64::MAX, 1.0, 0.0] {
            let m = LinearMotion::new(Point::new(1.0, 1.0), Point::new(4.0, 1.0), speed);
            let Ok(m) = m else { continue };
            let m = m.with_policy(policy);
            for t in [0.0, 1.0, 1e10, 1e300, f64::MAX, f64::INFINITY] {
                let p = m.position_at(t);
                assert!(
                    p.x.is_finite() && p.y.is_finite(),
                    "{policy:?} at {speed} m/s, t = {t}: {p}"
                );
                assert!((1.0..=4.0).contains(&p.x) && p.y == 1.0, "{policy:?} {speed} {t}: {p}");
                let v = m.velocity_at(t);
                assert!(v.x.is_finite() && v.y.is_finite());
            }
        }
    }
    // The obstacle stays visible to the world: at t = inf (or NaN) a
    // ping-pong obstacle may be anywhere on its track, so its track is blocked.
    let g = OccupancyGrid::new(60, 30, 0.1, Point::origin()).unwrap();
    for speed in [1e308, 1.0] {
        let o = MovingObstacle::new(shape.clone(), Point::new(1.0, 1.0), Point::new(4.0, 1.0), speed)
            .unwrap()
            .with_policy(MotionPolicy::PingPong);
        let w = World::new(g.clone(), 0.1).unwrap().with_obstacle(o.clone());
        for t in [f64::INFINITY, f64::NAN] {
            assert!(!w.is_free_at(Point::new(2.5, 1.0), t), "speed {speed}, t = {t}");
        }
        assert!(o.distance_at(Point::new(2.5, 1.0), f64::INFINITY) == 0.0);
        assert!(w.is_free_at(Point::new(2.5, 2.0), f64::INFINITY));
    }
    // Huge finite times and speeds have a defined phase (reduced modulo
    // the lap time): 1e308 m/s over a 3 m track is 3e-308 s per lap.
    let m = LinearMotion::new(Point::new(0.0, 0.0), Point::new(3.0, 0.0), 1e308)
        .unwrap()
        .with_policy(MotionPolicy::Loop);
    let lap = 3.0 / 1e308;
    assert!(m.position_at(0.5 * lap).x > 0.0 && m.position_at(0.5 * lap).x < 3.0);
    // A speed whose lap time underflows is refused.
    assert!(LinearMotion::new(Point::new(0.0, 0.0), Point::new(1e-20, 0.0), f64::MAX).is_err());
    // Stopping motions end at their target.
    let o = MovingObstacle::new(shape, Point::new(1.0, 1.0), Point::new(4.0, 1.0), 1e308).unwrap();
    assert_eq!(o.position_at(f64::INFINITY), Point::new(4.0, 1.0));
    assert_eq!(o.position_at(1.0), Point::new(4.0, 1.0));
}

// ---- (12c) nominal speeds whose arrival times overflow ----

#[test]
fn a_nominal_speed_that_overflows_arrival_times_is_rejected() {
    let g = OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap();
    let w = World::new(g, 0.1).unwrap();
    let req = PlanRequest::new(&w, Pose2::new(1.0, 1.0, 0.0), Pose2::new(9.0, 9.0, 0.0));
    assert_eq!(req.validate(), Ok(()));
    for speed in [5e-324, 1e-310] {
        let e = req.clone().with_nominal_speed(speed).validate().unwrap_err();
        assert!(
            matches!(
                e,
                PlanError::Param(ParamError {
                    name: "nominal_speed",
                    expected: Expected::AtLeast { .. },
                    ..
                })
            ),
            "{e}"
        );
    }
    assert_eq!(req.clone().with_nominal_speed(1e-6).validate(), Ok(()));
}

// ---- outlines and extents of discs and rectangles ----

#[test]
fn disc_outlines_are_capped_and_stay_on_the_circle() {
    use ddmr_occupancy_grid::{Footprint, MAX_POLYGON_SIDES};
    let shape = ObstacleShape::disc(2.0).unwrap().outline(usize::MAX);
    let robot = Footprint::disc(2.0).unwrap().outline(1 << 40);
    for outline in [shape, robot] {
        assert_eq!(outline.len(), MAX_POLYGON_SIDES);
        for p in &outline {
            assert!((p.coords.norm() - 2.0).abs() < 1e-12, "{p:?}");
        }
    }
    assert_eq!(ObstacleShape::disc(1.0).unwrap().outline(0).len(), 3);
}

#[test]
fn disc_and_rectangle_extents_are_capped_with_a_named_error() {
    use ddmr_occupancy_grid::MAX_POLYGON_EXTENT;
    let named = |r: Result<ObstacleShape, GridError>, name: &str| match r {
        Err(GridError::Param(p)) => assert_eq!(p.name, name, "{p}"),
        other => panic!("expected a Param error naming {name}, got {other:?}"),
    };
    named(ObstacleShape::rectangle(2e154, 2e154), "width");
    named(ObstacleShape::rectangle(1.0, f64::MAX), "height");
    named(ObstacleShape::disc(f64::MAX), "radius");
    // At the cap the half-diagonal is finite and exact to rounding.
    let r = ObstacleShape::rectangle(MAX_POLYGON_EXTENT, MAX_POLYGON_EXTENT)
        .unwrap()
        .bounding_radius();
    let expected = 0.5 * MAX_POLYGON_EXTENT * std::f64::consts::SQRT_2;
    assert!(r.is_finite() && ((r - expected) / expected).abs() < 1e-15, "{r}");
    assert_eq!(
        ObstacleShape::disc(MAX_POLYGON_EXTENT).unwrap().bounding_radius(),
        MAX_POLYGON_EXTENT
    );
}

#[test]
fn an_overflowing_map_extent_names_the_resolution_or_the_origin() {
    match OccupancyGrid::new(10, 10, f64::MAX, Point::origin()) {
        Err(GridError::Param(p)) => {
            assert_eq!(p.name, "resolution", "{p}");
            assert_eq!(p.value, f64::MAX);
            assert!(!p.to_string().contains("pass a finite value"), "{p}");
        }
        other => panic!("expected the resolution named, got {other:?}"),
    }
    match OccupancyGrid::new(10, 10, 1e300, Point::new(0.0, f64::MAX)) {
        Err(GridError::Param(p)) => assert_eq!(p.name, "origin y", "{p}"),
        other => panic!("expected the origin named, got {other:?}"),
    }
    assert!(OccupancyGrid::new(10, 10, 1e300, Point::origin()).is_ok());
}

/// A huge disc footprint turning in place: one pose check, not 3e10
/// sampled headings; the answer is the pose check's.
#[test]
fn a_huge_disc_turns_with_one_check() {
    use ddmr_occupancy_grid::Footprint;
    let grid = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    let world = World::new(grid.clone(), 0.0)
        .unwrap()
        .with_footprint(Footprint::disc(1e8).unwrap());
    let p = Point::new(5.0, 5.0);
    let t = std::time::Instant::now();
    let free = world.turn_is_free_at(p, 0.0, std::f64::consts::PI, 0.0, 0.01);
    assert!(t.elapsed() < std::time::Duration::from_secs(5), "{:?}", t.elapsed());
    assert_eq!(free, world.is_pose_free_at(Pose2::new(5.0, 5.0, 0.0), 0.0));
    // A small disc on a map with an obstacle: the same answer as the pose check too.
    let mut blocked = grid;
    blocked.set_cell(5, 5, true).unwrap();
    let small = World::new(blocked, 0.3).unwrap();
    for q in [Point::new(5.5, 5.5), Point::new(2.0, 2.0)] {
        assert_eq!(
            small.turn_is_free_at(q, -1.0, 2.0, 0.0, 0.01),
            small.is_free_at(q, 0.0),
            "{q:?}"
        );
    }
    assert!(!small.turn_is_free_at(Point::new(2.0, 2.0), f64::NAN, 2.0, 0.0, 0.01));
}
