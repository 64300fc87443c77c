//! Reproduces every table and figure of Hassan, Abed and Al-Hussaibi, "Path
//! Planning and Trajectory Tracking Control for Two-Wheel Mobile Robot":
//! Tables I and II with Figs. 3 to 6 (path planning in the two dynamic
//! worlds, RRT, BiRRT, Hybrid A* and our RRT*), and Tables III to VIII with
//! Figs. 11 to 29 (PID tracking of the step, circle and infinity references
//! tuned by PSO, FPA, CSA, SSA, BWOA and HBPO, with a Kanayama baseline),
//! over many seeds, with the paper's numbers beside ours and a verdict on
//! its claims.
//!
//! `cargo run --release --example paper -- [--out DIR] [--seeds N] [--quick]`
//! writes REPORT.md, results.json and the SVG figures to DIR (default
//! `target/paper`). `--shard K/N` runs one of N slices (results.json only) and
//! `--merge FILE...` joins the N results.json files into one report; `--help`
//! lists every option.

use ddmr_experiments::run::{Part, main_for};

fn main() -> std::process::ExitCode {
    main_for(&[
        Part::PathPlanning,
        Part::TrackingStep,
        Part::TrackingCircle,
        Part::TrackingInfinity,
    ])
}
