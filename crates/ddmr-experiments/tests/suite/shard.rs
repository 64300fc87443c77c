//! `--shard K/N` and `--merge`: three shards merged equal one whole run
//! (apart from wall times), and files that do not belong together are
//! refused with an error that says why.

use std::sync::OnceLock;

use ddmr_experiments::ExperimentError;
use ddmr_experiments::planning::PlanningSetup;
use ddmr_experiments::report;
use ddmr_experiments::results::Results;
use ddmr_experiments::run::RunPlan;
use ddmr_experiments::setup_sweep::SweepScope;
use ddmr_experiments::shard::{MergeError, Shard, merge, merge_files};
use ddmr_experiments::tracking::{TrackingSetup, Trajectory};

/// A tiny set-up (debug-mode friendly): the step reference with two seeds of
/// a 6 x 3 budget (24 optimizer runs), world 1's fourth goal with BiRRT (two
/// seeds) and Hybrid A* (3 navigation runs).
fn tiny_plan() -> RunPlan {
    let mut tracking = TrackingSetup::quick(2);
    tracking.population = 6;
    tracking.iterations = 3;
    tracking.trajectories = vec![Trajectory::Step];
    let mut planning = PlanningSetup::paper(2);
    planning.worlds = vec![1];
    planning.planners = vec!["BiRrt".to_owned(), "HybridAStar".to_owned()];
    planning.goal_indices = vec![3];
    RunPlan {
        seeds: 2,
        quick: true,
        planning: Some(planning),
        // MPPI's thousand rollouts a cycle are too slow for a debug build.
        followers: None,
        tracking: Some(tracking),
        sweep: Some(SweepScope::quick(vec![Trajectory::Circle])),
        shard: Shard::WHOLE,
    }
}

/// The whole run and its three shards, computed once for all tests.
fn runs() -> &'static (Results, Vec<Results>) {
    static RUNS: OnceLock<(Results, Vec<Results>)> = OnceLock::new();
    RUNS.get_or_init(|| {
        let whole = tiny_plan().run().expect("whole run");
        let shards = (1..=3)
            .map(|k| {
                let plan = RunPlan {
                    shard: Shard::new(k, 3).expect("k/3"),
                    ..tiny_plan()
                };
                plan.run().expect("shard run")
            })
            .collect();
        (whole, shards)
    })
}

fn named(shards: &[Results], which: &[usize]) -> Vec<(String, Results)> {
    which
        .iter()
        .map(|&k| (format!("shard{k}/results.json"), shards[k - 1].clone()))
        .collect()
}

fn merge_err(files: Vec<(String, Results)>) -> MergeError {
    match merge(files) {
        Err(ExperimentError::Merge(e)) => e,
        other => panic!("expected a merge error, got {other:?}"),
    }
}

#[test]
fn three_shards_merge_to_the_whole_run() {
    let (whole, shards) = runs();
    assert_eq!((whole.tracking.len(), whole.planning.len()), (24, 3));
    assert_eq!(whole.shard, None);
    // Each shard ran a third of the jobs, and records which shard it is.
    // The sweep's quick subset for the circle: 12 cells, 4 per shard.
    assert_eq!(whole.setup_sweep.as_ref().map(|g| g.cells.len()), Some(12));
    for (k, s) in shards.iter().enumerate() {
        assert_eq!(s.shard, Some(Shard::new(k + 1, 3).unwrap()));
        let cells = s.setup_sweep.as_ref().map_or(0, |g| g.cells.len());
        assert_eq!(cells, 4, "shard {}", k + 1);
        assert_eq!(s.tracking.len(), 8, "shard {}", k + 1);
        assert_eq!(s.planning.len(), 1, "shard {}", k + 1);
    }
    // Through the files, in a scrambled order.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("shard-merge");
    let mut paths = Vec::new();
    for k in [3, 1, 2] {
        let d = dir.join(format!("shard{k}"));
        ddmr_experiments::results::write_file(&d, "results.json", &shards[k - 1].to_json().unwrap()).unwrap();
        paths.push(d.join("results.json"));
    }
    let merged = merge_files(&paths).expect("the three shards merge");
    assert_eq!(merged.shard, None);
    // Compared as results.json text: a sweep cell may hold a NaN metric
    // (written as "nan"), which `==` on the floats would call unequal.
    assert!(
        merged.without_wall_times().to_json().unwrap() == whole.without_wall_times().to_json().unwrap(),
        "merged shards differ from the whole run"
    );
    // REPORT.md is the same text once wall times are taken out of both
    // (with them, only the timing figures differ: they are measured anew).
    let a = report::render(&merged.without_wall_times()).unwrap();
    let b = report::render(&whole.without_wall_times()).unwrap();
    assert!(a == b, "REPORT.md of the merge differs from the whole run's");
}

