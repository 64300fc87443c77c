//! Path reconstruction: the primitives from the start to the last search
//! node, then the analytic shot, sampled, timed and optionally smoothed.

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
        let mut arcs = vec![0.0];
        for w in chain.windows(2) {
            let (parent, child) = (w[0].state(), w[1].state());
            let prim = self.prims[usize::from(child.prim)];
            let run = self.run_of(parent.pose, &prim);
            for k in 1..=run.count {
                poses.push(run.pose(k));
                directions.push(prim.direction);
                arcs.push(parent.s + run.offset(k));
            }
        }
        if let Some(shot) = shot {
            let base = chain.last().map_or(0.0, |n| n.state().s);
            for run in &shot.runs[..shot.count] {
                for k in 1..=run.count {
                    poses.push(run.pose(k));
                    directions.push(run.direction);
                    arcs.push(base + run.s0 + run.offset(k));
                }
            }
            if shot.count > 0
                && let Some(end) = poses.last_mut()
            {
                *end = shot.target;
            }
        }
        let times: Vec<f64> = arcs.iter().map(|&s| self.time_at(s)).collect();
        let raw = Path::new(poses, directions, times)?;
        let raw_length = raw.length();
        let path = match &self.config.smoother {
            Some(sc) => smoother::smooth(
                &raw,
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
