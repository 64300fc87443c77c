//! Tables I and II, Figs. 3 to 6 and the path-planning verdict, computed
//! from the recorded runs alone.

use std::fmt::Write as _;

use crate::figure::{BarFigure, PathFigure, Series};
use crate::planning::{PlanningRun, RRT_STAR, WorldRecord, all_planner_ids, paper, planner_entry, planner_label};
use crate::summary::{Summary, med_iqr, median};
use crate::table::{Table, fmt_sig};
use crate::{ExperimentError, Figure};
use ddmr_occupancy_grid::PlannerEntry;

fn group<'a>(runs: &'a [PlanningRun], w: u8, g: usize, p: &str) -> Vec<&'a PlanningRun> {
    runs.iter()
        .filter(|r| r.world == w && r.goal_index == g && r.planner == p)
        .collect()
}

/// The paper's planners, by registry id.
const RRT: &str = paper::PLANNERS[0];
const BIRRT: &str = paper::PLANNERS[1];
const HYBRID_ASTAR: &str = paper::PLANNERS[2];

fn paper_row(w: u8, g: usize, p: &str) -> Option<[f64; 2]> {
    let table = if w == 1 { &paper::TABLE_I } else { &paper::TABLE_II };
    let i = paper::PLANNERS.iter().position(|q| *q == p)?;
    table.get(g).map(|row| row[i])
}

/// The planners with runs, in [`all_planner_ids`] order, then any others
/// the runs name (a results file from a newer registry).
pub(crate) fn planners_in(runs: &[PlanningRun]) -> Vec<String> {
    let mut ids: Vec<String> = all_planner_ids()
        .into_iter()
        .filter(|p| runs.iter().any(|r| r.planner == *p))
        .collect();
    for r in runs {
        if !ids.contains(&r.planner) {
            ids.push(r.planner.clone());
        }
    }
    ids
}

/// Table I (world 1) or II (world 2): per goal and planner, the first
/// plan's length, the driven length, the simulated time to the goal and
/// the planning wall time (ours as median and interquartile range over seeds), with the
/// paper's path length and computation time beside.
pub fn world_section(runs: &[PlanningRun], world: &WorldRecord) -> String {
    let w = world.world;
    let mut out = String::new();
    let (table, title) = if w == 1 {
        ("I", "dynamic environment")
    } else {
        ("II", "dynamic environment with moving target")
    };
    let _ = writeln!(
        out,
        "### World {w}: {title} (paper Table {table}, Figs. {})\n",
        if w == 1 { "3, 4" } else { "5, 6" }
    );
    let _ = writeln!(
        out,
        "Start ({}, {}); validation distance {} m; {} moving obstacles. The paper's \"computation time\" is not defined \
         further; we give the simulated time to reach the goal and the planning wall time separately. Hybrid A* is \
         deterministic and runs once per goal.\n",
        world.start[0],
        world.start[1],
        if w == 1 { 0.01 } else { 1.0 },
        world.obstacles.len()
    );
    let mut t = Table::new([
        "No.",
        "Goal",
        "Algorithm",
        "reached",
        "planned length (m)",
        "paper length",
        "driven length (m)",
        "time to goal (s)",
        "paper time",
        "planning wall time (ms)",
        "replans",
        "min gap (m)",
    ]);
    for (g, goal) in world.goals.iter().enumerate() {
        for p in planners_in(runs) {
            let rs = group(runs, w, g, &p);
            if rs.is_empty() {
                continue;
            }
            let reached = rs.iter().filter(|r| r.outcome == "reached").count();
            let col = |f: &dyn Fn(&PlanningRun) -> f64| -> Vec<f64> { rs.iter().map(|r| f(r)).collect() };
            let pr = paper_row(w, g, &p);
            t.push([
                (g + 1).to_string(),
                format!("({}, {})", goal.0.start[0], goal.0.start[1]),
                planner_label(&p).to_string(),
                format!("{reached}/{}", rs.len()),
                med_iqr(&col(&|r| r.first_planned_length), 4, false),
                pr.map_or("—".into(), |v| fmt_sig(v[0], 7)),
                med_iqr(&col(&|r| r.traveled_length), 4, false),
                med_iqr(&col(&|r| r.time_to_goal.unwrap_or(f64::NAN)), 4, false),
                pr.map_or("—".into(), |v| fmt_sig(v[1], 6)),
                med_iqr(&col(&|r| 1e3 * r.planning_time_total_s), 3, false),
                med_iqr(&col(&|r| r.replans as f64), 2, false),
                med_iqr(&col(&|r| r.min_gap), 3, false),
            ]);
        }
    }
    out.push_str(&t.to_markdown());
    out.push('\n');
    out
}

