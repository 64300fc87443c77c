//! Each critic against a hand-computed case.

use super::*;
use core::f64::consts::FRAC_PI_2;
use ddmr_kinematics::DiffDrive;
use ddmr_occupancy_grid::{ObstacleShape, OccupancyGrid, Path};

const DT: f64 = 0.5;

/// Two rollouts of two steps from `pose`: rollout 0 at `v0`, rollout 1 at
/// `v1`, no turning, on a drive without a wheel limit.
fn rollouts(pose: Pose2, v0: f64, v1: f64) -> (RolloutStates, Vec<f64>, Vec<f64>) {
    let v = vec![v0, v1, v0, v1];
    let w = vec![0.0; 4];
    let mut s = RolloutStates::new(2, 2).unwrap();
    s.simulate(&DiffDrive::default(), &pose, DT, &v, &w).unwrap();
    (s, v, w)
}

fn line() -> TrackedPath {
    TrackedPath::new(
        Path::from_points(&[Point::new(1.0, 5.0), Point::new(11.0, 5.0)], 0.0, 1.0).unwrap(),
        1.0,
    )
    .unwrap()
}

struct Case {
    states: RolloutStates,
    v: Vec<f64>,
    w: Vec<f64>,
    pose: Pose2,
    path: TrackedPath,
    window: Vec<Point>,
    arcs: Vec<f64>,
    map: World,
    obstacles: Vec<MovingObstacle>,
    goal: Point,
}

impl Case {
    /// From (1, 5) heading `theta`: rollout 0 at `v0`, rollout 1 at `v1`.
    fn new(theta: f64, v0: f64, v1: f64) -> Self {
        let pose = Pose2::new(1.0, 5.0, theta);
        let (states, v, w) = rollouts(pose, v0, v1);
        let path = line();
        let (mut window, mut arcs) = (Vec::new(), Vec::new());
        CriticData::fill_window(&path, 0.0, 1.0, &mut window, &mut arcs);
        let map = World::new(OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap(), 0.2).unwrap();
        Self {
            states,
            v,
            w,
            pose,
            path,
            window,
            arcs,
            map,
            obstacles: Vec::new(),
            goal: Point::new(11.0, 5.0),
        }
    }

    fn data(&self) -> CriticData<'_> {
        CriticData {
            states: &self.states,
            v: &self.v,
            omega: &self.w,
            model_dt: DT,
            t: 1.0,
            pose: self.pose,
            path: &self.path,
            progress: 0.0,
            path_window: &self.window,
            window_arcs: &self.arcs,
            aim_limit: self.path.length(),
            furthest: CriticData::furthest_nearest(&self.states, &self.window),
            map_cells: &[],
            map: Some(&self.map),
            obstacles: &self.obstacles,
            goal: self.goal,
            goal_heading: 0.0,
            robot_radius: 0.2,
            wheels: None,
        }
    }

    fn score(&self, c: &dyn Critic) -> [f64; 2] {
        let mut costs = [0.0; 2];
        c.score(&self.data(), &mut costs);
        costs
    }
}

fn close(a: [f64; 2], b: [f64; 2]) {
    assert!(
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12,
        "{a:?} != {b:?}"
    );
}

/// Rollout 0 drives to (1.5, 5), (2, 5); rollout 1 backs to (0.8, 5), (0.6, 5).
#[test]
fn motion_critics() {
    let c = Case::new(0.0, 1.0, -0.4);
    // Reverse speed 0.4 for two steps of 0.5 s, weight 5.
    close(c.score(&PreferForwardCritic::new(5.0)), [0.0, 2.0]);
    close(c.score(&TwirlingCritic::new(10.0)), [0.0, 0.0]);
    let mut t = Case::new(0.0, 1.0, 1.0);
    t.w = vec![0.5, -1.0, 1.5, 0.0];
    // Mean |w|: (0.5 + 1.5) / 2 and (1 + 0) / 2, weight 10.
    close(t.score(&TwirlingCritic::new(10.0)), [10.0, 5.0]);
    // The paper's drive limited to 40 rad/s: 2 m/s is 60.6 rad/s at both wheels.
    let mut data = t.data();
    data.wheels = Some((40.0, 0.033, 0.105));
    let v = [2.0, 0.5, 2.0, 0.5];
    let w = [0.0; 4];
    data.v = &v;
    data.omega = &w;
    let mut costs = [0.0; 2];
    ConstraintCritic::new(4.0).score(&data, &mut costs);
    let over = 2.0 / 0.033 - 40.0;
    close(costs, [2.0 * 4.0 * DT * over, 0.0]);
}

