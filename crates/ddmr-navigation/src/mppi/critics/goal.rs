//! Goal critics: reach the goal, face the plan's last heading there.

use super::path::angle_to;
use super::{Critic, CriticData};

/// Nav2's goal critic: within `threshold` metres of the goal, `weight`
/// times the mean distance of the states to the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalCritic {
    weight: f64,
    threshold: f64,
}

impl GoalCritic {
    /// The critic with its weight and range (metres).
    pub fn new(weight: f64, threshold: f64) -> Self {
        Self { weight, threshold }
    }
}

impl Critic for GoalCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if !d.near_goal(self.threshold) {
            return;
        }
        let (batch, g) = (d.batch(), d.goal);
        let k = self.weight / d.steps() as f64;
        for (xs, ys) in d.states.x().chunks_exact(batch).zip(d.states.y().chunks_exact(batch)) {
            for ((c, &x), &y) in costs.iter_mut().zip(xs).zip(ys) {
                let (dx, dy) = (x - g.x, y - g.y);
                *c += k * (dx * dx + dy * dy).sqrt();
            }
        }
    }
    fn name(&self) -> &str {
        "goal"
    }
}

/// Nav2's goal-angle critic: within `threshold` metres of the goal,
/// `weight` times the mean absolute angle between the states' headings and
/// the heading wanted at the goal (the plan's last one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalAngleCritic {
    weight: f64,
    threshold: f64,
}

impl GoalAngleCritic {
    /// The critic with its weight and range (metres).
    pub fn new(weight: f64, threshold: f64) -> Self {
        Self { weight, threshold }
    }
}

impl Critic for GoalAngleCritic {
    fn score(&self, d: &CriticData<'_>, costs: &mut [f64]) {
        if !d.near_goal(self.threshold) {
            return;
        }
        let batch = d.batch();
        let (gs, gc) = libm::sincos(d.goal_heading);
        let k = self.weight / d.steps() as f64;
        for (cs, ss) in d
            .states
            .cos()
            .chunks_exact(batch)
            .zip(d.states.sin().chunks_exact(batch))
        {
            for ((c, &hc), &hs) in costs.iter_mut().zip(cs).zip(ss) {
                *c += k * angle_to(hc, hs, gc, gs);
            }
        }
    }
    fn name(&self) -> &str {
        "goal_angle"
    }
}
