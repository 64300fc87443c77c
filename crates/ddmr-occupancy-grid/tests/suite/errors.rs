//! Every error variant is produced by some input, and its message names the
//! bad value so a user can act on it.

use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{
    GridError, MapError, MovingObstacle, ObstacleShape, OccupancyGrid, PgmImage, PlanError, PlanRequest, Planner,
    Point, Pose2, RosMapOptions, RosMapYaml, StraightLine, World,
};

fn says(e: &impl std::fmt::Display, parts: &[&str]) {
    let m = e.to_string();
    for p in parts {
        assert!(m.contains(p), "message {m:?} does not mention {p:?}");
    }
}

#[test]
fn every_grid_error() {
    let o = Point::origin();
    let e = OccupancyGrid::new(4, 4, f64::NAN, o).unwrap_err();
    assert!(matches!(
        e,
        GridError::Param(ParamError {
            name: "resolution",
            expected: Expected::Finite,
            ..
        })
    ));
    says(&e, &["resolution", "NaN"]);
    let e = OccupancyGrid::new(4, 4, -0.5, o).unwrap_err();
    assert!(matches!(
        e,
        GridError::Param(ParamError {
            name: "resolution",
            expected: Expected::Positive,
            ..
        })
    ));
    says(&e, &["resolution", "-0.5"]);
    let e = World::new(OccupancyGrid::new(4, 4, 1.0, o).unwrap(), -0.2).unwrap_err();
    assert!(matches!(
        e,
        GridError::Param(ParamError {
            name: "robot_radius",
            expected: Expected::NonNegative,
            ..
        })
    ));
    says(&e, &["robot_radius", "-0.2"]);
    let e = OccupancyGrid::new(0, 4, 1.0, o).unwrap_err();
    assert_eq!(e, GridError::EmptyGrid { width: 0, height: 4 });
    says(&e, &["0 x 4"]);
    let e = OccupancyGrid::new(100_000, 100_000, 1.0, o).unwrap_err();
    assert!(matches!(
        e,
        GridError::TooLarge {
            width: 100_000,
            height: 100_000,
            ..
        }
    ));
    says(&e, &["100000 x 100000"]);
    let e = OccupancyGrid::new(4, 4, 1.0, o)
        .unwrap()
        .set_cell(4, 1, true)
        .unwrap_err();
    assert!(matches!(e, GridError::CellOutOfRange { ix: 4, iy: 1, .. }));
    says(&e, &["(4, 1)", "4 x 4"]);
    let e = OccupancyGrid::from_cells(2, 3, 1.0, o, &[false; 5]).unwrap_err();
    assert_eq!(e, GridError::SizeMismatch { expected: 6, got: 5 });
    says(&e, &["6", "5"]);
    let e = ObstacleShape::convex_polygon(&[o, Point::new(1.0, 0.0)]).unwrap_err();
    assert!(matches!(e, GridError::InvalidShape { .. }));
    says(&e, &["three"]);
    let e = MovingObstacle::new(ObstacleShape::disc(1.0).unwrap(), o, Point::new(1.0, 1.0), -3.0).unwrap_err();
    says(&e, &["speed", "-3"]);
}

