use super::*;
use crate::{MovingObstacle, ObstacleShape, Pose2, World};
use approx::assert_abs_diff_eq;
use ddmr_kinematics::validate::{Expected, ParamError};

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

#[test]
fn constructors_compute_the_radii() {
    let d = Footprint::disc(0.3).unwrap();
    assert!(d.is_disc() && d.contains_reference());
    assert_eq!((d.circumscribed_radius(), d.inscribed_radius()), (0.3, 0.3));
    assert_eq!(d.vertices(), None);
    assert_eq!(Footprint::default(), Footprint::disc(0.0).unwrap());

    let r = Footprint::rectangle(1.0, 0.4).unwrap();
    assert!(!r.is_disc());
    assert_abs_diff_eq!(r.inscribed_radius(), 0.2, epsilon = 1e-15);
    assert_abs_diff_eq!(r.circumscribed_radius(), libm::hypot(0.5f64, 0.2), epsilon = 1e-15);
    assert_eq!(
        r.vertices().unwrap(),
        [p(-0.5, -0.2), p(0.5, -0.2), p(0.5, 0.2), p(-0.5, 0.2)]
    );
    // Clockwise, with a repeated and a collinear vertex, from another start: the same polygon.
    let same = Footprint::polygon(&[
        p(0.5, 0.2),
        p(0.5, 0.0),
        p(0.5, -0.2),
        p(-0.5, -0.2),
        p(-0.5, -0.2),
        p(-0.5, 0.2),
    ])
    .unwrap();
    assert_eq!(same, r);
    assert_ne!(r, Footprint::rectangle(1.0, 0.5).unwrap());
    assert_ne!(Footprint::disc(0.5).unwrap(), r);

    // A robot whose rotation centre (the rear axle) is not its centre.
    let offset = Footprint::polygon(&[p(-0.1, -0.2), p(0.7, -0.2), p(0.7, 0.2), p(-0.1, 0.2)]).unwrap();
    assert_abs_diff_eq!(offset.inscribed_radius(), 0.1, epsilon = 1e-15);
    assert_abs_diff_eq!(offset.circumscribed_radius(), libm::hypot(0.7f64, 0.2), epsilon = 1e-15);
    // The reference point outside the outline: no inscribed disc.
    let ahead = Footprint::polygon(&[p(0.2, -0.2), p(0.6, -0.2), p(0.6, 0.2), p(0.2, 0.2)]).unwrap();
    assert!(!ahead.contains_reference());
    assert_eq!(ahead.inscribed_radius(), 0.0);
}

