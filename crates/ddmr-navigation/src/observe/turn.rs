//! The turn rate of an observed point: how fast its filtered velocity's
//! direction changes between observations, smoothed, and the arc it
//! predicts.

use ddmr_occupancy_grid::{GridError, Interpolation, Keyframe, Point, Track, TrackEnd};

/// Below this estimated speed (m/s) a velocity's direction is noise: the
/// turn rate is not updated from it, and a slower obstacle is predicted on
/// a straight line.
pub const MIN_TURN_SPEED: f64 = 0.2;
/// The largest turn rate estimated, rad/s.
pub const MAX_TURN_RATE: f64 = 3.0;
/// The weight of a new turn-rate sample in the smoothed estimate.
const TURN_GAIN: f64 = 0.5;
/// How far ahead the arc runs, seconds, and the most it turns (radians);
/// after it the prediction goes on straight along the arc's last tangent.
const ARC_SPAN: f64 = 3.0;
const ARC_MAX_TURN: f64 = core::f64::consts::PI;
/// The arc's keyframe spacing, seconds: with linear interpolation between
/// them the chord strays at most `v w dt^2 / 8` from the arc (4.8 mm at
/// 1.9 m/s and 2 rad/s).
const ARC_STEP: f64 = 0.1;
/// Turn rates below this (rad/s) are predicted as straight lines.
const MIN_ARC_RATE: f64 = 1e-3;
/// How long the straight continuation after the arc runs, seconds: far
/// beyond any run.
const CONTINUATION: f64 = 1e5;

/// A point's smoothed turn rate and the last filtered velocity it was
/// computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnRate {
    rate: f64,
    velocity: Point,
    t: f64,
}

impl TurnRate {
    /// No turn yet, from the filtered velocity `velocity` at time `t`.
    pub fn new(velocity: Point, t: f64) -> Self {
        Self { rate: 0.0, velocity, t }
    }

    /// The smoothed turn rate, rad/s (counter-clockwise positive).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Takes the filtered velocity `velocity` at time `t`: the angle between
    /// it and the last one over the time between them, clamped to
    /// `±MAX_TURN_RATE` and blended into the estimate, when both speeds
    /// reach `MIN_TURN_SPEED`.
    pub fn update(&mut self, velocity: Point, t: f64) {
        let dt = t - self.t;
        let (a, b) = (self.velocity, velocity);
        let slow = a.coords.norm() < MIN_TURN_SPEED || b.coords.norm() < MIN_TURN_SPEED;
        if dt > 0.0 && !slow {
            let cross = a.x * b.y - a.y * b.x;
            let dot = a.x * b.x + a.y * b.y;
            let sample = (libm::atan2(cross, dot) / dt).clamp(-MAX_TURN_RATE, MAX_TURN_RATE);
            if sample.is_finite() {
                self.rate += TURN_GAIN * (sample - self.rate);
            }
        }
        self.velocity = velocity;
        self.t = t;
    }
}

