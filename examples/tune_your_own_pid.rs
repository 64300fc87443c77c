//! Tunes a PID for your own plant: a mass-spring-damper written here (it
//! implements `ddmr::kinematics::Plant`) behind an actuator with a
//! first-order lag, which makes high gains oscillate. The cost is the integral of squared error (ISE) of a unit step
//! response; it states its dimension (Kp, Ki, Kd) with `WithDim`, and two
//! optimizers from the registry (`ddmr::metaheuristics::by_name`: PSO and the paper's
//! HBPO) minimise it with the same seed and budget.
//!
//! Run with `cargo run --release --example tune_your_own_pid`.
//! `benches/tune_your_own_pid.rs` times the same cost and one PSO run.

use ddmr::metaheuristics::{Bounds, Budget, WithDim, by_name};
use ddmr::prelude::*;

#[path = "support/spring_pid.rs"]
mod spring_pid;
use spring_pid::{DT, HORIZON, MassSpringDamper, step_response_ise};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plant = MassSpringDamper {
        mass: 1.0,
        damping: 0.5,
        stiffness: 2.0,
        actuator_lag: 0.2,
    };
    let cost = WithDim::new(3, |gains: &[f64]| step_response_ise(&plant, gains));
    // Kp, Ki, Kd. Pure ISE keeps rewarding derivative action: the box is what
    // bounds Kd (it ends on its upper bound), while Kp and Ki land inside.
    let bounds = Bounds::new(vec![0.0, 0.0, 0.0], vec![100.0, 50.0, 20.0])?;
    let budget = Budget::new(30, 60)?;
    println!(
        "plant: m = {} kg, c = {} N s/m, k = {} N/m, actuator lag {} s; unit step, {HORIZON} s at dt = {DT} s",
        plant.mass, plant.damping, plant.stiffness, plant.actuator_lag
    );
    println!(
        "hand-picked gains [10, 5, 3]: ISE {:.5}",
        step_response_ise(&plant, &[10.0, 5.0, 3.0])
    );
    for name in ["PSO", "HBPO"] {
        let optimizer = by_name(name).ok_or("optimizer not registered")?.optimizer();
        let start = std::time::Instant::now();
        let result = optimizer.minimize(&cost, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(2024))?;
        let g = &result.best_position;
        println!(
            "{name:>5}: Kp = {:7.3}, Ki = {:7.3}, Kd = {:6.3}, ISE {:.5} ({} iterations, {:.0} ms)",
            g[0],
            g[1],
            g[2],
            result.best_value,
            result.iterations(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
    Ok(())
}
