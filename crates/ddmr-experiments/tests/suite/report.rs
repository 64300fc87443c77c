//! The report is a function of results.json; figures are well-formed SVG with
//! the expected series; runs are reproducible.

use ddmr_experiments::figure::count_line_colours;
use ddmr_experiments::planning::{PlanningSetup, run_planning, world_record};
use ddmr_experiments::planning_followers::FollowerSetup;
use ddmr_experiments::report;
use ddmr_experiments::results::Results;
use ddmr_experiments::table::Table;
use ddmr_experiments::tracking::{TrackingSetup, Trajectory, run_tracking};

/// A tiny but complete set of experiments (debug-mode friendly): the step
/// reference with two seeds of a 6 x 3 budget, and world 1's first goal with
/// BiRRT (two seeds) and Hybrid A*.
fn tiny_results() -> Results {
    let mut tracking = TrackingSetup::quick(2);
    tracking.population = 6;
    tracking.iterations = 3;
    tracking.trajectories = vec![Trajectory::Step];
    let mut planning = PlanningSetup::paper(2);
    planning.worlds = vec![1];
    planning.planners = vec!["BiRrt".to_owned(), "HybridAStar".to_owned()];
    planning.goal_indices = vec![3];
    Results {
        version: "test".into(),
        seeds: 2,
        quick: true,
        tracking: run_tracking(&tracking, &()).expect("tracking runs"),
        tracking_setup: Some(tracking),
        planning: run_planning(&planning, &()).expect("planning runs"),
        worlds: vec![world_record(1).expect("world 1")],
        planning_setup: Some(planning),
        shard: None,
        setup_sweep: None,
        follower_setup: None,
        follower_runs: Vec::new(),
    }
}

fn tables(md: &str) -> Vec<Table> {
    md.split("\n\n").filter_map(Table::parse_markdown).collect()
}

#[test]
fn report_recomputes_from_json_and_figures_are_well_formed() {
    let results = tiny_results();
    // 6 optimizers x 2 controllers x 2 seeds; BiRRT x 2 seeds + HA* once.
    assert_eq!(results.tracking.len(), 24);
    assert_eq!(results.planning.len(), 3);
    let md = report::render(&results).unwrap();

    // results.json parses back to the same data, and the tables recomputed from it are identical.
    let json = results.to_json().unwrap();
    let back = Results::from_json(&json).unwrap();
    assert!(
        back.to_json().unwrap() == json,
        "results.json does not read back to the same data"
    );
    let md_back = report::render(&back).unwrap();
    let (t1, t2) = (tables(&md), tables(&md_back));
    assert!(
        t1.len() == 7,
        "expected the planning, gains, cost, Mann-Whitney, Kanayama and paper-gain tables, got {}:\n{md}",
        t1.len()
    );
    assert_eq!(t1, t2);

    // Table I has one row per (goal, planner) run group, and the BiRRT row reports both seeds.
    let table_i = t1
        .iter()
        .find(|t| t.headers.iter().any(|h| h == "paper length"))
        .unwrap();
    assert_eq!(table_i.rows.len(), 2);
    assert_eq!(table_i.rows[0][2], "BiRRT");
    assert!(table_i.rows[0][3].ends_with("/2"));

    // The cost table of Table IV lists every optimizer, and its median matches the runs.
    let cost = t1
        .iter()
        .find(|t| t.headers.first().is_some_and(|h| h == "Algorithm") && t.headers.iter().any(|h| h == "ISE paper"))
        .unwrap();
    assert_eq!(cost.rows.len(), 6);
    let hbpo: Vec<f64> = results
        .tracking
        .iter()
        .filter(|r| r.algorithm == "HBPO" && r.controller == ddmr_experiments::tracking::ControllerKind::Pid)
        .map(|r| r.cost)
        .collect();
    let median = 0.5 * (hbpo[0] + hbpo[1]);
    let cell = &cost.rows.iter().find(|r| r[0] == "HBPO").unwrap()[1];
    let shown: f64 = cell.split_whitespace().next().unwrap().parse().unwrap();
    assert!(
        (shown - median).abs() <= 1e-3 * median.abs().max(1e-9),
        "{cell} vs {median}"
    );

    // Every SVG is well-formed XML; line charts carry one colour per series.
    let figs = report::figures(&results).unwrap();
    assert!(figs.iter().any(|f| f.file == "convergence_step.svg"));
    assert!(figs.iter().any(|f| f.file == "world1_length.svg"));
    for f in &figs {
        let doc = roxmltree::Document::parse(&f.svg).unwrap_or_else(|e| panic!("{} is not XML: {e}", f.file));
        assert_eq!(doc.root_element().tag_name().name(), "svg", "{}", f.file);
    }
    let conv = figs.iter().find(|f| f.file == "convergence_step.svg").unwrap();
    assert_eq!(count_line_colours(&conv.svg), 6, "one curve per optimizer");
    let vel = figs.iter().find(|f| f.file == "step_velocities.svg").unwrap();
    assert_eq!(count_line_colours(&vel.svg), 2, "v and omega");
    let xy = figs.iter().find(|f| f.file == "step_trajectory.svg").unwrap();
    assert_eq!(count_line_colours(&xy.svg), 3, "reference, PID and Kanayama");

    // A run behind another follower: kept apart, named in the JSON (the
    // paper's runs are not), read back and reported beside the PID run.
    let mut with = results.clone();
    let mut run = results
        .planning
        .iter()
        .find(|r| r.planner == "HybridAStar")
        .unwrap()
        .clone();
    run.follower = "mppi".into();
    with.follower_runs = vec![run];
    with.follower_setup = Some(FollowerSetup::quick());
    let json = with.to_json().unwrap();
    assert_eq!(json.matches("\"follower\":").count(), 1);
    let back = Results::from_json(&json).unwrap();
    assert_eq!(back.to_json().unwrap(), json);
    assert!(back.planning.iter().all(|r| r.follower == "pid"));
    let md = report::render(&with).unwrap();
    let followers = tables(&md)
        .into_iter()
        .find(|t| t.headers.iter().any(|h| h == "Follower"))
        .expect("the follower table");
    assert_eq!(followers.rows.len(), 1);
    assert_eq!(followers.rows[0][2], "MPPI");
    // The same run as the PID one: the same counts and times.
    assert_eq!(followers.rows[0][3], followers.rows[0][4]);
    assert_eq!(followers.rows[0][6], followers.rows[0][7]);

    // Reproducible: the same seeds give the same results except wall times.
    let again = tiny_results();
    assert!(
        again.without_wall_times().to_json().unwrap() == results.without_wall_times().to_json().unwrap(),
        "two runs with the same seeds differ"
    );
}