#[test]
fn missing_duplicate_and_foreign_shards_are_refused() {
    let (whole, shards) = runs();
    assert_eq!(merge_err(Vec::new()), MergeError::NoFiles);
    assert_eq!(
        merge_err(named(shards, &[1, 3])),
        MergeError::MissingShards {
            missing: "2".into(),
            count: 3
        }
    );
    assert_eq!(
        merge_err(named(shards, &[1, 2, 1, 3])),
        MergeError::DuplicateShard {
            shard: Shard::new(1, 3).unwrap(),
            first: "shard1/results.json".into(),
            file: "shard1/results.json".into()
        }
    );
    let mut files = named(shards, &[1, 2, 3]);
    files.push(("whole.json".into(), whole.clone()));
    assert_eq!(
        merge_err(files),
        MergeError::NotAShard {
            file: "whole.json".into()
        }
    );
    let mut files = named(shards, &[1, 2, 3]);
    files[1].1.shard = Some(Shard::new(2, 4).unwrap());
    assert!(matches!(
        merge_err(files),
        MergeError::ShardCounts { file, .. } if file == "shard2/results.json"
    ));
}

#[test]
fn shards_of_other_set_ups_are_refused() {
    let (_, shards) = runs();
    let field_of = |edit: &dyn Fn(&mut Results)| {
        let mut files = named(shards, &[1, 2, 3]);
        edit(&mut files[2].1);
        match merge_err(files) {
            MergeError::Incompatible { field, first, file } => {
                assert_eq!(
                    (first.as_str(), file.as_str()),
                    ("shard1/results.json", "shard3/results.json")
                );
                field
            }
            other => panic!("expected Incompatible, got {other:?}"),
        }
    };
    assert_eq!(field_of(&|r| r.seeds = 30), "seeds");
    assert_eq!(field_of(&|r| r.quick = false), "quick");
    assert_eq!(field_of(&|r| r.version = "0.0.0".into()), "version");
    assert_eq!(
        field_of(&|r| {
            if let Some(s) = &mut r.tracking_setup {
                s.iterations = 4;
            }
        }),
        "tracking set-up"
    );
    assert_eq!(field_of(&|r| r.planning_setup = None), "planning set-up");
    assert_eq!(field_of(&|r| r.worlds.clear()), "worlds");
    assert_eq!(
        field_of(&|r| {
            if let Some(g) = &mut r.setup_sweep {
                g.scope.trajectories.push(Trajectory::Step);
            }
        }),
        "setup grid"
    );
}

#[test]
fn edited_runs_are_refused() {
    let (_, shards) = runs();
    // A run copied into a second shard.
    let mut files = named(shards, &[1, 2, 3]);
    let copied = files[0].1.tracking[0].clone();
    files[1].1.tracking.push(copied);
    assert!(matches!(
        merge_err(files),
        MergeError::DuplicateRun { first, file, .. }
            if first == "shard1/results.json" && file == "shard2/results.json"
    ));
    // A run removed.
    let mut files = named(shards, &[1, 2, 3]);
    files[2].1.planning.clear();
    assert!(matches!(merge_err(files), MergeError::MissingRun { run } if run.starts_with("planning")));
    // A sweep cell removed, and one copied into a second shard.
    let mut files = named(shards, &[1, 2, 3]);
    if let Some(g) = &mut files[1].1.setup_sweep {
        g.cells.pop();
    }
    assert!(matches!(merge_err(files), MergeError::MissingRun { run } if run.starts_with("setup grid cell")));
    let mut files = named(shards, &[1, 2, 3]);
    let copied = files[0].1.setup_sweep.as_ref().map(|g| g.cells[0].clone());
    if let (Some(g), Some(c)) = (&mut files[2].1.setup_sweep, copied) {
        g.cells.push(c);
    }
    assert!(matches!(merge_err(files), MergeError::DuplicateRun { run, .. } if run.starts_with("setup grid cell")));
    // A run the set-up does not make (seed 7 of 2).
    let mut files = named(shards, &[1, 2, 3]);
    files[0].1.tracking[0].seed = 7;
    assert!(matches!(
        merge_err(files),
        MergeError::UnexpectedRun { file, run } if file == "shard1/results.json" && run.contains('7')
    ));
}

#[test]
fn unreadable_files_are_named() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("shard-bad");
    ddmr_experiments::results::write_file(&dir, "bad.json", "{not json").unwrap();
    let bad = dir.join("bad.json");
    match merge_files(std::slice::from_ref(&bad)) {
        Err(e @ ExperimentError::JsonFile { .. }) => assert!(e.to_string().contains("bad.json"), "{e}"),
        other => panic!("expected JsonFile, got {other:?}"),
    }
    match merge_files(&[dir.join("absent.json")]) {
        Err(e @ ExperimentError::Io { .. }) => assert!(e.to_string().contains("absent.json"), "{e}"),
        other => panic!("expected Io, got {other:?}"),
    }
}