#[test]
fn bad_footprints_are_rejected() {
    let invalid = |r: Result<Footprint, GridError>| assert!(matches!(r, Err(GridError::InvalidShape { .. })), "{r:?}");
    invalid(Footprint::polygon(&[p(0.0, 0.0), p(1.0, 0.0)]));
    invalid(Footprint::polygon(&[p(0.0, 0.0), p(1.0, 1.0), p(2.0, 2.0)]));
    invalid(Footprint::polygon(&[p(0.0, 0.0); 4]));
    // An L shape (a reflex vertex) and a pentagram (left turns, winding twice).
    invalid(Footprint::polygon(&[
        p(0.0, 0.0),
        p(2.0, 0.0),
        p(2.0, 1.0),
        p(1.0, 1.0),
        p(1.0, 2.0),
        p(0.0, 2.0),
    ]));
    let star: Vec<Point> = (0..5)
        .map(|i| {
            let a = core::f64::consts::TAU * f64::from(i * 2 % 5) / 5.0;
            p(libm::cos(a), libm::sin(a))
        })
        .collect();
    invalid(Footprint::polygon(&star));
    invalid(Footprint::polygon(&vec![p(1.0, 0.0); MAX_FOOTPRINT_VERTICES + 1]));
    invalid(Footprint::polygon(&[p(0.0, 0.0), p(1e-120, 0.0), p(0.0, 1e-120)]));
    assert!(matches!(
        Footprint::polygon(&[p(0.0, 0.0), p(f64::NAN, 0.0), p(0.0, 1.0)]),
        Err(GridError::Param(ParamError {
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        Footprint::rectangle(0.0, 1.0),
        Err(GridError::Param(ParamError {
            name: "length",
            expected: Expected::Positive,
            ..
        }))
    ));
    assert!(matches!(
        Footprint::disc(-0.1),
        Err(GridError::Param(ParamError {
            expected: Expected::NonNegative,
            ..
        }))
    ));
}

#[test]
fn outlines_and_local_containment() {
    let r = Footprint::rectangle(1.0, 0.4).unwrap();
    assert!(r.contains_local(p(0.5, 0.2)) && r.contains_local(p(0.0, 0.0)));
    assert!(!r.contains_local(p(0.51, 0.0)) && !r.contains_local(p(0.0, -0.21)));
    let o = r.outline_at(p(1.0, 2.0), core::f64::consts::FRAC_PI_2, 8);
    assert_abs_diff_eq!(o[0].x, 1.2, epsilon = 1e-12); // (-0.5, -0.2) rotated by 90 degrees
    assert_abs_diff_eq!(o[0].y, 1.5, epsilon = 1e-12);
    assert_eq!(Footprint::disc(1.0).unwrap().outline(2).len(), 3);
    assert!(Footprint::disc(1.0).unwrap().contains_local(p(0.6, 0.8)));
}

/// A 4 m x 4 m map at 0.1 m with one occupied cell at (2.05, 2.05).
fn dot_world() -> World {
    let mut g = OccupancyGrid::new(40, 40, 0.1, Point::origin()).unwrap();
    g.set_cell(20, 20, true).unwrap();
    World::new(g, 0.0).unwrap()
}

#[test]
fn a_rectangle_is_checked_through_the_field_and_exactly_in_between() {
    let w = dot_world().with_footprint(Footprint::rectangle(1.0, 0.4).unwrap());
    assert_abs_diff_eq!(w.robot_radius(), libm::hypot(0.5f64, 0.2), epsilon = 1e-15);
    let at = |x: f64, y: f64, th: f64| w.check_pose_static(Pose2::new(x, y, th));
    // The obstacle centre is 0.4 m ahead of the pose's cell centre (1.65, 2.05).
    assert_eq!(at(1.65, 2.05, 0.0), FootprintCheck::CollidesExact);
    assert_eq!(at(1.65, 2.05, core::f64::consts::FRAC_PI_2), FootprintCheck::FreeExact);
    // Exactly at the front edge (0.5 m ahead): touching is a collision.
    assert_eq!(at(1.55, 2.05, 0.0), FootprintCheck::CollidesExact);
    assert_eq!(at(1.45, 2.05, 0.0), FootprintCheck::FreeByClearance);
    assert_eq!(at(2.05, 1.95, 1.0), FootprintCheck::CollidesByClearance);
    assert_eq!(at(-1.0, 2.0, 0.0), FootprintCheck::OutsideMap);
    assert!(!FootprintCheck::OutsideMap.is_free());
    // Everywhere, the exact test alone agrees with the check.
    for iy in 0..40 {
        for ix in 0..40 {
            for th in [0.0, 0.3, 1.2, -2.5] {
                let pose = Pose2::new(0.1 * f64::from(ix) + 0.05, 0.1 * f64::from(iy) + 0.05, th);
                assert_eq!(
                    w.is_pose_free_static(pose),
                    w.is_pose_free_static_exact(pose),
                    "{pose:?}"
                );
            }
        }
    }
    // The heading-free queries use the circumscribed disc.
    assert!(!w.is_free_at(Point::new(1.55, 2.05), 0.0));
    assert!(w.is_pose_free_at(Pose2::new(1.55, 2.55, 0.0), 0.0));
}

#[test]
fn a_disc_footprint_is_the_disc_robot() {
    let mut g = OccupancyGrid::new(30, 20, 0.1, Point::new(-1.0, -1.0)).unwrap();
    for (ix, iy) in [(3, 4), (10, 10), (11, 10), (25, 2), (0, 19)] {
        g.set_cell(ix, iy, true).unwrap();
    }
    for r in [0.0, 0.1, 0.25, 0.3, 0.45] {
        let disc = World::new(g.clone(), r).unwrap();
        let fp = World::new(g.clone(), 0.7)
            .unwrap()
            .with_footprint(Footprint::disc(r).unwrap());
        assert_eq!(fp.inflated_grid(), disc.inflated_grid());
        for iy in -2..22 {
            for ix in -2..32 {
                let q = Point::new(-1.0 + 0.1 * f64::from(ix) + 0.03, -1.0 + 0.1 * f64::from(iy) + 0.07);
                let pose = Pose2::new(q.x, q.y, 0.4);
                assert_eq!(fp.is_pose_free_static(pose), disc.is_free_static(q), "r = {r}, {q:?}");
                assert!(fp.check_pose_static(pose).by_clearance() || !fp.contains(q));
                assert_eq!(
                    fp.is_pose_free_static_exact(pose),
                    disc.is_free_static(q),
                    "r = {r}, {q:?}"
                );
            }
        }
        assert_eq!(
            disc.clone().with_robot_radius(r).unwrap().footprint(),
            &Footprint::disc(r).unwrap()
        );
    }
}

#[test]
fn moving_obstacles_are_checked_against_the_oriented_footprint() {
    let fp = Footprint::rectangle(1.0, 0.4).unwrap();
    // A 0.2 m disc 0.6 m ahead of the robot, moving away along +x at 1 m/s.
    let o = MovingObstacle::new(ObstacleShape::disc(0.2).unwrap(), p(0.6, 0.0), p(5.6, 0.0), 1.0).unwrap();
    let robot = |th: f64| Pose2::new(0.0, 0.0, th);
    assert!(o.collides_with_footprint(&fp, robot(0.0), 0.0)); // front edge at 0.5, disc from 0.4
    assert!(!o.collides_with_footprint(&fp, robot(core::f64::consts::FRAC_PI_2), 0.0));
    assert!(!o.collides_with_footprint(&fp, robot(0.0), 0.2)); // disc from 0.6
    // A disc footprint agrees with collides_with_disc.
    let disc = Footprint::disc(0.45).unwrap();
    for t in [0.0, 0.1, 0.2, 0.3] {
        assert_eq!(
            o.collides_with_footprint(&disc, robot(1.0), t),
            o.collides_with_disc(p(0.0, 0.0), 0.45, t)
        );
    }
    // A rotated rectangle obstacle whose corner pokes at the robot's side.
    let r = MovingObstacle::fixed(ObstacleShape::rectangle(0.4, 0.4).unwrap(), p(0.0, 0.45))
        .unwrap()
        .with_orientation(core::f64::consts::FRAC_PI_4)
        .unwrap();
    // The corner reaches down to y = 0.45 - 0.2 * sqrt(2) = 0.167 < 0.2.
    assert!(r.collides_with_footprint(&fp, robot(0.0), 0.0));
    assert!(!r.collides_with_footprint(&fp, Pose2::new(0.0, -0.05, 0.0), 0.0));
    // The same in a world, with the start checks.
    let moved = MovingObstacle::fixed(ObstacleShape::rectangle(0.4, 0.4).unwrap(), p(1.0, 1.45))
        .unwrap()
        .with_orientation(core::f64::consts::FRAC_PI_4)
        .unwrap();
    let world = dot_world().with_footprint(fp).with_obstacle(moved);
    assert!(!world.is_pose_free_at(Pose2::new(1.0, 1.0, 0.0), 0.0));
    assert!(world.is_pose_free_at(Pose2::new(1.0, 0.95, 0.0), 0.0));
    assert!(world.is_pose_free_static(Pose2::new(1.0, 1.0, 0.0)));
    assert!(matches!(
        world.check_start_pose(Pose2::new(1.0, 1.0, 0.0), 0.0),
        Err(crate::PlanError::StartInCollision { .. })
    ));
    assert!(world.check_start_pose(Pose2::new(1.0, 0.95, 0.0), 0.0).is_ok());
    // Heading-free, the circumscribed disc reaches the obstacle.
    assert!(world.check_start(Point::new(1.0, 0.95), 0.0).is_err());
}

#[test]
fn padding_grows_discs_and_moves_every_edge_out_by_the_padding() {
    use rand::{RngExt, SeedableRng};
    let disc = Footprint::disc(0.3).unwrap().padded(0.2).unwrap();
    assert_eq!(disc, Footprint::disc(0.5).unwrap());
    let rect = Footprint::rectangle(1.0, 0.4).unwrap();
    assert_eq!(rect.padded(0.0).unwrap(), rect);
    let grown = rect.padded(0.1).unwrap();
    for (v, w) in grown
        .vertices()
        .unwrap()
        .iter()
        .zip(Footprint::rectangle(1.2, 0.6).unwrap().vertices().unwrap())
    {
        assert_abs_diff_eq!(v.x, w.x, epsilon = 1e-15);
        assert_abs_diff_eq!(v.y, w.y, epsilon = 1e-15);
    }
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(rect.padded(bad), Err(GridError::Param(_))), "{bad}");
    }

    // Random convex polygons (points on an ellipse at sorted angles, the
    // reference point anywhere near it) and paddings.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for case in 0..500 {
        let n = rng.random_range(3..12);
        let mut angles: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..core::f64::consts::TAU)).collect();
        angles.sort_by(f64::total_cmp);
        let (ax, ay) = (rng.random_range(0.1..2.0), rng.random_range(0.1..2.0));
        let (cx, cy) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let vertices: Vec<Point> = angles
            .iter()
            .map(|&a| p(cx + ax * libm::cos(a), cy + ay * libm::sin(a)))
            .collect();
        let Ok(f) = Footprint::polygon(&vertices) else {
            continue; // nearly coincident angles: no area
        };
        let pad = rng.random_range(0.001..0.5);
        let g = f.padded(pad).unwrap();
        let (fv, gv) = (f.vertices().unwrap(), g.vertices().unwrap());
        // Every point within the padding of the footprint is inside.
        for v in fv {
            for k in 0..64 {
                let phi = core::f64::consts::TAU * f64::from(k) / 64.0;
                let q = p(
                    v.x + 0.999_999 * pad * libm::cos(phi),
                    v.y + 0.999_999 * pad * libm::sin(phi),
                );
                assert!(g.contains_local(q), "case {case}: {q:?} within {pad} of {v:?}");
            }
        }
        // Every grown edge lies exactly the padding beyond the footprint.
        assert_eq!(gv.len(), fv.len(), "case {case}");
        for (a, b) in gv.iter().zip(gv.iter().cycle().skip(1)) {
            let e = *b - *a;
            let (nx, ny) = (e.y / e.norm(), -e.x / e.norm());
            let reach = fv
                .iter()
                .map(|v| nx * (v.x - a.x) + ny * (v.y - a.y))
                .fold(f64::NEG_INFINITY, f64::max);
            assert_abs_diff_eq!(reach, -pad, epsilon = 1e-9);
        }
    }
}

