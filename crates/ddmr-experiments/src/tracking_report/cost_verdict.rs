//! The verdict on "HBPO tunes the PIDs better": each other optimizer's
//! final costs against HBPO's, by the Hodges-Lehmann shift's confidence
//! interval against the margin of practical equivalence declared in
//! docs/paper-reproduction.md ("Margin of practical equivalence").

use std::fmt::Write as _;

use ddmr_metaheuristics::{ShiftDecision, ShiftInterval, hodges_lehmann_shift};

use super::{algorithms, capitalise, list, runs_of};
use crate::summary::median;
use crate::table::fmt_sig;
use crate::tracking::{ControllerKind, TrackingRun, Trajectory, paper};

/// The declared margin of practical equivalence, relative to HBPO's median
/// final cost: two optimizers whose costs differ by less than this fraction
/// of it tune the PIDs equally well.
pub const EQUIVALENCE_MARGIN: f64 = 1e-4;

/// The confidence of the shift's two-sided interval: 90 %, so that "equivalent"
/// is the two one-sided tests at 5 % each and "better" or "worse" a
/// one-sided test at 5 %.
pub const EQUIVALENCE_CONFIDENCE: f64 = 0.90;

/// How HBPO's costs compare with another optimizer's.
fn compare(hbpo: &[f64], other: &[f64], margin: f64) -> (ShiftDecision, Option<ShiftInterval>) {
    let finite = |v: &[f64]| v.iter().copied().filter(|c| c.is_finite()).collect::<Vec<f64>>();
    match hodges_lehmann_shift(&finite(hbpo), &finite(other), EQUIVALENCE_CONFIDENCE) {
        Ok(s) => (s.decide(margin).unwrap_or(ShiftDecision::Inconclusive), Some(s)),
        Err(_) => (ShiftDecision::Inconclusive, None),
    }
}

/// The overall verdict from the four lists of optimizers HBPO is better
/// than, equivalent to, worse than, and undecided against.
fn overall(better: &[&str], equivalent: &[&str], worse: &[&str], undecided: &[&str]) -> &'static str {
    if !worse.is_empty() {
        "not supported by our data (another optimizer is better by more than the margin)"
    } else if equivalent.is_empty() && undecided.is_empty() {
        "supported"
    } else if !undecided.is_empty() {
        "inconclusive (the data do not decide within the margin against every optimizer)"
    } else if !better.is_empty() {
        "partly supported (better than some optimizers, equivalent within the margin to the others)"
    } else {
        "not supported: a tie (equivalent within the margin to every other optimizer)"
    }
}

/// The verdict line on "HBPO tunes the PIDs better" for `t`, or nothing
/// when HBPO has no finite median.
pub(super) fn tunes_better_line(runs: &[TrackingRun], t: Trajectory) -> Option<String> {
    let hypothesis = paper::HYPOTHESIS;
    let costs = |a: &str| -> Vec<f64> { runs_of(runs, t, ControllerKind::Pid, a).map(|r| r.cost).collect() };
    let algorithms = algorithms(runs);
    let medians: Vec<(&str, f64)> = algorithms.iter().map(|a| (*a, median(&costs(a)))).collect();
    let hbpo = medians.iter().find(|m| m.0 == hypothesis)?.1;
    if !hbpo.is_finite() {
        return None;
    }
    let best = medians
        .iter()
        .filter(|m| m.1.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1));
    let margin = EQUIVALENCE_MARGIN * hbpo.abs();
    let hb = costs(hypothesis);
    let (mut better, mut equivalent, mut worse, mut undecided) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut shifts = Vec::new();
    for (a, _) in medians.iter().filter(|m| m.0 != hypothesis) {
        let (decision, shift) = compare(&hb, &costs(a), margin);
        match decision {
            ShiftDecision::Lower => better.push(*a),
            ShiftDecision::Equivalent => equivalent.push(*a),
            ShiftDecision::Higher => worse.push(*a),
            _ => undecided.push(*a),
        }
        shifts.push(match shift {
            Some(s) => format!(
                "{a} {} [{}, {}]",
                fmt_sig(s.estimate, 3),
                fmt_sig(s.lower, 3),
                fmt_sig(s.upper, 3)
            ),
            None => format!("{a} —"),
        });
    }
    let verdict = overall(&better, &equivalent, &worse, &undecided);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "- **{}: \"HBPO tunes the PIDs better\" — {verdict}.** Median cost HBPO {}; lowest median: {} ({}). \
         Margin of practical equivalence ±{} ({:e} of HBPO's median); HBPO better than: {}; equivalent to: {}; \
         worse than: {}; inconclusive against: {}. Shift of HBPO's costs (Hodges-Lehmann, {:.0} % interval): {}.",
        capitalise(t.slug()),
        fmt_sig(hbpo, 6),
        best.map_or("—", |b| b.0),
        best.map_or("—".to_string(), |b| fmt_sig(b.1, 6)),
        fmt_sig(margin, 3),
        EQUIVALENCE_MARGIN,
        list(&better),
        list(&equivalent),
        list(&worse),
        list(&undecided),
        100.0 * EQUIVALENCE_CONFIDENCE,
        shifts.join("; ")
    );
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overall_verdicts_follow_the_declared_rule() {
        assert_eq!(overall(&["A", "B"], &[], &[], &[]), "supported");
        assert!(overall(&["A"], &[], &["B"], &[]).starts_with("not supported by our data"));
        assert!(overall(&["A"], &["B"], &[], &[]).starts_with("partly supported"));
        assert!(overall(&[], &["A", "B"], &[], &[]).contains("a tie"));
        assert!(overall(&["A"], &["B"], &[], &["C"]).starts_with("inconclusive"));
    }

    #[test]
    fn medians_a_seventh_digit_apart_are_equivalent() {
        // Two optimizers ending within 1e-7 relative of each other, with
        // spreads of 1e-8: a tie under the 1e-4 margin, whichever is lower.
        let base = 1.526_759_04;
        let a: Vec<f64> = (0..10).map(|i| base + 1e-8 * f64::from(i)).collect();
        let b: Vec<f64> = (0..10).map(|i| base + 2.8e-6 + 1e-8 * f64::from(i)).collect();
        let (d, s) = compare(&a, &b, EQUIVALENCE_MARGIN * base);
        assert_eq!(d, ShiftDecision::Equivalent, "{s:?}");
        // A difference of 1 % with the same spreads is a real one.
        let c: Vec<f64> = b.iter().map(|v| v * 1.01).collect();
        assert_eq!(compare(&a, &c, EQUIVALENCE_MARGIN * base).0, ShiftDecision::Lower);
        assert_eq!(compare(&c, &a, EQUIVALENCE_MARGIN * base).0, ShiftDecision::Higher);
        // Three runs each are too few for a 90 % interval inside the margin
        // when the spread is wide.
        let wide_a = [1.0, 1.5, 2.0];
        let wide_b = [1.2, 1.4, 2.1];
        assert_eq!(compare(&wide_a, &wide_b, 1e-4).0, ShiftDecision::Inconclusive);
    }
}