/// A track that is at `p` at time `now` moving at `v` and turning at
/// `rate`: keyframes along the circular arc every `ARC_STEP` for up to
/// `ARC_SPAN` seconds or `ARC_MAX_TURN` radians, then straight on along the
/// last tangent; `None` for a turn rate too small to bend the line (or a
/// speed too low to have a direction), which the caller predicts straight,
/// and an error for times or coordinates beyond a track's range.
pub fn arc(p: Point, v: Point, rate: f64, now: f64) -> Option<Result<Track, GridError>> {
    let speed = v.coords.norm();
    if !(rate.abs() >= MIN_ARC_RATE && speed >= MIN_TURN_SPEED && rate.is_finite() && speed.is_finite()) {
        return None;
    }
    let span = ARC_SPAN.min(ARC_MAX_TURN / rate.abs());
    let steps = (span / ARC_STEP).ceil().max(1.0) as usize;
    let heading = libm::atan2(v.y, v.x);
    let r = speed / rate;
    let (s0, c0) = (libm::sin(heading), libm::cos(heading));
    let at = |tau: f64| {
        let a = heading + rate * tau;
        Point::new(p.x + r * (libm::sin(a) - s0), p.y - r * (libm::cos(a) - c0))
    };
    let mut keys: Vec<Keyframe> = (0..=steps)
        .map(|k| {
            let tau = span * k as f64 / steps as f64;
            let q = at(tau);
            Keyframe::new(now + tau, q.x, q.y)
        })
        .collect();
    let end = heading + rate * span;
    let last = at(span);
    keys.push(Keyframe::new(
        now + span + CONTINUATION,
        last.x + speed * libm::cos(end) * CONTINUATION,
        last.y + speed * libm::sin(end) * CONTINUATION,
    ));
    Some(Track::new(keys, Interpolation::Linear, TrackEnd::Stop))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point on a circle of radius `r` about the origin at turn rate `w`
    /// (counter-clockwise), at angle `w t`: position and velocity.
    fn circle(r: f64, w: f64, t: f64) -> (Point, Point) {
        let a = w * t;
        let (s, c) = (libm::sin(a), libm::cos(a));
        (Point::new(r * c, r * s), Point::new(-r * w * s, r * w * c))
    }

    #[test]
    fn the_turn_rate_of_a_circle_converges_to_its_rate() {
        // Exact velocities: each sample is w, and the blend halves the error
        // at every update (0.5^20 of it left).
        for w in [0.5, -1.2] {
            let mut turn = TurnRate::new(circle(2.0, w, 0.0).1, 0.0);
            for k in 1..=20 {
                let t = f64::from(k) * 0.1;
                turn.update(circle(2.0, w, t).1, t);
            }
            assert!((turn.rate() - w).abs() < 1e-5 * w.abs(), "{} vs {w}", turn.rate());
        }
    }

    #[test]
    fn slow_or_reversing_points_give_no_or_a_clamped_rate() {
        let mut turn = TurnRate::new(Point::new(0.1, 0.0), 0.0);
        turn.update(Point::new(0.0, 0.1), 0.1);
        assert_eq!(turn.rate(), 0.0, "below MIN_TURN_SPEED");
        // A quarter turn in 0.1 s is 15.7 rad/s: clamped before blending.
        let mut turn = TurnRate::new(Point::new(1.0, 0.0), 0.0);
        turn.update(Point::new(0.0, 1.0), 0.1);
        assert_eq!(turn.rate(), 0.5 * MAX_TURN_RATE);
        // The same time again: no update.
        turn.update(Point::new(-1.0, 0.0), 0.1);
        assert_eq!(turn.rate(), 0.5 * MAX_TURN_RATE);
    }

    #[test]
    fn the_arc_follows_the_circle_then_its_tangent() {
        let (r, w) = (2.0, 0.5);
        let now = 7.0;
        let (p, v) = circle(r, w, 0.0);
        let track = arc(p, v, w, now).unwrap().unwrap();
        // On the circle at the keyframes (every 0.1 s), within the chord's
        // sag v w dt^2 / 8 between them; speeds never above v.
        let speed = r * w;
        for k in 0..=300 {
            let tau = f64::from(k) * 0.01;
            let (truth, _) = circle(r, w, tau);
            let got = track.position_at(now + tau);
            let bound = if k % 10 == 0 {
                1e-12
            } else {
                speed * w * ARC_STEP * ARC_STEP / 8.0 + 1e-12
            };
            assert!((got - truth).norm() <= bound, "tau {tau}: {got:?} vs {truth:?}");
        }
        assert!(track.max_speed() <= speed * (1.0 + 1e-12));
        // After 3 s (1.5 rad of turn): straight on along the tangent there.
        let (end, tangent) = circle(r, w, 3.0);
        let later = track.position_at(now + 3.0 + 10.0);
        assert!((later - (end + tangent.coords * 10.0)).norm() < 1e-9, "{later:?}");
        // A fast turn stops after half a turn.
        let (pf, vf) = circle(r, 2.0, 0.0);
        let fast = arc(pf, vf, 2.0, now).unwrap().unwrap();
        let (half, _) = circle(r, 2.0, core::f64::consts::FRAC_PI_2);
        let got = fast.position_at(now + core::f64::consts::FRAC_PI_2);
        assert!((got - half).norm() < 1e-9, "{got:?} vs {half:?}");
        // Straight lines and slow points are left to the caller.
        assert!(arc(p, v, 1e-4, now).is_none());
        assert!(arc(p, Point::new(0.05, 0.0), 1.0, now).is_none());
        assert!(arc(p, v, f64::NAN, now).is_none());
    }
}