#[test]
fn a_padded_world_grows_its_robot_and_keeps_its_cost_layer() {
    let mut grid = OccupancyGrid::new(40, 30, 0.1, p(0.0, 0.0)).unwrap();
    grid.set_cell(20, 15, true).unwrap();
    let disc = World::new(grid.clone(), 0.2).unwrap();
    let padded = disc.clone().with_padding(0.15).unwrap();
    assert_eq!(padded.robot_radius(), 0.2 + 0.15);
    assert_eq!(
        padded.inflated_grid(),
        disc.clone().with_robot_radius(0.35).unwrap().inflated_grid()
    );
    let rect = Footprint::rectangle(0.8, 0.4).unwrap();
    let layer = crate::Costmap::new(&grid, &crate::InflationConfig::new(0.1, 0.5, 3.0).unwrap());
    let world = World::new(grid, 0.2)
        .unwrap()
        .with_footprint(rect.clone())
        .with_costmap(layer.clone())
        .unwrap();
    let padded = world.clone().with_padding(0.15).unwrap();
    assert_eq!(padded.footprint(), &rect.padded(0.15).unwrap());
    assert_eq!(padded.costmap(), &layer);
    assert!(world.clone().with_padding(-0.1).is_err());
    assert!(world.with_padding(f64::NAN).is_err());
}

#[test]
fn huge_paddings_are_errors_or_finite_never_panics() {
    let rect = Footprint::rectangle(1.0, 0.4).unwrap();
    // Beyond the polygon extent limit, or overflowing to infinity.
    assert!(matches!(rect.padded(1e200), Err(GridError::InvalidShape { .. })));
    assert!(rect.padded(f64::MAX).is_err());
    let disc = Footprint::disc(0.3).unwrap().padded(f64::MAX).unwrap();
    assert_eq!(disc.circumscribed_radius(), f64::MAX);
    assert!(disc.padded(f64::MAX).is_err(), "the radius would overflow to infinity");
    let mut grid = OccupancyGrid::new(10, 10, 0.1, p(0.0, 0.0)).unwrap();
    grid.set_cell(5, 5, true).unwrap();
    let world = World::new(grid, 0.2).unwrap().with_padding(1e300).unwrap();
    assert!(
        !world.is_free_static(p(0.05, 0.05)),
        "every cell is within reach of the occupied one"
    );
    assert!(
        World::new(OccupancyGrid::new(4, 4, 0.1, p(0.0, 0.0)).unwrap(), 0.2)
            .unwrap()
            .with_footprint(rect)
            .with_padding(1e200)
            .is_err()
    );
}
