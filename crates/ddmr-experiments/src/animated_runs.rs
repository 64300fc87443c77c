//! The animated views of the paper's navigation runs: one self-contained
//! HTML page per world and planner, for the run of the path figure (the
//! world's example goal, seed 0), re-run from the set-up in the results
//! (the runs are deterministic: no planner of the set-up has a wall-time
//! limit), with REPORT.md's links to them.

use std::fmt::Write as _;
use std::path::Path;

use ddmr_navigation::NavConfig;
use ddmr_recording::Recording;
use rayon::prelude::*;

use crate::ExperimentError;
use crate::planning::{PlanningRun, PlanningSetup, navigator, planner_entry, planner_label};
use crate::planning_report::{example_goal, planners_in};
use crate::results::Results;

/// One animated view written into the output directory.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimatedRun {
    /// World 1 or 2.
    pub world: u8,
    /// The planner's registry id.
    pub planner: String,
    /// File name inside the output directory.
    pub file: String,
    /// Whether the re-run ended as the recorded run did, at the same time
    /// and after the same driven length.
    pub matches_results: bool,
}

/// The (world, planner) groups with a seed-0 run at the example goal.
fn groups(results: &Results) -> Vec<(u8, String, &PlanningRun)> {
    let mut out = Vec::new();
    for w in results.worlds.iter().map(|w| w.world) {
        for p in planners_in(&results.planning) {
            let run = results
                .planning
                .iter()
                .find(|r| r.world == w && r.goal_index == example_goal(w) && r.planner == p && r.seed == 0);
            if let Some(run) = run {
                out.push((w, p, run));
            }
        }
    }
    out
}

/// Re-runs the example run of every (world, planner) group of `results`
/// and writes its HTML page into `dir` (`world{w}_run_{slug}.html`);
/// nothing without a planning set-up in the results.
///
/// # Errors
/// [`ExperimentError`] if a run cannot be set up or a page not written.
pub fn write_animated_runs(dir: &Path, results: &Results) -> Result<Vec<AnimatedRun>, ExperimentError> {
    let Some(setup) = &results.planning_setup else {
        return Ok(Vec::new());
    };
    std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let scenarios = [PlanningSetup::scenario(1)?, PlanningSetup::scenario(2)?];
    groups(results)
        .par_iter()
        .map(|(w, p, recorded)| {
            let entry = planner_entry(p).ok_or_else(|| ExperimentError::UnknownPlanner(p.clone()))?;
            let s = &scenarios[usize::from(*w == 2)];
            let g = example_goal(*w);
            let goal = &s.goals[g];
            let (mut nav, start) = navigator(setup, s, *w, g, entry, 0)?;
            let rec = nav.run(start, goal)?;
            let g0 = goal.position_at(0.0);
            let title = format!("World {w}, goal ({}, {}): {} (seed 0)", g0.x, g0.y, planner_label(p));
            let file = format!("world{w}_run_{}.html", entry.slug());
            Recording::new(&s.world, &rec)?
                .with_goal(goal)
                .with_prediction(NavConfig::default().prediction())
                .with_title(title)
                .write_html(dir.join(&file))?;
            let same_end =
                (rec.outcome.time() - f64::from(recorded.trajectory.last().map_or(0.0, |q| q[0]))).abs() < 1e-3;
            Ok(AnimatedRun {
                world: *w,
                planner: p.clone(),
                file,
                matches_results: rec.outcome.name() == recorded.outcome
                    && same_end
                    && rec.traveled_length == recorded.traveled_length,
            })
        })
        .collect()
}

/// REPORT.md's section linking the animated views.
pub fn section(runs: &[AnimatedRun]) -> String {
    let mut out = String::new();
    if runs.is_empty() {
        return out;
    }
    let _ = writeln!(out, "\n## Animated runs\n");
    let _ = writeln!(
        out,
        "One self-contained page per world and planner (open it in a browser; no network): the run of the path \
         figure (the paper's example goal, seed 0), with play/pause, speed, a time slider, the obstacles where they \
         are at the slider's time, the plan in force, the trajectory so far, and replans and safety stops on a \
         timeline.\n"
    );
    for w in [1u8, 2] {
        let links: Vec<String> = runs
            .iter()
            .filter(|r| r.world == w)
            .map(|r| {
                let note = if r.matches_results {
                    ""
                } else {
                    " (re-run differs from results.json)"
                };
                format!("[{}]({}){note}", planner_label(&r.planner), r.file)
            })
            .collect();
        if !links.is_empty() {
            let _ = writeln!(out, "- World {w}: {}", links.join(", "));
        }
    }
    out
}
