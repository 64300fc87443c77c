//! Path reconstruction: the primitives from the start to the last search
//! node, then the analytic shot, sampled, timed and optionally smoothed.

use ddmr_kinematics::Direction;
use ddmr_occupancy_grid::{Path, Plan, PlanError, PlanStats, Point};
use ddmr_search::NodeId;

use super::analytic::Shot;
use super::problem::{Problem, Search};
use crate::smoother;

impl Problem<'_, '_, '_> {
    /// The plan through the search tree to `last`, then along `shot`.
    pub(super) fn finish(
        &self,
        search: &Search<'_, '_, '_>,
        last: NodeId,
        shot: Option<Shot>,
        expansions: usize,
    ) -> Result<Plan, PlanError> {
        let chain = search.path(last);
        let mut poses = vec![self.request.start];
        let mut directions = Vec::new();
        let mut times = vec![self.time_at(0.0)];
        // Indices of the wait segments (pose `i` to `i + 1` in place).
        let mut waits = Vec::new();
        for w in chain.windows(2) {
            let (parent, child) = (w[0].state(), w[1].state());
            if child.waits != parent.waits {
                waits.push(directions.len());
                poses.push(parent.pose);
                directions.push(Direction::Forward);
                times.push(self.state_time(child));
                continue;
            }
            let prim = self.prims[usize::from(child.prim)];
            let run = self.run_of(parent.pose, &prim);
            for k in 1..=run.count {
                poses.push(run.pose(k));
                directions.push(prim.direction);
                times.push(self.time_after(parent.s + run.offset(k), parent.waits));
            }
        }
        if let Some(shot) = shot {
            let (base, done) = chain.last().map_or((0.0, 0), |n| (n.state().s, n.state().waits));
            for run in &shot.runs[..shot.count] {
                for k in 1..=run.count {
                    poses.push(run.pose(k));
                    directions.push(run.direction);
                    times.push(self.time_after(base + run.s0 + run.offset(k), done));
                }
            }
            if shot.count > 0
                && let Some(end) = poses.last_mut()
            {
                *end = shot.target;
            }
        }
        gear_waits(&mut directions, &waits);
        let raw = Path::new(poses, directions, times)?;
        let raw_length = raw.length();
        let path = match &self.config.smoother {
            Some(sc) => smoother::smooth(
                &raw,
                &waits,
                sc,
                &self.checker,
                self.config.turning_radius,
                self.request,
                self.deadline,
            ),
            None => raw,
        };
        let mut stats = PlanStats::new();
        stats.iterations = expansions;
        stats.nodes = search.nodes().len();
        stats.wall_time = self.started.elapsed();
        if self.config.record_tree {
            let nodes = search.nodes();
            stats.tree_edges = nodes
                .iter()
                .filter_map(|n| {
                    let p = nodes[n.parent()?.index()].state().pose;
                    let q = n.state().pose;
                    Some((Point::new(p.x, p.y), Point::new(q.x, q.y)))
                })
                .collect();
        }
        Ok(Plan::new(path, stats).with_raw_length(raw_length))
    }
}

/// Gives each wait segment (indices `waits`) the gear of the next segment
/// that drives, or of the last one before it when none follows, so a wait
/// never adds a change of gear.
fn gear_waits(directions: &mut [Direction], waits: &[usize]) {
    for &i in waits.iter().rev() {
        // Later waits already carry the gear that follows them.
        let next = directions.get(i + 1).copied();
        let prev = i.checked_sub(1).and_then(|j| directions.get(j).copied());
        if let Some(d) = next.or(prev) {
            directions[i] = d;
        }
    }
}
