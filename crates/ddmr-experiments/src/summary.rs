//! Order statistics for reporting results over seeds: the workspace's one
//! [`Summary`] (from metaheuristics) and the tables' "median [q1, q3]" cell.

pub use ddmr_metaheuristics::{Summary, quantile};

use crate::table::fmt_sig;

/// The median of the finite values of `values` (NaN when none is finite).
pub fn median(values: &[f64]) -> f64 {
    Summary::of_finite(values).map_or(f64::NAN, |s| s.median)
}

/// A table cell: the median and interquartile range of the finite values
/// of `values` to `sig` significant digits (just the median for one value,
/// "—" for none), followed by " (k failed)" when `show_failures` and `k`
/// values are not finite.
pub fn med_iqr(values: &[f64], sig: usize, show_failures: bool) -> String {
    let Some(s) = Summary::of_finite(values) else {
        return "—".to_string();
    };
    let failures = values.len() - s.n;
    let fail = if show_failures && failures > 0 {
        format!(" ({failures} failed)")
    } else {
        String::new()
    };
    if s.n == 1 {
        return format!("{}{fail}", fmt_sig(s.median, sig));
    }
    format!(
        "{} [{}, {}]{fail}",
        fmt_sig(s.median, sig),
        fmt_sig(s.q1, sig),
        fmt_sig(s.q3, sig)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_leave_out_failures_and_count_them() {
        let v = [1.0, f64::INFINITY, 3.0, f64::NAN, 2.0, 4.0];
        // Finite values 1, 2, 3, 4: median 2.5, quartiles 1.75 and 3.25 (NumPy's).
        assert_eq!(med_iqr(&v, 3, true), "2.50 [1.75, 3.25] (2 failed)");
        assert_eq!(med_iqr(&v, 3, false), "2.50 [1.75, 3.25]");
        assert_eq!(med_iqr(&[7.0], 3, true), "7.00");
        assert_eq!(med_iqr(&[f64::NAN], 3, true), "—");
        assert!(median(&[f64::NAN]).is_nan());
        assert_eq!(median(&v), 2.5);
    }
}
