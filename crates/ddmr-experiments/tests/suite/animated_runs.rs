//! The animated pages of the paper's report: one per (world, planner)
//! with a seed-0 run at the example goal, re-run to the recorded run.

use ddmr_experiments::animated_runs::{section, write_animated_runs};
use ddmr_experiments::planning::{PlanningSetup, run_planning, world_record};
use ddmr_experiments::results::Results;

#[test]
fn one_page_per_world_and_planner_matching_the_recorded_run() {
    let mut planning = PlanningSetup::paper(1);
    planning.worlds = vec![1];
    planning.planners = vec!["HybridAStar".to_owned()];
    planning.goal_indices = vec![0, 1];
    let results = Results {
        version: "test".into(),
        seeds: 1,
        quick: true,
        planning: run_planning(&planning, &()).expect("planning runs"),
        worlds: vec![world_record(1).expect("world 1")],
        planning_setup: Some(planning),
        ..Results::default()
    };
    let dir = std::env::temp_dir().join(format!("ddmr-animated-runs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let views = write_animated_runs(&dir, &results).expect("pages written");
    // Goal 1 is not world 1's example goal: one page.
    assert_eq!(views.len(), 1);
    let v = &views[0];
    assert_eq!(
        (v.world, v.planner.as_str(), v.file.as_str()),
        (1, "HybridAStar", "world1_run_hastar.html")
    );
    assert!(v.matches_results, "the re-run differs from the recorded run");
    let page = std::fs::read_to_string(dir.join(&v.file)).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.contains("World 1, goal (95, 90): HA* (seed 0)"));
    let md = section(&views);
    assert!(md.contains("## Animated runs") && md.contains("[HA*](world1_run_hastar.html)"));
    assert!(!md.contains("differs"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn without_a_planning_set_up_there_are_no_pages() {
    let dir = std::env::temp_dir().join("ddmr-animated-runs-none");
    assert!(write_animated_runs(&dir, &Results::default()).unwrap().is_empty());
    assert!(section(&[]).is_empty());
}
