//! The dynamic-worlds report: a table per world group, and the best pair
//! per prediction against the targets.
//!
//! Decision rule, fixed before any run: for each prediction the best
//! (planner, follower) pair is the one with the highest success rate over
//! all generated worlds (every difficulty pooled); ties go to the lower
//! median time to the goal, then to the id order. Its success per
//! difficulty is set beside the targets (0.95 easy, 0.85 medium, 0.70
//! hard) and the oracle's figure for the same pair.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::{DynamicResults, DynamicRun};
use crate::table::{Table, fmt_sig};

/// The success targets per difficulty.
pub const TARGETS: [(&str, f64); 3] = [("easy", 0.95), ("medium", 0.85), ("hard", 0.70)];

/// Counts over a set of runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    /// Runs.
    pub runs: usize,
    /// Reached the goal.
    pub reached: usize,
    /// Collided.
    pub collided: usize,
    /// Timed out.
    pub timed_out: usize,
    /// No first plan.
    pub no_path: usize,
    /// Times to the goal of the reached runs, s.
    pub times: Vec<f64>,
    /// Mean planning time per call of each run, ms.
    pub plan_ms: Vec<f64>,
    /// Longest planning call over the runs, ms.
    pub plan_max_ms: f64,
    /// Simulated over wall time of each run.
    pub speedups: Vec<f64>,
}

impl Tally {
    fn add(&mut self, r: &DynamicRun) {
        self.runs += 1;
        match r.outcome.as_str() {
            "reached" => self.reached += 1,
            "collided" => self.collided += 1,
            "timed out" => self.timed_out += 1,
            _ => self.no_path += 1,
        }
        if let Some(t) = r.time_to_goal {
            self.times.push(t);
        }
        if r.plan_calls > 0 {
            self.plan_ms.push(r.plan_mean_ms);
        }
        self.plan_max_ms = self.plan_max_ms.max(r.plan_max_ms);
        if r.wall_s > 0.0 {
            self.speedups.push(r.t_end / r.wall_s);
        }
    }

    /// Share of runs that reached the goal (0 for no runs).
    pub fn success(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.reached as f64 / self.runs as f64
        }
    }
}

/// The median of `v` (NaN when empty).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

type Key = (String, String, String);

/// Tallies of `runs` by (planner, follower, prediction), for the runs whose
/// group passes `keep`.
pub fn tallies(runs: &[DynamicRun], keep: impl Fn(&str) -> bool) -> BTreeMap<Key, Tally> {
    let mut out: BTreeMap<Key, Tally> = BTreeMap::new();
    for r in runs.iter().filter(|r| keep(&r.group)) {
        out.entry((r.planner.clone(), r.follower.clone(), r.prediction.clone()))
            .or_default()
            .add(r);
    }
    out
}

fn tally_table(t: &BTreeMap<Key, Tally>) -> Table {
    let mut table = Table::new([
        "planner",
        "follower",
        "prediction",
        "runs",
        "success",
        "collided",
        "timed out",
        "no path",
        "median time to goal (s)",
        "plan per call, mean (ms)",
        "plan, longest (ms)",
        "faster than real time (median)",
    ]);
    for ((p, f, q), x) in t {
        table.push([
            p.clone(),
            f.clone(),
            q.clone(),
            x.runs.to_string(),
            format!("{:.2}", x.success()),
            x.collided.to_string(),
            x.timed_out.to_string(),
            x.no_path.to_string(),
            fmt_sig(median(&x.times), 3),
            fmt_sig(mean(&x.plan_ms), 3),
            fmt_sig(x.plan_max_ms, 3),
            fmt_sig(median(&x.speedups), 3),
        ]);
    }
    table
}

/// The best (planner, follower) pair under `prediction` by the module's
/// decision rule, with its pooled tally; `None` when no generated run has
/// that prediction.
pub fn best_pair(runs: &[DynamicRun], prediction: &str) -> Option<((String, String), Tally)> {
    let pooled = tallies(runs, |g| g != "file");
    pooled
        .into_iter()
        .filter(|((_, _, q), _)| q == prediction)
        .map(|((p, f, _), t)| ((p, f), t))
        .min_by(|(ka, a), (kb, b)| {
            b.success()
                .total_cmp(&a.success())
                .then(median(&a.times).total_cmp(&median(&b.times)))
                .then(ka.cmp(kb))
        })
}

