use super::*;
use crate::OccupancyGrid;
use crate::{Point, Pose2, World};
use ddmr_kinematics::validate::{Expected, ParamError};

#[test]
fn boxed_and_borrowed_planners_delegate() {
    let grid = OccupancyGrid::new(50, 50, 0.1, Point::origin()).unwrap();
    let world = World::new(grid, 0.1).unwrap();
    let req = PlanRequest::new(&world, Pose2::new(0.5, 0.5, 0.0), Pose2::new(4.0, 3.0, 0.0));
    let mut direct = StraightLine::new(0.05).unwrap();
    let expected = direct.plan(&req).unwrap().path;
    let mut boxed: Box<dyn Planner + Send> = Box::new(StraightLine::new(0.05).unwrap());
    assert_eq!(boxed.name(), "straight-line");
    assert_eq!(boxed.plan(&req).unwrap().path, expected);
    let mut inner = StraightLine::new(0.05).unwrap();
    let mut borrowed = &mut inner;
    assert_eq!(<&mut StraightLine as Planner>::name(&borrowed), "straight-line");
    assert_eq!(
        <&mut StraightLine as Planner>::plan(&mut borrowed, &req).unwrap().path,
        expected
    );
}

#[test]
fn validate_reports_each_problem() {
    let mut g = OccupancyGrid::new(10, 10, 1.0, Point::origin()).unwrap();
    g.set_cell(5, 5, true).unwrap();
    let w = World::new(g, 0.5).unwrap();
    let ok = PlanRequest::new(&w, Pose2::new(1.5, 1.5, 0.0), Pose2::new(8.5, 8.5, 0.0));
    assert_eq!(ok.validate(), Ok(()));
    let bad = ok.clone().with_goal_tolerance(-1.0).validate();
    assert!(matches!(
        bad,
        Err(PlanError::Param(ParamError {
            name: "goal_tolerance",
            ..
        }))
    ));
    let bad = ok.clone().with_nominal_speed(0.0).validate();
    assert!(matches!(
        bad,
        Err(PlanError::Param(ParamError {
            name: "nominal_speed",
            ..
        }))
    ));
    let bad = ok.clone().with_start_time(f64::NAN).validate();
    assert!(matches!(
        bad,
        Err(PlanError::Param(ParamError {
            name: "start_time",
            expected: Expected::Finite,
            ..
        }))
    ));
    let bad = ok.clone().with_goal_heading_tolerance(Some(-0.1)).validate();
    assert!(matches!(
        bad,
        Err(PlanError::Param(ParamError {
            name: "goal_heading_tolerance",
            ..
        }))
    ));
    let mut r = ok.clone();
    r.start = Pose2::new(-1.0, 1.0, 0.0);
    assert!(matches!(r.validate(), Err(PlanError::StartOutsideMap { .. })));
    let mut r = ok.clone();
    r.goal = Pose2::new(1.0, 11.0, 0.0);
    assert!(matches!(r.validate(), Err(PlanError::GoalOutsideMap { .. })));
    let mut r = ok.clone();
    r.start = Pose2::new(5.5, 5.5, 0.0);
    assert!(matches!(r.validate(), Err(PlanError::StartInCollision { .. })));
    let mut r = ok;
    r.goal = Pose2::new(5.5, 5.5, 0.0);
    assert!(matches!(r.validate(), Err(PlanError::GoalInCollision { .. })));
}
