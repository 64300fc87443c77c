//! The cost functions allocate nothing per evaluation, counted by an
//! instrumented global allocator.
//!
//! The allocator counts every thread, so this file runs without libtest's
//! harness (`harness = false` in Cargo.toml): under the harness the main
//! thread books the running test in a map while the test thread may already
//! be counting, and CI once saw those four allocations as the test's.

use ddmr_kinematics::DiffDrive;
use ddmr_pid_control::{Circle, Infinity, KanayamaCost, SimConfig, TrackingCost};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use std::process::ExitCode;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn cost_evaluation_does_not_allocate() -> Result<(), String> {
    let robot = DiffDrive::default()
        .with_max_wheel_speed(40.0)
        .map_err(|e| e.to_string())?;
    let config = SimConfig::default();
    let circle = TrackingCost::new(robot, &Circle::paper(), &config).map_err(|e| e.to_string())?;
    let infinity = TrackingCost::new(robot, &Infinity::paper(), &config).map_err(|e| e.to_string())?;
    let kanayama = KanayamaCost::new(robot, &Circle::paper(), &config).map_err(|e| e.to_string())?;
    let gains = [3.0, 1.0, 0.2, 8.0, 0.5, 0.2];
    let region = Region::new(GLOBAL);
    let a = circle.evaluate(&gains);
    let b = infinity.evaluate(&gains);
    let c = kanayama.evaluate(&[2.0, 25.0, 10.0]);
    let d = circle.evaluate(&[f64::NAN; 6]);
    let stats = region.change();
    if stats.allocations != 0 || stats.reallocations != 0 {
        return Err(format!("evaluation allocated: {stats:?}"));
    }
    if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_infinite()) {
        return Err(format!("unexpected costs {a} {b} {c} {d}"));
    }
    Ok(())
}

fn main() -> ExitCode {
    match cost_evaluation_does_not_allocate() {
        Ok(()) => {
            println!("test cost_evaluation_does_not_allocate ... ok");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("test cost_evaluation_does_not_allocate ... FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}
