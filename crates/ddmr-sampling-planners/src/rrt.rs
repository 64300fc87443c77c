//! RRT (LaValle 1998), goal-biased, time-aware.

use ddmr_occupancy_grid::{Capabilities, Plan, PlanError, PlanRequest, Planner};
use rand_chacha::ChaCha8Rng;

use crate::RrtConfig;
use crate::query::Query;
use crate::tree::Tree;

/// The rapidly-exploring random tree of LaValle ("Rapidly-exploring random
/// trees: a new tool for path planning", TR 98-11, 1998), as MATLAB's
/// `plannerRRT` and OMPL's `RRT` run it and as the paper uses it (section
/// IV.A).
///
/// Each iteration draws a sample (the goal with probability
/// [`goal_bias`](RrtConfig::goal_bias), else uniform over the map), finds
/// the nearest tree node with a k-d tree, steers at most
/// [`max_connection_distance`](RrtConfig::max_connection_distance) toward
/// the sample, and adds the new node if the edge is free. The search stops
/// at the first node within the request's goal tolerance (position only: the
/// three planners here plan positions and ignore the goal's heading and
/// `goal_heading_tolerance`; each returned pose heads along its segment).
///
/// **Time awareness.** Each node's arrival time is `start_time + cost /
/// nominal_speed` (its path length from the root), and every edge is
/// validated in space-time ([`SegmentValidator`](crate::SegmentValidator),
/// which gives the same answer as
/// [`World::segment_is_free_at`](ddmr_occupancy_grid::World::segment_is_free_at)),
/// so the tree avoids where the moving obstacles will be when the robot
/// gets there. The returned path's times are exactly those the edges were
/// validated at.
///
/// ```
/// use ddmr::occupancy_grid::{OccupancyGrid, PlanRequest, Planner, Point, Pose2, World};
/// use ddmr::sampling_planners::{Rrt, RrtConfig};
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// // A 20 m x 20 m map with a wall across the middle, open at the top.
/// let mut grid = OccupancyGrid::new(200, 200, 0.1, Point::origin())?;
/// grid.fill_rect(Point::new(9.5, 0.0), Point::new(10.5, 15.0), true)?;
/// let world = World::new(grid, 0.2)?;
/// let request = PlanRequest::new(&world, Pose2::new(2.0, 2.0, 0.0), Pose2::new(18.0, 2.0, 0.0));
///
/// let mut rrt = Rrt::with_seed(RrtConfig::default().with_validation_distance(0.05)?, 7);
/// let plan = rrt.plan(&request)?;
/// let end = plan.path.last();
/// assert!(end.distance(&request.goal) <= request.goal_tolerance);
/// assert!(world.path_is_free(&plan.path, 0.05));
/// assert!(plan.raw_length > 2.0 * 13.0); // it had to go round the wall
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct Rrt {
    config: RrtConfig,
    rng: ChaCha8Rng,
}

seeded_planner!(Rrt, RrtConfig);

impl Planner for Rrt {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<Plan, PlanError> {
        let s = Query::new(request, &self.config.common())?;
        let mut tree = Tree::new(s.start, s.max_nodes.min(4096));
        if s.goal_reached(s.start) {
            return s.finish(&[s.start], &[0.0], s.stats(0, &tree, None));
        }
        let goal_bias = self.config.goal_bias;
        let mut iterations = 0;
        let stop = loop {
            if let Some(stop) = s.should_stop(iterations, tree.len()) {
                break stop;
            }
            iterations += 1;
            let q = s.sample(&mut self.rng, goal_bias);
            let (near, _) = tree.nearest(q);
            let a = tree.point(near);
            let (b, _) = s.steer(a, q);
            if b == a {
                continue;
            }
            if !s.leave_free_timed(&tree, near, b) {
                continue;
            }
            let id = tree.push(b, near);
            if s.goal_reached(b) {
                let ids: Vec<_> = tree.path_to_root(id).into_iter().rev().collect();
                let points: Vec<[f64; 2]> = ids.iter().map(|&i| tree.point(i)).collect();
                let costs: Vec<f64> = ids.iter().map(|&i| tree.cost(i)).collect();
                return s.finish(&points, &costs, s.stats(iterations, &tree, None));
            }
        };
        Err(s.no_path(stop, iterations, &tree, None))
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE.randomised().time_aware().footprint_aware()
    }

    fn name(&self) -> &str {
        "RRT"
    }
}