/// Mean over the goals of the per-goal relative reduction of `metric`'s
/// median by planner `a` against planner `b`, percent (positive: `a` lower).
fn mean_reduction(runs: &[PlanningRun], w: u8, a: &str, b: &str, metric: &dyn Fn(&PlanningRun) -> f64) -> Option<f64> {
    let goals: Vec<usize> = {
        let mut g: Vec<usize> = runs.iter().filter(|r| r.world == w).map(|r| r.goal_index).collect();
        g.sort_unstable();
        g.dedup();
        g
    };
    let mut acc = Vec::new();
    for g in goals {
        let ma = median(&group(runs, w, g, a).iter().map(|r| metric(r)).collect::<Vec<_>>());
        let mb = median(&group(runs, w, g, b).iter().map(|r| metric(r)).collect::<Vec<_>>());
        if ma.is_finite() && mb.is_finite() && mb > 0.0 {
            acc.push(100.0 * (mb - ma) / mb);
        }
    }
    if acc.is_empty() {
        None
    } else {
        Some(acc.iter().sum::<f64>() / acc.len() as f64)
    }
}

/// The verdict on section VI.A: does Hybrid A* give shorter and smoother
/// paths than RRT and BiRRT, and by how much, next to the paper's percentages?
pub fn verdict(runs: &[PlanningRun]) -> String {
    let mut out = String::new();
    // Paper, section VI.A: length reduction vs RRT and BiRRT, running time reduction.
    let paper_claims = [(1u8, 16.25, 10.63, 6.82, 1.94), (2u8, 17.91, 10.87, 18.82, 13.57)];
    for (w, len_rrt, len_bi, time_rrt, time_bi) in paper_claims {
        if !runs.iter().any(|r| r.world == w && r.planner == HYBRID_ASTAR) {
            continue;
        }
        let len = |r: &PlanningRun| r.first_planned_length;
        let smooth = |r: &PlanningRun| r.first_plan_heading_changes;
        let reach = |r: &PlanningRun| r.time_to_goal.unwrap_or(f64::NAN);
        let f = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.2}%"));
        let lr = mean_reduction(runs, w, HYBRID_ASTAR, RRT, &len);
        let lb = mean_reduction(runs, w, HYBRID_ASTAR, BIRRT, &len);
        let sr = mean_reduction(runs, w, HYBRID_ASTAR, RRT, &smooth);
        let sb = mean_reduction(runs, w, HYBRID_ASTAR, BIRRT, &smooth);
        let tr = mean_reduction(runs, w, HYBRID_ASTAR, RRT, &reach);
        let tb = mean_reduction(runs, w, HYBRID_ASTAR, BIRRT, &reach);
        let shorter = lr.is_some_and(|v| v > 0.0) && lb.is_some_and(|v| v > 0.0);
        let smoother = sr.is_some_and(|v| v > 0.0) && sb.is_some_and(|v| v > 0.0);
        let _ = writeln!(
            out,
            "- **World {w}: \"HA* gives shorter paths than RRT and BiRRT\" — {}.** Mean per-goal reduction of the median \
             planned length: {} vs RRT, {} vs BiRRT (paper: {len_rrt}% and {len_bi}%).",
            if shorter {
                "supported"
            } else {
                "not supported by our data"
            },
            f(lr),
            f(lb)
        );
        let _ = writeln!(
            out,
            "- **World {w}: \"HA* gives smoother paths\" — {}.** Reduction of the summed heading changes of the first \
             plan: {} vs RRT, {} vs BiRRT.",
            if smoother {
                "supported"
            } else {
                "not supported by our data"
            },
            f(sr),
            f(sb)
        );
        let _ = writeln!(
            out,
            "- **World {w}: time to reach the goal** — HA* reduces it by {} vs RRT and {} vs BiRRT (paper's \"running \
             time\": {time_rrt}% and {time_bi}%).",
            f(tr),
            f(tb)
        );
    }
    if runs.iter().any(|r| r.planner == RRT_STAR) {
        for w in [1u8, 2] {
            let len = |r: &PlanningRun| r.first_planned_length;
            if let Some(v) = mean_reduction(runs, w, RRT_STAR, HYBRID_ASTAR, &len) {
                let _ = writeln!(
                    out,
                    "- World {w}, beyond the paper: RRT*'s median planned length is {:.2}% {} than Hybrid A*'s (mean over goals).",
                    v.abs(),
                    if v >= 0.0 { "shorter" } else { "longer" }
                );
            }
        }
    }
    let collided = runs.iter().filter(|r| r.outcome == "collided").count();
    let _ = writeln!(
        out,
        "- Collisions over all {} navigation runs: {collided}; runs that did not reach their goal: {}.",
        runs.len(),
        runs.iter().filter(|r| r.outcome != "reached").count()
    );
    out
}