#[test]
fn path_critics() {
    let c = Case::new(0.0, 1.0, -0.4);
    // Window (1, 5)..(2, 5); rollout 0 ends nearest its last point (arc 1),
    // so the aim is at arc 1.3, (2.3, 5).
    close(c.score(&PathFollowCritic::new(5.0, 0.3, 1.4)), [5.0 * 0.3, 5.0 * 1.7]);
    // Rollout 0 on the path; rollout 1 0.2 and 0.4 m behind its start.
    close(c.score(&PathAlignCritic::new(10.0, 1, 1.4)), [0.0, 10.0 * 0.3]);
    // Stride 2 measures the second state only.
    close(c.score(&PathAlignCritic::new(10.0, 2, 1.4)), [0.0, 10.0 * 0.4]);
    // Facing the aim: no path-angle cost.
    close(c.score(&PathAngleCritic::new(2.0, 0.3, 0.785, 1, 1.4)), [0.0, 0.0]);
    // Facing +y, standing: the aim (1.3, 5) is a right angle away.
    let up = Case::new(FRAC_PI_2, 0.0, 0.0);
    let a = up.score(&PathAngleCritic::new(2.0, 0.3, 0.785, 1, 1.4));
    close(a, [2.0 * FRAC_PI_2, 2.0 * FRAC_PI_2]);
    // Near the goal the path critics stop.
    let mut near = Case::new(0.0, 1.0, -0.4);
    near.goal = Point::new(1.5, 5.0);
    close(near.score(&PathFollowCritic::new(5.0, 0.3, 1.4)), [0.0, 0.0]);
    close(near.score(&PathAlignCritic::new(10.0, 1, 1.4)), [0.0, 0.0]);
}

#[test]
fn goal_critics() {
    let mut c = Case::new(0.0, 1.0, -0.4);
    c.goal = Point::new(3.0, 5.0);
    // Mean distance to (3, 5): (1.5 + 1) / 2 and (2.2 + 2.4) / 2, weight 5.
    close(c.score(&GoalCritic::new(5.0, 2.5)), [5.0 * 1.25, 5.0 * 2.3]);
    // Out of range: nothing.
    close(c.score(&GoalCritic::new(5.0, 1.4)), [0.0, 0.0]);
    // Facing +y while the goal wants 0: a right angle.
    let mut up = Case::new(FRAC_PI_2, 0.0, 0.0);
    up.goal = Point::new(1.5, 5.0);
    close(
        up.score(&GoalAngleCritic::new(3.0, 1.4)),
        [3.0 * FRAC_PI_2, 3.0 * FRAC_PI_2],
    );
    close(c.score(&GoalAngleCritic::new(3.0, 2.5)), [0.0, 0.0]);
}

