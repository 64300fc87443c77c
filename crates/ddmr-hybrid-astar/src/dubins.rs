//! Dubins curves: the shortest forward-only paths of a car of turning radius
//! `R` (Dubins, "On curves of minimal length with a constraint on average
//! curvature ...", Amer. J. Math. 79(3), 1957).
//!
//! A shortest path is one of six words: `LSL`, `LSR`, `RSL`, `RSR` (arc,
//! straight, arc) or `LRL`, `RLR` (three arcs). Each is solved in closed form
//! from the circle centres in the start's frame scaled to a unit radius; the
//! right-handed words are the reflections of the left-handed ones. Arcs lie
//! in [0, 2 pi); for the three-arc words both roots of the middle arc are
//! tried. The API has the same shape as [`reeds_shepp`](crate::reeds_shepp).
//!
//! ```
//! use ddmr::kinematics::{Direction, Pose2};
//! use ddmr::hybrid_astar::dubins;
//! # fn main() -> Result<(), ddmr::hybrid_astar::HybridAStarError> {
//! // Turning round to face back: a forward-only car needs a loop.
//! let start = Pose2::new(0.0, 0.0, 0.0);
//! let goal = Pose2::new(0.0, 0.0, std::f64::consts::PI);
//! let path = dubins::shortest_path(start, goal, 1.0).expect("valid input");
//! assert!(path.length() > std::f64::consts::PI);
//! assert_eq!(path.sample(0.1)?.last(), Some(&goal));
//! # Ok(()) }
//! ```

use core::f64::consts::TAU;

use ddmr_kinematics::{Direction, Pose2};

use crate::curve::{CurvePath, SIGN_EPS, Segment, SegmentKind, polar, scaled_length, unit_problem};

/// One of the six Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, straight, right.
    Rsr,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

impl DubinsWord {
    /// The number of words.
    pub const COUNT: usize = 6;

    /// Every word, each once.
    pub const ALL: [DubinsWord; 6] = [Self::Lsl, Self::Lsr, Self::Rsl, Self::Rsr, Self::Rlr, Self::Lrl];

    /// The word's name, e.g. `"LSR"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Lsl => "LSL",
            Self::Lsr => "LSR",
            Self::Rsl => "RSL",
            Self::Rsr => "RSR",
            Self::Rlr => "RLR",
            Self::Lrl => "LRL",
        }
    }

    /// The steering of the three segments.
    #[must_use]
    pub fn pattern(self) -> [SegmentKind; 3] {
        use SegmentKind::{Left as L, Right as R, Straight as S};
        match self {
            Self::Lsl => [L, S, L],
            Self::Lsr => [L, S, R],
            Self::Rsl => [R, S, L],
            Self::Rsr => [R, S, R],
            Self::Rlr => [R, L, R],
            Self::Lrl => [L, R, L],
        }
    }

    /// The left-handed word this one reflects, if it is right-handed.
    fn unreflected(self) -> (Self, bool) {
        match self {
            Self::Rsr => (Self::Lsl, true),
            Self::Rsl => (Self::Lsr, true),
            Self::Rlr => (Self::Lrl, true),
            w => (w, false),
        }
    }
}

