//! Reeds-Shepp and Dubins curves: reference lengths from OMPL and invariants.

use crate::strategies;

use std::collections::HashSet;

use ddmr_hybrid_astar::{CurvePath, Direction, Segment, dubins, reeds_shepp};
use ddmr_kinematics::{Pose2, Twist, angle_diff, integrate_exact};
use proptest::prelude::*;
use strategies::{pose, pose_pair, radius, rigid_motion};

/// Drives the segments with the kinematics crate's exact integrator, independently of
/// the curve code's own chord formula.
fn drive(start: Pose2, segments: &[Segment], r: f64) -> Pose2 {
    segments.iter().fold(start, |p, s| {
        let v = s.direction().sign();
        let omega = s.kind().steer() * v / r;
        integrate_exact(&p, Twist::new(v, omega), s.length())
    })
}

fn pose_err(a: &Pose2, b: &Pose2) -> f64 {
    a.distance(b).max(angle_diff(a.theta, b.theta).abs())
}

/// Rows of a reference CSV: start, goal, radius, length.
fn reference(file: &str) -> Vec<(Pose2, Pose2, f64, f64)> {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("read {path}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().expect("number")).collect();
            assert_eq!(v.len(), 8, "row {l}");
            (Pose2::new(v[0], v[1], v[2]), Pose2::new(v[3], v[4], v[5]), v[6], v[7])
        })
        .collect()
}

/// Every row of an OMPL reference file: `solve` gives OMPL's length and a
/// path whose segments drive to the goal; returns the paths.
fn matches_ompl<W: Copy + std::fmt::Display>(
    file: &str,
    solve: impl Fn(Pose2, Pose2, f64) -> Option<CurvePath<W>>,
) -> Vec<(Pose2, Pose2, f64, CurvePath<W>)> {
    let rows = reference(file);
    assert_eq!(rows.len(), 300);
    rows.into_iter()
        .enumerate()
        .map(|(i, (a, b, r, expected))| {
            let p = solve(a, b, r).expect("valid row");
            let tol = 1e-9 * expected.max(1.0);
            assert!(
                (p.length() - expected).abs() <= tol,
                "{file} row {i}: {} gives {} but OMPL {expected} ({a:?} -> {b:?}, R {r})",
                p.word(),
                p.length()
            );
            let end = drive(a, p.segments(), r);
            assert!(pose_err(&end, &b) < 1e-9, "{file} row {i}: ends at {end:?}, goal {b:?}");
            (a, b, r, p)
        })
        .collect()
}

#[test]
fn reeds_shepp_matches_ompl_lengths() {
    for (i, (a, b, r, p)) in matches_ompl("reeds_shepp.csv", reeds_shepp::shortest_path)
        .into_iter()
        .enumerate()
    {
        let fast = reeds_shepp::shortest_length(a, b, r).expect("valid row");
        assert!((fast - p.length()).abs() <= 1e-12 * p.length().max(1.0), "row {i}");
    }
}

#[test]
fn dubins_matches_ompl_lengths() {
    for (i, (a, b, r, p)) in matches_ompl("dubins.csv", dubins::shortest_path)
        .into_iter()
        .enumerate()
    {
        let fast = dubins::shortest_length(a, b, r).expect("valid row");
        assert!((fast - p.length()).abs() <= 1e-12 * p.length().max(1.0), "row {i}");
        assert_eq!(p.cusps(), 0, "row {i}");
    }
}

/// Every one of the 48 words solves some pose pair of a fixed grid, and every
/// solution, of every word, really ends at the goal.
#[test]
fn every_reeds_shepp_word_occurs_and_reaches_its_goal() {
    let mut seen = HashSet::new();
    let coords = [-3.0, -1.3, -0.4, 0.0, 0.5, 1.1, 2.2, 4.0];
    let headings = [-3.0, -2.0, -1.0, -0.3, 0.0, 0.4, 1.2, 2.1, 3.1];
    let start = Pose2::new(0.3, -0.2, 0.25);
    for &x in &coords {
        for &y in &coords {
            for &t in &headings {
                let goal = start.compose(&Pose2::new(x, y, t));
                let all = reeds_shepp::all_paths(start, goal, 1.0);
                assert!(!all.is_empty());
                for p in &all {
                    let end = drive(start, p.segments(), 1.0);
                    assert!(pose_err(&end, &goal) < 1e-9, "{} misses {goal:?}: {end:?}", p.word());
                    assert_eq!(p.segments().len(), p.word().pattern().len());
                    for (s, (k, g)) in p.segments().iter().zip(p.word().pattern()) {
                        assert_eq!(s.kind(), k);
                        assert_eq!(s.direction(), g);
                        assert!(s.length() >= 0.0);
                    }
                    seen.insert(p.word());
                }
            }
        }
    }
    assert_eq!(seen.len(), reeds_shepp::Word::COUNT, "words never solved: {:?}", {
        reeds_shepp::Word::all()
            .filter(|w| !seen.contains(w))
            .map(|w| w.name())
            .collect::<Vec<_>>()
    });
}