/// Fig. 3 / 5: the world with the obstacles at several times, each
/// planner's first plan (seed 0), its search tree and the driven path, for
/// the paper's example goal; Fig. 4 / 6: bar charts of planned length and
/// time to goal per goal and planner.
///
/// # Errors
/// [`ExperimentError::Figure`] if a figure cannot be drawn.
pub fn world_figures(runs: &[PlanningRun], world: &WorldRecord) -> Result<Vec<Figure>, ExperimentError> {
    let w = world.world;
    let mut out = Vec::new();
    let example_goal = example_goal(w);
    for p in planners_in(runs) {
        let Some(run) = runs
            .iter()
            .find(|r| r.world == w && r.goal_index == example_goal && r.planner == p && r.seed == 0)
        else {
            continue;
        };
        let end_t = run.trajectory.last().map_or(0.0, |s| f64::from(s[0]));
        let mut obstacles = Vec::new();
        for o in &world.obstacles {
            for k in 0..=4 {
                let t = end_t * f64::from(k) / 4.0;
                let pos = position_at(&o.motion, t);
                let (s, c) = libm::sincos(o.orientation);
                let poly = o
                    .outline
                    .iter()
                    .map(|v| (pos[0] + c * v[0] - s * v[1], pos[1] + s * v[0] + c * v[1]))
                    .collect();
                obstacles.push((poly, 0.25 + 0.75 * f64::from(k) / 4.0));
            }
        }
        let mut paths = Vec::new();
        if let Some(first) = run.plans.first() {
            paths.push(Series::new(
                "first plan",
                first.poses.iter().map(|q| (f64::from(q[0]), f64::from(q[1]))).collect(),
            ));
        }
        paths.push(
            Series::new(
                "driven",
                run.trajectory
                    .iter()
                    .map(|q| (f64::from(q[1]), f64::from(q[2])))
                    .collect(),
            )
            .dashed(),
        );
        let goal = &world.goals[example_goal];
        let mut markers = vec![
            ("start".to_string(), (world.start[0], world.start[1])),
            ("goal".to_string(), (goal.0.start[0], goal.0.start[1])),
        ];
        if goal.0.speed > 0.0 {
            let gp = position_at(&goal.0, end_t);
            markers.push(("goal at arrival".to_string(), (gp[0], gp[1])));
        }
        let fig = PathFigure {
            title: format!(
                "World {w}, goal ({}, {}): {} (seed 0, obstacles at 5 times, darker = later)",
                goal.0.start[0],
                goal.0.start[1],
                planner_label(&p)
            ),
            bounds: (world.bounds[0], world.bounds[1], world.bounds[2], world.bounds[3]),
            static_rects: Vec::new(),
            obstacles,
            tree_edges: run
                .tree_edges
                .iter()
                .map(|e| ((f64::from(e[0]), f64::from(e[1])), (f64::from(e[2]), f64::from(e[3]))))
                .collect(),
            paths,
            markers,
        };
        let slug = planner_entry(&p).map_or_else(|| p.to_lowercase(), PlannerEntry::slug);
        out.push(Figure::new(format!("world{w}_paths_{slug}.svg"), fig.to_svg()?));
    }
    let categories: Vec<String> = world
        .goals
        .iter()
        .map(|g| format!("({}, {})", g.0.start[0], g.0.start[1]))
        .collect();
    for (name, label, metric) in [
        (
            "length",
            "planned length (m)",
            (&|r: &PlanningRun| r.first_planned_length) as &dyn Fn(&PlanningRun) -> f64,
        ),
        ("time", "time to reach the goal (s)", &|r: &PlanningRun| {
            r.time_to_goal.unwrap_or(f64::NAN)
        }),
    ] {
        let mut series = Vec::new();
        for p in planners_in(runs) {
            let mut values = Vec::new();
            let mut errs = Vec::new();
            for g in 0..world.goals.len() {
                let s = Summary::of_finite(&group(runs, w, g, &p).iter().map(|r| metric(r)).collect::<Vec<_>>());
                values.push(s.map_or(f64::NAN, |s| s.median));
                errs.push(s.map_or((f64::NAN, f64::NAN), |s| (s.q1, s.q3)));
            }
            series.push((planner_label(&p).to_string(), values, errs));
        }
        let fig = BarFigure {
            title: format!("World {w}: {label} per goal (median, IQR whiskers)"),
            y_label: label.to_string(),
            categories: categories.clone(),
            series,
        };
        out.push(Figure::new(format!("world{w}_{name}.svg"), fig.to_svg()?));
    }
    Ok(out)
}

/// The goal index of world `w`'s path figure (the paper's Figs. 3 and 5
/// show (95, 90) in world 1 and (75, 80) in world 2).
pub(crate) fn example_goal(w: u8) -> usize {
    if w == 1 { 0 } else { 4 }
}

/// Position of a recorded motion at time `t` (stop at target; other
/// policies are drawn as stop-at-target too, which the paper's worlds use).
fn position_at(m: &crate::planning::MotionRecord, t: f64) -> [f64; 2] {
    let dx = m.target[0] - m.start[0];
    let dy = m.target[1] - m.start[1];
    let len = libm::hypot(dx, dy);
    if len == 0.0 || m.speed <= 0.0 {
        return m.start;
    }
    let s = (m.speed * t.max(0.0) / len).min(1.0);
    [m.start[0] + s * dx, m.start[1] + s * dy]
}