/// Rollout 0 drives into a wall of cells at x in [2.0, 2.1) at its second
/// state; rollout 1 stops short of it at (1.3, 5) and (1.6, 5).
#[test]
fn static_obstacle_critics() {
    let mut c = Case::new(0.0, 1.0, 0.6);
    let mut grid = OccupancyGrid::new(100, 100, 0.1, Point::origin()).unwrap();
    for iy in 0..100 {
        grid.set_cell(20, iy, true).unwrap();
    }
    c.map = World::new(grid, 0.2).unwrap();
    let field = c.map.distance_field();
    let gap = |x: f64| field.clearance(Point::new(x, 5.0)) - 0.2;
    assert!(gap(1.5) > 0.1 && gap(1.3) > 0.1 && gap(1.6) > 0.1);
    // With the 0.1 m margin only the collision counts.
    close(c.score(&ObstaclesCritic::new(20.0, 0.1, 1e4)), [1e4, 0.0]);
    // With a 2 m margin every state before a collision pays.
    let pay = |g: f64| 20.0 * DT * (2.0 - g) / 2.0;
    close(
        c.score(&ObstaclesCritic::new(20.0, 2.0, 1e4)),
        [pay(gap(1.5)) + 1e4, pay(gap(1.3)) + pay(gap(1.6))],
    );
    // The cost layer: lethal for rollout 0, the mean cell cost for rollout 1.
    let cm = c.map.costmap();
    let sum = f64::from(cm.cost_at(Point::new(1.3, 5.0))) + f64::from(cm.cost_at(Point::new(1.6, 5.0)));
    assert!(sum > 0.0, "rollout 1 is within the inflation");
    close(c.score(&CostCritic::new(3.81, 1e6)), [1e6, 3.81 * sum / (254.0 * 2.0)]);
    // Without a map the static critics see nothing.
    let mut data = c.data();
    data.map = None;
    let mut costs = [0.0; 2];
    ObstaclesCritic::new(20.0, 2.0, 1e4).score(&data, &mut costs);
    CostCritic::new(3.81, 1e6).score(&data, &mut costs);
    assert_eq!(costs, [0.0, 0.0]);
}

/// A disc of radius 0.3 moving down x = 1.5 at 1 m/s, at y = 6.9 - t: it
/// is at (1.5, 5.4) when rollout 0 reaches (1.5, 5) at t = 1.5 (a hit), and
/// rollout 1 passes within the margin at both its states' times.
#[test]
fn moving_obstacles_are_checked_at_each_state_time() {
    let mut c = Case::new(0.0, 1.0, -0.4);
    let disc = MovingObstacle::new(
        ObstacleShape::disc(0.3).unwrap(),
        Point::new(1.5, 6.9),
        Point::new(1.5, -3.0),
        1.0,
    )
    .unwrap();
    c.obstacles = vec![disc];
    let gap = |x: f64, y: f64, cy: f64| libm::hypot(x - 1.5, y - cy) - 0.3 - 0.2;
    let g1 = [gap(0.8, 5.0, 5.4), gap(0.6, 5.0, 4.9)];
    let expected = g1.iter().map(|g| 20.0 * DT * (0.5 - g) / 0.5).sum::<f64>();
    assert!(g1.iter().all(|&g| g > 0.0 && g < 0.5));
    close(c.score(&MovingObstaclesCritic::new(20.0, 0.5, 1e4)), [1e4, expected]);
    // Seen at the start time instead (y = 5.9), rollout 0 would have passed:
    // a fixed disc there costs it nothing.
    c.obstacles = vec![MovingObstacle::fixed(ObstacleShape::disc(0.3).unwrap(), Point::new(1.5, 5.9)).unwrap()];
    assert_eq!(c.score(&MovingObstaclesCritic::new(20.0, 0.1, 1e4))[0], 0.0);
}

#[test]
fn default_critics_leave_out_zero_weights() {
    let all = default_critics(&MppiConfig::default().with_twirling_weight(10.0).unwrap());
    let names: Vec<&str> = all.iter().map(|c| c.name()).collect();
    assert_eq!(
        names,
        [
            "constraint",
            "obstacles",
            "cost",
            "moving_obstacles",
            "goal",
            "goal_angle",
            "path_align",
            "path_follow",
            "path_angle",
            "prefer_forward",
            "twirling"
        ]
    );
    let cfg = MppiConfig::default().with_twirling_weight(0.0).unwrap();
    assert_eq!(default_critics(&cfg).len(), 10);
}
