//! Reeds-Shepp curves: the shortest paths of a car of turning radius `R`
//! that drives both forward and in reverse (Reeds and Shepp, "Optimal paths
//! for a car that goes both forwards and backwards", Pacific J. Math. 145(2),
//! 1990).
//!
//! Reeds and Shepp show that a shortest path is one of 48 *words* made of at
//! most five segments (arcs `L`/`R` of radius `R`, straight lines `S`), each
//! driven forward (`+`) or in reverse (`-`), with cusps (`|`) where the gear
//! changes. The words fall into five families, each obtained from a few base
//! words by three symmetries: *time-flip* (every gear reversed, which mirrors
//! the goal across the start's lateral axis), *reflection* (left and right
//! swapped, mirroring across the heading axis) and *backwards* (the segments
//! in reverse order). The base words, solved in closed form in the start's
//! frame scaled to a unit radius (paper section 8, formulas 8.1 to 8.11,
//! re-derived here from the circle centres and checked against OMPL), are:
//!
//! | family | base words | words |
//! |---|---|---|
//! | CSC | `L+S+L+` (8.1), `L+S+R+` (8.2) | 8 |
//! | CCC | `L+R-L+` (C\|C\|C), `L+R-L-` (C\|CC, 8.3/8.4) and its backwards `L-R-L+` (CC\|C) | 12 |
//! | CCCC | `L+R+L-R-` (CCu\|CuC, 8.7), `L+R-L-R+` (C\|CuCu\|C, 8.8) | 8 |
//! | CCSC | `L+R-S-L-`, `L+R-S-R-` (C\|C(pi/2)SC, 8.9/8.10) and their backwards (CSC(pi/2)\|C) | 16 |
//! | CCSCC | `L+R-S-L-R+` (C\|C(pi/2)SC(pi/2)\|C, 8.11) | 4 |
//!
//! [`shortest_path`] tries every word and keeps the shortest;
//! [`shortest_length`] does the same without building the path (the
//! Hybrid A* heuristic calls it once per node).
//!
//! ```
//! use ddmr::kinematics::Pose2;
//! use ddmr::hybrid_astar::reeds_shepp;
//! # fn main() -> Result<(), ddmr::hybrid_astar::HybridAStarError> {
//! // Parallel parking: one metre to the left, same heading, radius 1 m.
//! let start = Pose2::new(0.0, 0.0, 0.0);
//! let goal = Pose2::new(0.0, 1.0, 0.0);
//! let path = reeds_shepp::shortest_path(start, goal, 1.0).expect("valid input");
//! assert!(path.length() >= 1.0);
//! let poses = path.sample(0.05)?;
//! assert_eq!(poses.last(), Some(&goal));
//! println!("{} of length {:.3} m", path.word().name(), path.length());
//! # Ok(()) }
//! ```

mod formulas;
mod words;

use ddmr_kinematics::{Direction, Pose2};

use crate::curve::{CurvePath, Segment, SegmentKind, scaled_length, unit_problem};
use formulas::search;
pub use words::{Family, Word};

/// A Reeds-Shepp path between two poses: its [`Word`] and its segments, in
/// metres (accessors, evaluation and sampling on [`CurvePath`]).
pub type ReedsSheppPath = CurvePath<Word>;
fn build(word: Word, params: &[f64], start: Pose2, goal: Pose2, radius: f64) -> ReedsSheppPath {
    let (pattern, _) = word.pattern_array();
    let mut segments = [Segment::from_parts(SegmentKind::Straight, Direction::Forward, 0.0); 5];
    for (i, (&p, &(kind, direction))) in params.iter().zip(pattern.iter()).enumerate() {
        // A value of the wrong sign can only be rounding noise around zero
        // (the solvers reject anything larger).
        let length = if p * direction.sign() >= 0.0 {
            p.abs() * radius
        } else {
            0.0
        };
        segments[i] = Segment::from_parts(kind, direction, length);
    }
    ReedsSheppPath::new(word, start, goal, radius, segments, params.len())
}

fn total(params: &[f64]) -> f64 {
    params.iter().map(|v| v.abs()).sum()
}