#[test]
fn every_dubins_word_occurs() {
    let mut seen = HashSet::new();
    for &x in &[-3.0, -0.5, 0.0, 0.7, 3.0] {
        for &y in &[-3.0, -0.5, 0.0, 0.7, 3.0] {
            for &t in &[-2.5, -1.0, 0.0, 1.0, 2.5] {
                let goal = Pose2::new(x, y, t);
                for p in dubins::all_paths(Pose2::default(), goal, 1.0) {
                    let end = drive(Pose2::default(), p.segments(), 1.0);
                    assert!(pose_err(&end, &goal) < 1e-9, "{} misses {goal:?}", p.word());
                    assert!(p.segments().iter().all(|s| s.direction() == Direction::Forward));
                    seen.insert(p.word());
                }
            }
        }
    }
    assert_eq!(seen.len(), dubins::DubinsWord::COUNT);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn rs_samples_start_and_end_at_the_poses((a, b) in pose_pair(), r in radius(), step in 0.05f64..1.0) {
        let p = reeds_shepp::shortest_path(a, b, r).expect("valid");
        let s = p.sample_detailed(step).expect("valid step");
        prop_assert_eq!(s[0].pose, a);
        prop_assert_eq!(s.last().map(|x| x.pose), Some(b));
        // The driven end (not snapped) also reaches the goal.
        prop_assert!(pose_err(&drive(a, p.segments(), r), &b) < 1e-9);
        prop_assert!(pose_err(&p.integrated_end(), &b) < 1e-9);
        // Spacing and curvature along the samples.
        for w in s.windows(2) {
            let ds = w[1].distance - w[0].distance;
            prop_assert!(ds <= step + 1e-9 && ds >= 0.0);
            prop_assert!(w[0].pose.distance(&w[1].pose) <= ds + 1e-9);
            let dth = angle_diff(w[1].pose.theta, w[0].pose.theta).abs();
            prop_assert!(dth <= ds / r + 1e-9, "turns {dth} over {ds} with R {r}");
        }
        prop_assert!((s.last().map_or(0.0, |x| x.distance) - p.length()).abs() < 1e-9);
    }

    #[test]
    fn rs_length_at_least_euclidean((a, b) in pose_pair(), r in radius()) {
        let len = reeds_shepp::shortest_length(a, b, r).expect("valid");
        prop_assert!(len >= a.distance(&b) - 1e-9);
    }

    #[test]
    fn rs_length_is_symmetric((a, b) in pose_pair(), r in radius()) {
        let ab = reeds_shepp::shortest_length(a, b, r).expect("valid");
        let ba = reeds_shepp::shortest_length(b, a, r).expect("valid");
        prop_assert!((ab - ba).abs() <= 1e-9 * ab.max(1.0), "{ab} vs {ba}");
    }

    #[test]
    fn rs_length_is_invariant_under_rigid_motion((a, b) in pose_pair(), r in radius(), m in rigid_motion()) {
        let before = reeds_shepp::shortest_length(a, b, r).expect("valid");
        let after = reeds_shepp::shortest_length(m.compose(&a), m.compose(&b), r).expect("valid");
        prop_assert!((before - after).abs() <= 1e-9 * before.max(1.0), "{before} vs {after}");
    }

    #[test]
    fn rs_shortest_is_no_longer_than_any_word((a, b) in pose_pair(), r in radius()) {
        let best = reeds_shepp::shortest_path(a, b, r).expect("valid");
        for p in reeds_shepp::all_paths(a, b, r) {
            prop_assert!(pose_err(&drive(a, p.segments(), r), &b) < 1e-9, "{} misses", p.word());
            prop_assert!(best.length() <= p.length() + 1e-12, "{} shorter than {}", p.word(), best.word());
        }
    }

    /// Reeds-Shepp length is a metric: going through any intermediate pose is never shorter.
    #[test]
    fn rs_triangle_inequality((a, b) in pose_pair(), c in pose(), r in radius()) {
        let d = |p, q| reeds_shepp::shortest_length(p, q, r).expect("valid");
        prop_assert!(d(a, b) <= d(a, c) + d(c, b) + 1e-9);
    }

    #[test]
    fn rs_never_longer_than_dubins((a, b) in pose_pair(), r in radius()) {
        let rs = reeds_shepp::shortest_length(a, b, r).expect("valid");
        let db = dubins::shortest_length(a, b, r).expect("valid");
        prop_assert!(rs <= db + 1e-9, "{rs} vs {db}");
    }

    /// Scaling the whole problem (poses and radius) by k scales the length by k;
    /// for a pure rotation on the spot the positions stay put and only R scales.
    #[test]
    fn rs_length_scales_with_radius((a, b) in pose_pair(), r in radius(), k in 0.1f64..10.0, turn in -3.1f64..3.1) {
        let scale = |p: Pose2| Pose2::new(k * p.x, k * p.y, p.theta);
        let l1 = reeds_shepp::shortest_length(a, b, r).expect("valid");
        let lk = reeds_shepp::shortest_length(scale(a), scale(b), k * r).expect("valid");
        prop_assert!((lk - k * l1).abs() <= 1e-9 * lk.max(1.0), "{lk} vs {}", k * l1);
        let spin = Pose2::new(a.x, a.y, a.theta + turn);
        let s1 = reeds_shepp::shortest_length(a, spin, r).expect("valid");
        let sk = reeds_shepp::shortest_length(a, spin, k * r).expect("valid");
        prop_assert!((sk - k * s1).abs() <= 1e-9 * sk.max(1.0), "{sk} vs {}", k * s1);
    }

    #[test]
    fn dubins_samples_start_and_end_at_the_poses((a, b) in pose_pair(), r in radius(), step in 0.05f64..1.0) {
        let p = dubins::shortest_path(a, b, r).expect("valid");
        let s = p.sample_detailed(step).expect("valid step");
        prop_assert_eq!(s[0].pose, a);
        prop_assert_eq!(s.last().map(|x| x.pose), Some(b));
        prop_assert!(pose_err(&drive(a, p.segments(), r), &b) < 1e-9);
        for w in s.windows(2) {
            let ds = w[1].distance - w[0].distance;
            prop_assert!(ds <= step + 1e-9);
            prop_assert!(w[1].direction == Direction::Forward);
            let dth = angle_diff(w[1].pose.theta, w[0].pose.theta).abs();
            prop_assert!(dth <= ds / r + 1e-9);
        }
    }

    #[test]
    fn dubins_length_at_least_euclidean_and_invariant((a, b) in pose_pair(), r in radius(), m in rigid_motion()) {
        let len = dubins::shortest_length(a, b, r).expect("valid");
        prop_assert!(len >= a.distance(&b) - 1e-9);
        let moved = dubins::shortest_length(m.compose(&a), m.compose(&b), r).expect("valid");
        prop_assert!((len - moved).abs() <= 1e-9 * len.max(1.0), "{len} vs {moved}");
    }

    #[test]
    fn dubins_shortest_is_no_longer_than_any_word((a, b) in pose_pair(), r in radius()) {
        let best = dubins::shortest_path(a, b, r).expect("valid");
        for p in dubins::all_paths(a, b, r) {
            prop_assert!(pose_err(&drive(a, p.segments(), r), &b) < 1e-9, "{} misses", p.word());
            prop_assert!(best.length() <= p.length() + 1e-12);
        }
    }

    #[test]
    fn dubins_triangle_inequality((a, b) in pose_pair(), c in pose(), r in radius()) {
        let d = |p, q| dubins::shortest_length(p, q, r).expect("valid");
        prop_assert!(d(a, b) <= d(a, c) + d(c, b) + 1e-9);
    }

    #[test]
    fn dubins_length_scales_with_radius((a, b) in pose_pair(), r in radius(), k in 0.1f64..10.0, turn in -3.1f64..3.1) {
        let scale = |p: Pose2| Pose2::new(k * p.x, k * p.y, p.theta);
        let l1 = dubins::shortest_length(a, b, r).expect("valid");
        let lk = dubins::shortest_length(scale(a), scale(b), k * r).expect("valid");
        prop_assert!((lk - k * l1).abs() <= 1e-9 * lk.max(1.0));
        let spin = Pose2::new(a.x, a.y, a.theta + turn);
        let s1 = dubins::shortest_length(a, spin, r).expect("valid");
        let sk = dubins::shortest_length(a, spin, k * r).expect("valid");
        prop_assert!((sk - k * s1).abs() <= 1e-9 * sk.max(1.0));
    }
}
