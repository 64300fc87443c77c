//! The user-written plant and cost of `examples/tune_your_own_pid.rs`,
//! shared with `benches/tune_your_own_pid.rs` (both include this file with
//! `#[path]`, as a bench cannot use an example's items). Not an example of
//! its own: cargo only builds `examples/*.rs` and `examples/*/main.rs`.

use ddmr::prelude::*;

/// The example's plant: m x'' + c x' + k x = f, where the actuator force f follows the
/// command u with a first-order lag: tau f' = u - f.
pub struct MassSpringDamper {
    pub mass: f64,
    pub damping: f64,
    pub stiffness: f64,
    pub actuator_lag: f64,
}

/// Position (m), velocity (m/s) and actuator force (N).
#[derive(Clone, Copy, Default)]
pub struct State {
    pub x: f64,
    pub v: f64,
    pub force: f64,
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

pub const DT: f64 = 0.01;
pub const HORIZON: f64 = 5.0;
/// ISE of the response to a unit step in the set point, for gains `[Kp, Ki, Kd]`
/// (derivative on the measurement, so the step gives no derivative kick).
/// An unstable loop just gives a large (or infinite) cost, which the
/// optimizers treat as bad.
pub fn step_response_ise(plant: &MassSpringDamper, gains: &[f64]) -> f64 {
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
