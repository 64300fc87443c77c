//! Obstacle critics: the static map's distance field and cost layer, and
//! the predicted moving obstacles at each state's time.

use ddmr_occupancy_grid::{DistanceField, INSCRIBED_INFLATED_OBSTACLE, Point};

use super::{Critic, CriticData};

/// Nav2's obstacles critic on the distance field: a rollout whose state
/// touches the static map (clearance at most the robot radius,
/// [`DistanceField::touches`], as the navigator's collision test) costs
/// `collision_cost` once and is not scored further; each state closer than
/// `margin` metres (gap = clearance minus radius) adds
/// `weight x (margin - gap) / margin x model_dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstaclesCritic {
    weight: f64,
    margin: f64,
    collision_cost: f64,
}

impl ObstaclesCritic {
    /// The critic with its weight, margin (metres) and collision cost.
    pub fn new(weight: f64, margin: f64, collision_cost: f64) -> Self {
        Self {
            weight,
            margin,
            collision_cost,
        }
    }
}

impl Critic for ObstaclesCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let Some(map) = d.map else {
            return;
        };
        let field = map.distance_field();
        let (batch, r) = (d.batch(), d.robot_radius);
        let (xs, ys) = (d.states.x(), d.states.y());
        let mut hit = vec![false; batch];
        let k = self.weight * d.model_dt;
        for step in 0..d.steps() {
            for i in 0..batch {
                if hit[i] {
                    continue;
                }
                let at = step * batch + i;
                let clearance = field.clearance(Point::new(xs[at], ys[at]));
                if DistanceField::touches(clearance, r) {
                    hit[i] = true;
                    costs[i] += self.collision_cost;
                    continue;
                }
                let gap = clearance - r;
                if gap < self.margin {
                    costs[i] += k * (self.margin - gap) / self.margin;
                }
            }
        }
    }
    fn name(&self) -> &str {
        "obstacles"
    }
}

/// Nav2's cost critic on the cost layer ([`World::costmap`](ddmr_occupancy_grid::World::costmap)): a rollout
/// with a state on an inscribed or lethal cell (or outside the map) costs
/// `collision_cost` once; otherwise `weight` times the mean over states of
/// the cell's cost divided by 254.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostCritic {
    weight: f64,
    collision_cost: f64,
}

impl CostCritic {
    /// The critic with its weight and collision cost.
    pub fn new(weight: f64, collision_cost: f64) -> Self {
        Self { weight, collision_cost }
    }
}

impl Critic for CostCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        let Some(map) = d.map else {
            return;
        };
        let costmap = map.costmap();
        let batch = d.batch();
        let (xs, ys) = (d.states.x(), d.states.y());
        let mut sum = vec![0u32; batch];
        let mut hit = vec![false; batch];
        for step in 0..d.steps() {
            for i in 0..batch {
                let at = step * batch + i;
                let c = costmap.cost_at(Point::new(xs[at], ys[at]));
                if c >= INSCRIBED_INFLATED_OBSTACLE {
                    hit[i] = true;
                }
                sum[i] += u32::from(c);
            }
        }
        let k = self.weight / (254.0 * d.steps() as f64);
        for ((c, s), h) in costs.iter_mut().zip(sum).zip(hit) {
            *c += if h { self.collision_cost } else { k * f64::from(s) };
        }
    }
    fn name(&self) -> &str {
        "cost"
    }
}

/// The predicted moving obstacles at each state's own time: state `k` of
/// a rollout is checked against every obstacle where the prediction puts
/// it at `t + (k + 1) model_dt` (its growth included). A state within the
/// robot radius of one ([`MovingObstacle::distance_at`](ddmr_occupancy_grid::MovingObstacle::distance_at)) makes the rollout
/// cost `collision_cost` once, the rest unscored; a state closer than
/// `margin` adds `weight x (margin - gap) / margin x model_dt`. Obstacles
/// whose bounding circle is out of reach skip the exact distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingObstaclesCritic {
    weight: f64,
    margin: f64,
    collision_cost: f64,
}

impl MovingObstaclesCritic {
    /// The critic with its weight, margin (metres) and collision cost.
    pub fn new(weight: f64, margin: f64, collision_cost: f64) -> Self {
        Self {
            weight,
            margin,
            collision_cost,
        }
    }
}

impl Critic for MovingObstaclesCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if d.obstacles.is_empty() {
            return;
        }
        let (batch, r) = (d.batch(), d.robot_radius);
        let (xs, ys) = (d.states.x(), d.states.y());
        let mut hit = vec![false; batch];
        let k = self.weight * d.model_dt;
        for step in 0..d.steps() {
            let t = d.t + (step + 1) as f64 * d.model_dt;
            let row = step * batch..(step + 1) * batch;
            // The box of this step's states: obstacles out of reach of it are skipped.
            let (lo_x, hi_x) = xs[row.clone()]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let (lo_y, hi_y) = ys[row]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
            for o in d.obstacles {
                let c = o.position_at(t);
                let reach = o.bounding_radius() + o.growth_at(t) + r + self.margin;
                if !(c.x.is_finite() && c.y.is_finite() && reach.is_finite()) {
                    continue;
                }
                if c.x + reach < lo_x || c.x - reach > hi_x || c.y + reach < lo_y || c.y - reach > hi_y {
                    continue;
                }
                let reach2 = reach * reach;
                for i in 0..batch {
                    let at = step * batch + i;
                    let (dx, dy) = (xs[at] - c.x, ys[at] - c.y);
                    if hit[i] || dx * dx + dy * dy >= reach2 {
                        continue;
                    }
                    let gap = o.distance_at(Point::new(xs[at], ys[at]), t) - r;
                    if gap <= 0.0 {
                        hit[i] = true;
                        costs[i] += self.collision_cost;
                    } else if gap < self.margin {
                        costs[i] += k * (self.margin - gap) / self.margin;
                    }
                }
            }
        }
    }
    fn name(&self) -> &str {
        "moving_obstacles"
    }
}