#[test]
fn every_plan_error() {
    let mut g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    g.fill_rect(Point::new(4.0, 0.0), Point::new(5.0, 10.0), true).unwrap(); // a wall x in [4, 6)
    let world = World::new(g, 0.4)
        .unwrap()
        .with_obstacle(MovingObstacle::fixed(ObstacleShape::disc(0.5).unwrap(), Point::new(2.0, 8.0)).unwrap());
    let req =
        |s: (f64, f64), g: (f64, f64)| PlanRequest::new(&world, Pose2::new(s.0, s.1, 0.0), Pose2::new(g.0, g.1, 0.0));
    let e = req((-1.0, 1.0), (1.0, 1.0)).validate().unwrap_err();
    assert!(matches!(e, PlanError::StartOutsideMap { .. }));
    says(&e, &["start (-1, 1)", "[0, 10]"]);
    let e = req((1.0, 1.0), (1.0, 12.5)).validate().unwrap_err();
    assert!(matches!(e, PlanError::GoalOutsideMap { .. }));
    says(&e, &["goal (1, 12.5)"]);
    let e = req((2.0, 8.2), (1.0, 1.0)).validate().unwrap_err();
    assert!(matches!(e, PlanError::StartInCollision { .. }));
    says(&e, &["start (2, 8.2)", "robot radius 0.4"]);
    let e = req((1.0, 1.0), (4.5, 1.5)).validate().unwrap_err();
    assert!(matches!(e, PlanError::GoalInCollision { .. }));
    says(&e, &["goal (4.5, 1.5)"]);
    let e = req((1.0, 1.0), (2.0, 2.0))
        .with_nominal_speed(-1.0)
        .validate()
        .unwrap_err();
    assert!(matches!(
        e,
        PlanError::Param(ParamError {
            name: "nominal_speed",
            ..
        })
    ));
    says(&e, &["nominal_speed", "-1"]);
    let e = req((1.0, 1.0), (2.0, 2.0))
        .with_goal_tolerance(f64::INFINITY)
        .validate()
        .unwrap_err();
    assert!(matches!(
        e,
        PlanError::Param(ParamError {
            name: "goal_tolerance",
            expected: Expected::Finite,
            ..
        })
    ));
    says(&e, &["goal_tolerance", "inf"]);
    let e = StraightLine::new(0.1)
        .unwrap()
        .plan(&req((1.0, 1.0), (8.0, 1.0)))
        .unwrap_err();
    assert!(matches!(e, PlanError::NoPathFound { ref stats, .. } if stats.iterations == 1));
    says(&e, &["no path found", "blocked", "after 1 iterations"]);
}

#[test]
fn every_map_error() {
    let e = OccupancyGrid::load_ros_map("/no/such/map.yaml", RosMapOptions::default()).unwrap_err();
    assert!(matches!(e, MapError::Io { .. }));
    says(&e, &["/no/such/map.yaml"]);
    let e = PgmImage::parse(b"P6\n1 1\n255\n\0").unwrap_err();
    assert!(matches!(e, MapError::Pgm { offset: 0, .. }));
    says(&e, &["byte 0", "P5"]);
    let e = PgmImage::parse(b"P5\n2 x\n255\n").unwrap_err();
    assert!(matches!(e, MapError::Pgm { offset: 5, .. }), "{e}");
    says(&e, &["height"]);
    let e = PgmImage::parse(b"P2\n2 1\n10\n3 11\n").unwrap_err();
    assert!(matches!(e, MapError::Pgm { offset: 12, .. }), "{e}");
    says(&e, &["11", "10"]);
    let e = PgmImage::parse(b"P5\n3 2\n255\n\x01\x02").unwrap_err();
    assert_eq!(
        e,
        MapError::PgmTruncated {
            width: 3,
            height: 2,
            expected: 6,
            found: 2
        }
    );
    says(&e, &["3 x 2", "6", "2"]);
    let e = PgmImage::parse(b"P2\n3 2\n255\n1 2 3").unwrap_err();
    assert!(matches!(
        e,
        MapError::PgmTruncated {
            expected: 6,
            found: 3,
            ..
        }
    ));
    let e = PgmImage::parse(b"P5\n1000000 1000000\n255\n").unwrap_err();
    assert!(matches!(
        e,
        MapError::PgmTooLarge {
            width: 1_000_000,
            height: 1_000_000,
            ..
        }
    ));
    says(&e, &["1000000 x 1000000"]);
    let e = RosMapYaml::parse("image: m.pgm\nresolution 0.05\n").unwrap_err();
    assert!(matches!(e, MapError::Yaml { line: 2, .. }));
    says(&e, &["line 2", "resolution 0.05"]);
    let e = RosMapYaml::parse("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.7\n").unwrap_err();
    assert!(matches!(e, MapError::Metadata { .. }));
    says(&e, &["0.7", "0.65"]);
    let e = RosMapYaml::parse("resolution: 0.05\norigin: [0, 0, 0]\n").unwrap_err();
    assert_eq!(e, MapError::MissingKey { key: "image" });
    says(&e, &["image"]);
    let e = OccupancyGrid::from_text("..\n.?\n", 1.0, Point::origin()).unwrap_err();
    assert!(matches!(e, MapError::Text { line: 2, column: 2, .. }));
    says(&e, &["line 2, column 2", "'?'"]);
    let e = OccupancyGrid::from_text("..\n..\n", 0.0, Point::origin()).unwrap_err();
    assert!(matches!(
        e,
        MapError::Grid(GridError::Param(ParamError {
            expected: Expected::Positive,
            ..
        }))
    ));
    says(&e, &["resolution"]);
}