#[test]
fn every_planned_and_driven_path_is_collision_free_in_the_recorded_world() {
    // An independent check from results.json alone: the robot's disc
    // against each moving obstacle's recorded outline at the recorded times
    // (the trajectory is recorded in single precision, 1e-5 m here).
    let mut planning = PlanningSetup::paper(1);
    planning.worlds = vec![2];
    planning.planners = vec!["BiRrt".to_owned()];
    planning.goal_indices = vec![1];
    let runs = run_planning(&planning, &()).unwrap();
    let world = world_record(2).unwrap();
    assert_eq!(runs[0].outcome, "reached");
    for run in &runs {
        for s in run.trajectory.iter().map(|s| s.map(f64::from)) {
            for o in &world.obstacles {
                let m = &o.motion;
                let (dx, dy) = (m.target[0] - m.start[0], m.target[1] - m.start[1]);
                let len = libm::hypot(dx, dy);
                let f = (m.speed * s[0] / len).min(1.0);
                let c = [m.start[0] + f * dx, m.start[1] + f * dy];
                let (sn, cs) = libm::sincos(o.orientation);
                let poly: Vec<[f64; 2]> = o
                    .outline
                    .iter()
                    .map(|v| [c[0] + cs * v[0] - sn * v[1], c[1] + sn * v[0] + cs * v[1]])
                    .collect();
                let d = distance_to_polygon([s[1], s[2]], &poly);
                assert!(d > world.robot_radius, "t = {}: gap {}", s[0], d - world.robot_radius);
            }
        }
    }
}

/// Distance from `p` to a convex polygon (0 inside).
fn distance_to_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut inside = true;
    let mut best = f64::INFINITY;
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let (px, py) = (p[0] - a[0], p[1] - a[1]);
        if ex * py - ey * px < 0.0 {
            inside = false;
        }
        let t = ((px * ex + py * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
        best = best.min(libm::hypot(px - t * ex, py - t * ey));
    }
    if inside { 0.0 } else { best }
}
