use super::*;
use crate::tracked::TrackedPath;
use ddmr_kinematics::validate::{Expected, ParamError};
use ddmr_occupancy_grid::{MovingObstacle, ObstacleShape, OccupancyGrid, Path, PlanRequest};

#[test]
fn predicted_collision_sees_an_obstacle_crossing_ahead() {
    // Path along y = 5 at 1 m/s from t = 0; a disc of radius 0.5 crossing
    // x = 6 downwards reaches y = 5 at t = 6.
    let path = TrackedPath::new(
        Path::from_points(&[Point::new(0.0, 5.0), Point::new(10.0, 5.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap();
    let o = MovingObstacle::new(
        ObstacleShape::disc(0.5).unwrap(),
        Point::new(6.0, 11.0),
        Point::new(6.0, -20.0),
        1.0,
    )
    .unwrap();
    let obstacles = [o];
    // Horizon too short to see it.
    assert_eq!(
        predicted_collision(&path, 0.0, 0.0, 0.2, &obstacles, 4.0, 0.05),
        Ok(None)
    );
    let at = predicted_collision(&path, 0.0, 0.0, 0.2, &obstacles, 8.0, 0.05)
        .unwrap()
        .unwrap();
    // First contact: the disc (centre y = 11 - t) within 0.7 of the robot
    // (x = t): at x = 5.45..5.5 the gap closes; the time is about 5.4 s.
    assert!((5.0..6.0).contains(&at), "{at}");
    // A robot 3 m behind schedule meets it later, so the earliest is kept.
    let late = predicted_collision(&path, 0.0, 3.0, 0.2, &obstacles, 8.0, 0.05).unwrap();
    assert!(late.is_some());
    // A robot that already passed x = 7 sees nothing.
    assert_eq!(
        predicted_collision(&path, 7.0, 7.0, 0.2, &obstacles, 8.0, 0.05),
        Ok(None)
    );
    // Bad arguments are errors, not hangs.
    for (spacing, horizon, name) in [
        (0.0, 8.0, "spacing"),
        (f64::NAN, 8.0, "spacing"),
        (1e-9, 8.0, "spacing"),
    ] {
        let r = predicted_collision(&path, 0.0, 0.0, 0.2, &obstacles, horizon, spacing);
        assert!(
            matches!(r, Err(NavError::Param(ParamError { name: n, .. })) if n == name),
            "{r:?}"
        );
    }
    assert!(matches!(
        predicted_collision(&path, 0.0, 0.0, 0.2, &obstacles, f64::INFINITY, 0.1),
        Err(NavError::Param(ParamError {
            name: "horizon",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        predicted_collision(&path, f64::NAN, 0.0, 0.2, &obstacles, 1.0, 0.1),
        Err(NavError::Param(ParamError {
            name: "from",
            expected: Expected::Finite,
            ..
        }))
    ));
    assert!(matches!(
        predicted_collision(&path, 0.0, 0.0, -0.2, &obstacles, 1.0, 0.1),
        Err(NavError::Param(ParamError { name: "radius", .. }))
    ));
}

#[test]
fn predicted_collision_at_the_parked_end() {
    let path = TrackedPath::new(
        Path::from_points(&[Point::new(0.0, 5.0), Point::new(2.0, 5.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap();
    // An obstacle arriving at the end point at t = 4 and stopping there.
    let o = MovingObstacle::new(
        ObstacleShape::disc(0.5).unwrap(),
        Point::new(2.0, 9.0),
        Point::new(2.0, 5.0),
        1.0,
    )
    .unwrap();
    let at = predicted_collision(&path, 0.0, 0.0, 0.2, &[o], 10.0, 0.1)
        .unwrap()
        .unwrap();
    assert!((3.0..4.0).contains(&at), "{at}");
}

#[test]
fn speed_check_against_the_wheel_limit() {
    let g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    let w = World::new(g, 0.2).unwrap();
    // 0.033 m x 30 rad/s = 0.99 m/s < 1 m/s nominal.
    let slow = DiffDrive::default().with_max_wheel_speed(30.0).unwrap();
    let planner = NeverPlanner;
    assert!(matches!(
        Navigator::new(w.clone(), slow, planner),
        Err(NavError::Param(ParamError {
            name: "nominal_speed",
            ..
        }))
    ));
    let fast = DiffDrive::default().with_max_wheel_speed(40.0).unwrap();
    let nav = Navigator::new(w, fast, NeverPlanner).unwrap();
    let huge = NavConfig::default()
        .with_dt(1e-6)
        .unwrap()
        .with_time_limit(1e3)
        .unwrap();
    assert!(matches!(
        nav.clone().with_config(huge),
        Err(NavError::Param(ParamError { name: "time_limit", .. }))
    ));
    let fine = NavConfig::default().with_check_spacing(1e-9).unwrap();
    assert!(matches!(
        nav.with_config(fine),
        Err(NavError::Param(ParamError {
            name: "check_spacing",
            ..
        }))
    ));
}

#[derive(Debug, Clone)]
struct NeverPlanner;

impl Planner for NeverPlanner {
    fn plan(&mut self, _request: &PlanRequest<'_>) -> Result<ddmr_occupancy_grid::Plan, PlanError> {
        Err(PlanError::no_path(
            ddmr_occupancy_grid::StopReason::Exhausted,
            ddmr_occupancy_grid::PlanStats::new(),
        ))
    }
}
