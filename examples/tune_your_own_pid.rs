//! Tunes a PID for your own plant: a mass-spring-damper written here (it
//! implements `ddmr::kinematics::Plant`) behind an actuator with a
//! first-order lag, which makes high gains oscillate. The cost is the integral of squared error (ISE) of a unit step
//! response; it states its dimension (Kp, Ki, Kd) with `WithDim`, and two
//! optimizers from the registry (`ddmr::optim::by_name`: PSO and the paper's
//! HBPO) minimise it with the same seed and budget.
//!
//! Run with `cargo run --release --example tune_your_own_pid`.
//! `benches/tune_your_own_pid.rs` times the same cost and one PSO run.

use ddmr::optim::{Bounds, Budget, WithDim, by_name};
use ddmr::prelude::*;

/// m x'' + c x' + k x = f, where the actuator force f follows the
/// command u with a first-order lag: tau f' = u - f.
struct MassSpringDamper {
    mass: f64,
    damping: f64,
    stiffness: f64,
    actuator_lag: f64,
}

/// Position (m), velocity (m/s) and actuator force (N).
#[derive(Clone, Copy, Default)]
struct State {
    x: f64,
    v: f64,
    force: f64,
}

impl Plant for MassSpringDamper {
    type State = State;
    /// The force command held over the step, N.
    type Input = f64;

    /// Semi-implicit Euler: actuator and velocity first, then position with the new velocity.
    fn step(&self, s: &State, command: &f64, dt: f64) -> State {
        let force = s.force + (command - s.force) * dt / self.actuator_lag;
        let a = (force - self.damping * s.v - self.stiffness * s.x) / self.mass;
        let v = s.v + a * dt;
        State {
            x: s.x + v * dt,
            v,
            force,
        }
    }
}

const DT: f64 = 0.01;
const HORIZON: f64 = 5.0;
/// ISE of the response to a unit step in the set point, for gains `[Kp, Ki, Kd]`
/// (derivative on the measurement, so the step gives no derivative kick).
/// An unstable loop just gives a large (or infinite) cost, which the
/// optimizers treat as bad.
fn step_response_ise(plant: &MassSpringDamper, gains: &[f64]) -> f64 {
    let (kp, ki, kd) = (gains[0], gains[1], gains[2]);
    let set_point = 1.0;
    let mut s = State::default();
    let mut integral = 0.0;
    let mut ise = 0.0;
    let steps = (HORIZON / DT).round() as usize;
    for _ in 0..steps {
        let e = set_point - s.x;
        integral += e * DT;
        let u = kp * e + ki * integral - kd * s.v;
        s = plant.step(&s, &u, DT);
        ise += e * e * DT;
    }
    ise
}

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