/// REPORT.md of a dynamic-worlds run.
pub fn markdown(results: &DynamicResults) -> String {
    let runs = &results.runs;
    let mut out = String::from("# Dynamic worlds\n\n");
    let s = &results.setup;
    let _ = writeln!(
        out,
        "{} generated DynaBARN-style worlds per difficulty (seed {}), {} scenario file(s); the paper's robot with wheels limited to {} rad/s, nominal speed {} m/s, replanning every {} s and on a predicted collision. Every run is deterministic; wall times are this machine's.\n",
        s.worlds_per_difficulty,
        s.seed,
        s.files.len(),
        s.wheel_limit,
        s.nominal_speed,
        s.replan_period
    );
    out.push_str("## Best pair per prediction\n\n");
    out.push_str(
        "Decision rule (declared before the runs): the (planner, follower) pair with the highest success over all generated worlds; ties to the lower median time to goal.\n\n",
    );
    let mut best = Table::new([
        "prediction",
        "best pair",
        "easy",
        "medium",
        "hard",
        "oracle, same pair (easy / medium / hard)",
    ]);
    for q in &s.predictions {
        let Some(((p, f), _)) = best_pair(runs, q) else {
            continue;
        };
        let by_group = |pred: &str, group: &str| {
            let t = tallies(runs, |g| g == group);
            t.get(&(p.clone(), f.clone(), pred.to_owned()))
                .map_or(f64::NAN, Tally::success)
        };
        let cell = |group: &str, target: f64| {
            let v = by_group(q, group);
            format!("{v:.2} (target {target:.2}{})", if v >= target { ", met" } else { "" })
        };
        let oracle = TARGETS
            .iter()
            .map(|(g, _)| format!("{:.2}", by_group("oracle", g)))
            .collect::<Vec<_>>()
            .join(" / ");
        best.push([
            q.clone(),
            format!("{p} + {f}"),
            cell("easy", TARGETS[0].1),
            cell("medium", TARGETS[1].1),
            cell("hard", TARGETS[2].1),
            oracle,
        ]);
    }
    out.push_str(&best.to_markdown());
    for group in ["easy", "medium", "hard", "file"] {
        let t = tallies(runs, |g| g == group);
        if t.is_empty() {
            continue;
        }
        let _ = write!(out, "\n## {group}\n\n");
        out.push_str(&tally_table(&t).to_markdown());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(planner: &str, group: &str, outcome: &str, t: f64) -> DynamicRun {
        DynamicRun {
            world: "w".into(),
            group: group.into(),
            planner: planner.into(),
            follower: "pid".into(),
            prediction: "oracle".into(),
            outcome: outcome.into(),
            collision: None,
            safety_stops: 0,
            t_end: t,
            time_to_goal: (outcome == "reached").then_some(t),
            replans: 0,
            failed_plans: 0,
            plan_calls: 1,
            plan_mean_ms: 1.0,
            plan_max_ms: 2.0,
            wall_s: 0.1,
            min_gap: 0.5,
            traveled: 10.0,
        }
    }

    #[test]
    fn the_best_pair_follows_the_declared_rule() {
        let runs = vec![
            run("A", "easy", "reached", 20.0),
            run("A", "hard", "collided", 5.0),
            run("B", "easy", "reached", 30.0),
            run("B", "hard", "reached", 25.0),
            run("C", "easy", "reached", 10.0),
            run("C", "hard", "reached", 12.0),
            // Files do not count.
            run("A", "file", "reached", 1.0),
        ];
        let ((p, _), t) = best_pair(&runs, "oracle").unwrap();
        // B and C both 1.0; C is faster.
        assert_eq!(p, "C");
        assert_eq!(t.runs, 2);
        assert!(best_pair(&runs, "observed").is_none());
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
        let md = markdown(&DynamicResults {
            setup: super::super::DynamicSetup::quick(),
            runs,
        });
        assert!(md.contains("| oracle | C + pid | 1.00 (target 0.95, met)"), "{md}");
    }
}
