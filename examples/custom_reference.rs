//! Tracks your own reference trajectory: a square with rounded corners,
//! written here by implementing `ddmr::pid_control::Reference` (`sample`,
//! `duration`, `start_time`), driven at constant speed. One lap is tracked
//! in closed loop (`ddmr::pid_control::simulate`) by the paper's two-PID
//! `TrackingController` with hand-picked gains and by the `Kanayama`
//! feedforward tracker, both starting off the path; the RMS position errors
//! of both are printed.
//!
//! Run with `cargo run --release --example custom_reference`.

use std::f64::consts::{FRAC_PI_2, TAU};

use ddmr::kinematics::{DiffDrive, Pose2};
use ddmr::pid_control::{
    Kanayama, KanayamaGains, Reference, ReferenceSample, SimConfig, TrackingController, TrackingGains, simulate,
};

/// A square of straight sides `side` metres long joined by quarter circles
/// of radius `corner`, centred on the origin and driven counter-clockwise at
/// `speed` m/s, starting at the left end of the bottom side, heading +x.
struct RoundedSquare {
    side: f64,
    corner: f64,
    speed: f64,
    start: f64,
}

impl RoundedSquare {
    /// One side plus one corner, metres.
    fn quarter(&self) -> f64 {
        self.side + FRAC_PI_2 * self.corner
    }
}

impl Reference for RoundedSquare {
    fn sample(&self, t: f64) -> ReferenceSample {
        let (l, r, v) = (self.side, self.corner, self.speed);
        // Arc length along one lap; `rem_euclid` keeps every finite t valid
        // (before the start it runs the lap backwards in time).
        let s = ((t - self.start) * v).rem_euclid(4.0 * self.quarter());
        let k = (s / self.quarter()).floor().min(3.0);
        let u = s - k * self.quarter();
        // The bottom side and its corner, then turned by k quarter turns about the origin.
        let h = l / 2.0 + r;
        let (x, y, theta, omega) = if u < l {
            (-l / 2.0 + u, -h, 0.0, 0.0)
        } else {
            let phi = (u - l) / r;
            (l / 2.0 + r * libm::sin(phi), -l / 2.0 - r * libm::cos(phi), phi, v / r)
        };
        let (sin, cos) = libm::sincos(k * FRAC_PI_2);
        ReferenceSample {
            pose: Pose2::new(cos * x - sin * y, sin * x + cos * y, (theta + k * FRAC_PI_2) % TAU),
            v,
            omega,
            // Constant speed; the heading rate jumps where straights meet arcs.
            accel: 0.0,
            alpha: 0.0,
        }
    }

    /// One lap.
    fn duration(&self) -> Option<f64> {
        Some(4.0 * self.quarter() / self.speed)
    }

    fn start_time(&self) -> f64 {
        self.start
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let square = RoundedSquare {
        side: 2.0,
        corner: 0.4,
        speed: 0.2,
        start: 0.0,
    };
    let lap = square.duration().ok_or("no duration")?;
    // The paper's robot (r = 0.033 m, D = 0.105 m), wheels limited to 40 rad/s.
    let robot = DiffDrive::default().with_max_wheel_speed(40.0)?;
    // 0.2 m beside the start point, turned 0.3 rad away from the path.
    let p0 = square.sample(square.start_time()).pose;
    let config = SimConfig::default().with_initial_pose(Pose2::new(p0.x, p0.y - 0.2, p0.theta - 0.3))?;
    println!(
        "reference: {} m square, {} m corners, {} m/s, one lap in {lap:.1} s; robot starts 0.2 m off",
        square.side, square.corner, square.speed
    );

    // Hand-picked (not optimised) gains: [kp, ki, kd] of the distance loop, then of the heading loop.
    let mut pid = TrackingController::new(TrackingGains::new([3.0, 1.0, 0.2], [8.0, 0.5, 0.2]))?.with_drive(robot);
    let mut kanayama = Kanayama::new(KanayamaGains::default())?.with_drive(robot);
    let settle = 10.0;
    println!(
        "{:>20} {:>12} {:>22}",
        "controller",
        "RMS error",
        format!("RMS after {settle} s")
    );
    for (name, trace) in [
        ("TrackingController", simulate(&robot, &mut pid, &square, &config)?),
        ("Kanayama", simulate(&robot, &mut kanayama, &square, &config)?),
    ] {
        if trace.diverged() {
            return Err(format!("{name} diverged").into());
        }
        println!(
            "{name:>20} {:>10.4} m {:>20.4} m",
            trace.metrics().rms_position_error,
            trace.metrics_from(settle).rms_position_error
        );
    }
    println!(
        "(the paper's controller aims {} m ahead of the robot, so it trails the reference by about that)",
        pid.standoff()
    );
    Ok(())
}