/// The shortest Reeds-Shepp path from `start` to `goal` for a turning radius in metres.
///
/// Returns `None` only for invalid input: a non-finite pose component, a
/// radius that is not a finite number greater than zero, poses more than
/// [`MAX_UNIT_DISTANCE`](crate::curve::MAX_UNIT_DISTANCE) radii apart, or a
/// path longer than [`MAX_CURVE_LENGTH`](crate::curve::MAX_CURVE_LENGTH)
/// (exactly when [`shortest_length`] is `None`). Ties between words are
/// broken by the word order of [`Word::all`].
#[must_use]
pub fn shortest_path(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<ReedsSheppPath> {
    let (x, y, phi) = unit_problem(&start, &goal, turning_radius)?;
    let mut best: Option<(f64, Word, [f64; 5], usize)> = None;
    search(x, y, phi, |word, p| {
        let len = total(p);
        if best.is_none_or(|(b, ..)| len < b) {
            let mut arr = [0.0; 5];
            arr[..p.len()].copy_from_slice(p);
            best = Some((len, word, arr, p.len()));
        }
        best.map_or(f64::INFINITY, |(b, ..)| b)
    });
    let (len, word, p, n) = best?;
    scaled_length(len, turning_radius)?;
    Some(build(word, &p[..n], start, goal, turning_radius))
}

/// The length of the shortest Reeds-Shepp path, in metres, without building it.
///
/// `None` for invalid input, as [`shortest_path`].
#[must_use]
pub fn shortest_length(start: Pose2, goal: Pose2, turning_radius: f64) -> Option<f64> {
    let (x, y, phi) = unit_problem(&start, &goal, turning_radius)?;
    scaled_length(unit_shortest_length(x, y, phi), turning_radius)
}

/// The shortest length for the unit-radius problem from the origin to `(x, y, phi)`.
#[inline]
pub(crate) fn unit_shortest_length(x: f64, y: f64, phi: f64) -> f64 {
    let mut best = f64::INFINITY;
    search(x, y, phi, |_, p| {
        best = best.min(total(p));
        best
    });
    best
}

/// The path of one given word from `start` to `goal`, if that word connects them.
///
/// `None` also for invalid input, as [`shortest_path`].
#[must_use]
pub fn path_for_word(start: Pose2, goal: Pose2, turning_radius: f64, word: Word) -> Option<ReedsSheppPath> {
    all_paths(start, goal, turning_radius)
        .into_iter()
        .find(|p| p.word == word)
}

/// Every word that connects `start` to `goal`, each as a path (in the order of
/// [`Word::all`]); empty for invalid input.
#[must_use]
pub fn all_paths(start: Pose2, goal: Pose2, turning_radius: f64) -> Vec<ReedsSheppPath> {
    let Some((x, y, phi)) = unit_problem(&start, &goal, turning_radius) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    search(x, y, phi, |word, p| {
        if scaled_length(total(p), turning_radius).is_some() {
            out.push(build(word, p, start, goal, turning_radius));
        }
        f64::INFINITY
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::HybridAStarError;
    use approx::assert_abs_diff_eq;
    use core::f64::consts::PI;
    use ddmr_kinematics::{ParamError, validate::Expected};
    use std::collections::HashSet;

    fn pattern_name(word: Word) -> String {
        word.pattern()
            .iter()
            .flat_map(|(k, g)| [k.letter(), g.symbol()])
            .collect()
    }

    #[test]
    fn forty_eight_distinct_words_named_after_their_patterns() {
        let names: HashSet<String> = Word::all().map(pattern_name).collect();
        assert_eq!(names.len(), Word::COUNT);
        for w in Word::all() {
            assert_eq!(w.name(), pattern_name(w), "word {}", w.0);
        }
        let count = |fam| Word::all().filter(|w| w.family() == fam).count();
        assert_eq!(count(Family::Csc), 8);
        assert_eq!(count(Family::Ccc), 12);
        assert_eq!(count(Family::Cccc), 8);
        assert_eq!(count(Family::Ccsc), 16);
        assert_eq!(count(Family::Ccscc), 4);
    }

    #[test]
    fn straight_ahead_is_a_straight_line() {
        let p = shortest_path(Pose2::default(), Pose2::new(5.0, 0.0, 0.0), 1.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 5.0, epsilon = 1e-12);
        assert_eq!(p.cusps(), 0);
    }

    #[test]
    fn straight_behind_is_a_reverse_line() {
        let p = shortest_path(Pose2::default(), Pose2::new(-3.0, 0.0, 0.0), 2.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 3.0, epsilon = 1e-12);
        assert!(
            p.segments()
                .iter()
                .all(|s| s.length() == 0.0 || s.direction() == Direction::Reverse)
        );
    }

    #[test]
    fn half_circle_to_the_left() {
        // Goal diametrically opposite on the left circle, heading reversed: pi R.
        let p = shortest_path(Pose2::default(), Pose2::new(0.0, 4.0, PI), 2.0).expect("valid");
        assert_abs_diff_eq!(p.length(), 2.0 * PI, epsilon = 1e-9);
    }

    #[test]
    fn same_pose_has_zero_length() {
        let a = Pose2::new(1.0, 2.0, 0.3);
        let p = shortest_path(a, a, 1.5).expect("valid");
        assert_abs_diff_eq!(p.length(), 0.0, epsilon = 1e-12);
        assert_eq!(p.sample(0.1).expect("valid step"), vec![a]);
    }

    #[test]
    fn invalid_input_gives_none_or_error() {
        let a = Pose2::default();
        let b = Pose2::new(1.0, 1.0, 1.0);
        assert!(shortest_path(a, b, 0.0).is_none());
        assert!(shortest_path(a, b, -1.0).is_none());
        assert!(shortest_path(a, b, f64::NAN).is_none());
        assert!(shortest_path(a, b, f64::INFINITY).is_none());
        assert!(shortest_path(Pose2::new(f64::NAN, 0.0, 0.0), b, 1.0).is_none());
        assert!(shortest_path(a, Pose2::new(0.0, f64::INFINITY, 0.0), 1.0).is_none());
        assert!(shortest_length(a, Pose2::new(0.0, 0.0, f64::NAN), 1.0).is_none());
        assert!(all_paths(a, b, -2.0).is_empty());
        let p = shortest_path(a, b, 1.0).expect("valid");
        assert!(matches!(
            p.sample(0.0),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            p.sample(-1.0),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Positive,
                ..
            }))
        ));
        assert!(matches!(
            p.sample(f64::NAN),
            Err(HybridAStarError::Param(ParamError {
                expected: Expected::Finite,
                ..
            }))
        ));
        assert!(matches!(p.sample(1e-300), Err(HybridAStarError::TooManySamples { .. })));
    }
}