impl core::fmt::Display for DubinsWord {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A Dubins path between two poses: its [`DubinsWord`] and three forward
/// segments, in metres (accessors, evaluation and sampling on [`CurvePath`]).
pub type DubinsPath = CurvePath<DubinsWord>;

/// An angle wrapped into [0, 2 pi), with values within rounding of a full
/// turn taken as zero.
#[inline]
fn wrap_pos(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    if TAU - r < SIGN_EPS { 0.0 } else { r }
}

/// Unit-radius segment lengths of a left-handed word (`LSL`, `LSR` or `LRL`)
/// from the origin to `(x, y, phi)`.
#[inline]
fn solve_left(word: DubinsWord, x: f64, y: f64, phi: f64, s: f64, c: f64) -> Option<[f64; 3]> {
    match word {
        DubinsWord::Lsl => {
            // Both left centres, (0, 1) and the goal's; the straight joins them.
            let (u, t) = polar(x - s, y - 1.0 + c);
            let t = wrap_pos(t);
            Some([t, u, wrap_pos(phi - t)])
        }
        DubinsWord::Lsr => {
            // Inner tangent between the start's left and the goal's right circle.
            let (xi, eta) = (x + s, y - 1.0 - c);
            let rho2 = xi * xi + eta * eta;
            if rho2 < 4.0 {
                return None;
            }
            let u = (rho2 - 4.0).sqrt();
            let t = wrap_pos(libm::atan2(eta, xi) + libm::atan2(2.0f64, u));
            Some([t, u, wrap_pos(t - phi)])
        }
        DubinsWord::Lrl => {
            // Outer left centres 4 sin(u/2) apart, the middle (right) arc of
            // length u in (0, 2 pi); of the two roots keep the shorter path.
            let (rho, theta) = polar(x - s, y - 1.0 + c);
            if rho > 4.0 {
                return None;
            }
            let a = 2.0 * libm::asin((0.25 * rho).min(1.0));
            [a, TAU - a]
                .into_iter()
                .map(|u| {
                    let t = wrap_pos(theta + 0.5 * u);
                    [t, u, wrap_pos(phi - t + u)]
                })
                .min_by(|p, q| p.iter().sum::<f64>().total_cmp(&q.iter().sum::<f64>()))
        }
        _ => None,
    }
}

fn solve(word: DubinsWord, x: f64, y: f64, phi: f64) -> Option<[f64; 3]> {
    let (base, reflect) = word.unreflected();
    let (y, phi) = if reflect { (-y, -phi) } else { (y, phi) };
    let (s, c) = libm::sincos(phi);
    solve_left(base, x, y, phi, s, c)
}

fn build(word: DubinsWord, p: [f64; 3], start: Pose2, goal: Pose2, radius: f64) -> DubinsPath {
    let filler = Segment::from_parts(SegmentKind::Straight, Direction::Forward, 0.0);
    let mut segments = [filler; 5];
    for (i, kind) in word.pattern().into_iter().enumerate() {
        segments[i] = Segment::from_parts(kind, Direction::Forward, p[i].max(0.0) * radius);
    }
    DubinsPath::new(word, start, goal, radius, segments, 3)
}

/// The shortest Dubins path from `start` to `goal` for a turning radius in metres.
///
/// Returns `None` only for invalid input: a non-finite pose component, a
/// radius that is not a finite number greater than zero, poses more than
/// [`MAX_UNIT_DISTANCE`](crate::curve::MAX_UNIT_DISTANCE) radii apart, or a
/// path longer than [`MAX_CURVE_LENGTH`](crate::curve::MAX_CURVE_LENGTH)
/// (exactly when [`shortest_length`] is `None`; some word always connects
/// two poses).
#[must_use]
pub fn shortest_path(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<DubinsPath> {
    let (x, y, phi) = unit_problem(&start, &goal, turning_radius)?;
    DubinsWord::ALL
        .iter()
        .filter_map(|&w| solve(w, x, y, phi).map(|p| (w, p)))
        .min_by(|a, b| a.1.iter().sum::<f64>().total_cmp(&b.1.iter().sum::<f64>()))
        .filter(|(_, p)| scaled_length(p.iter().sum::<f64>(), turning_radius).is_some())
        .map(|(w, p)| build(w, p, start, goal, turning_radius))
}

/// The length of the shortest Dubins path in metres, without building it; `None` for invalid input.
#[must_use]
pub fn shortest_length(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<f64> {
    let (x, y, phi) = unit_problem(&start, &goal, turning_radius)?;
    scaled_length(unit_shortest_length(x, y, phi), turning_radius)
}

/// The shortest length for the unit-radius problem from the origin to `(x, y, phi)`.
pub(crate) fn unit_shortest_length(x: f64, y: f64, phi: f64) -> f64 {
    DubinsWord::ALL
        .iter()
        .filter_map(|&w| solve(w, x, y, phi))
        .map(|p| p.iter().sum::<f64>())
        .fold(f64::INFINITY, f64::min)
}

/// The path of one given word, if it connects the two poses (and the input is valid).
#[must_use]
pub fn path_for_word(start: Pose2, goal: Pose2, turning_radius: f64, word: DubinsWord) -> Option<DubinsPath> {
    let (x, y, phi) = unit_problem(&start, &goal, turning_radius)?;
    solve(word, x, y, phi)
        .filter(|p| scaled_length(p.iter().sum::<f64>(), turning_radius).is_some())
        .map(|p| build(word, p, start, goal, turning_radius))
}

/// Every word that connects the two poses, as paths; empty for invalid input.
#[must_use]
pub fn all_paths(start: Pose2, goal: Pose2, turning_radius: f64) -> Vec<DubinsPath> {
    DubinsWord::ALL
        .iter()
        .filter_map(|&w| path_for_word(start, goal, turning_radius, w))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use core::f64::consts::PI;

    #[test]
    fn straight_ahead() {
        let p = shortest_path(Pose2::default(), Pose2::new(7.0, 0.0, 0.0), 2.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 7.0, epsilon = 1e-12);
    }

    #[test]
    fn goal_behind_needs_two_half_turns_or_more() {
        // Straight behind with the same heading: at least a full circle of turning.
        let r = 1.5;
        let p = shortest_path(Pose2::default(), Pose2::new(-1.0, 0.0, 0.0), r).expect("valid");
        assert!(p.length() >= 2.0 * PI * r - 1e-9, "{}", p.length());
    }

    #[test]
    fn quarter_circle() {
        let p = shortest_path(Pose2::default(), Pose2::new(1.0, 1.0, PI / 2.0), 1.0).expect("valid");
        assert_abs_diff_eq!(p.length(), PI / 2.0, epsilon = 1e-9);
        assert_eq!(p.word().pattern()[0], SegmentKind::Left);
    }

    #[test]
    fn invalid_input() {
        let a = Pose2::default();
        assert!(shortest_path(a, a, 0.0).is_none());
        assert!(shortest_path(a, Pose2::new(f64::NAN, 0.0, 0.0), 1.0).is_none());
        assert!(shortest_length(a, a, -3.0).is_none());
        assert!(all_paths(a, a, f64::NAN).is_empty());
    }
}
