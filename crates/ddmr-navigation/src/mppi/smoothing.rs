//! Savitzky-Golay smoothing of the optimised sequence: a least-squares
//! quadratic over a 9-point window (Savitzky and Golay, "Smoothing and
//! differentiation of data by simplified least squares procedures",
//! Analytical Chemistry 36, 1964), the window padded at the front with the
//! commands applied before and at the back with the sequence's last value.

/// Half the window.
pub(crate) const HALF: usize = 4;

/// The convolution weights of the quadratic (and cubic) fit at the centre
/// of a 9-point window, over their sum 231.
const WEIGHTS: [f64; 2 * HALF + 1] = [-21.0, 14.0, 39.0, 54.0, 59.0, 54.0, 39.0, 14.0, -21.0];

/// Smooths `seq` in place. `history` holds the last [`HALF`] values applied
/// before the sequence, oldest first.
pub(crate) fn savitzky_golay(seq: &mut [f64], history: &[f64; HALF]) {
    let n = seq.len();
    if n == 0 {
        return;
    }
    let mut padded = Vec::with_capacity(n + 2 * HALF);
    padded.extend_from_slice(history);
    padded.extend_from_slice(seq);
    let last = seq[n - 1];
    padded.extend(core::iter::repeat_n(last, HALF));
    for (k, out) in seq.iter_mut().enumerate() {
        let window = &padded[k..k + 2 * HALF + 1];
        *out = window.iter().zip(WEIGHTS).fold(0.0, |acc, (x, w)| acc + w * x) / 231.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quadratic through the history and the sequence's interior is kept
    /// (the filter is exact for polynomials of degree 3), a constant too.
    #[test]
    fn polynomials_up_to_degree_three_pass_unchanged() {
        let f = |k: f64| 0.3 - 0.02 * k + 0.004 * k * k - 0.0001 * k * k * k;
        let history = [f(-4.0), f(-3.0), f(-2.0), f(-1.0)];
        let mut seq: Vec<f64> = (0..20).map(|k| f(f64::from(k))).collect();
        let original = seq.clone();
        savitzky_golay(&mut seq, &history);
        // Away from the end (padded with a constant) the fit is exact.
        for k in 0..20 - HALF {
            assert!((seq[k] - original[k]).abs() < 1e-12, "{k}: {} {}", seq[k], original[k]);
        }
        let mut flat = vec![0.7; 10];
        savitzky_golay(&mut flat, &[0.7; HALF]);
        for x in flat {
            assert!((x - 0.7).abs() < 1e-15);
        }
        // Alternating noise of amplitude 1 shrinks to 1/231 * |sum of signed weights|.
        let mut zigzag: Vec<f64> = (0..20).map(|k| if k % 2 == 0 { 1.0 } else { -1.0 }).collect();
        savitzky_golay(&mut zigzag, &[1.0, -1.0, 1.0, -1.0]);
        let expected = WEIGHTS
            .iter()
            .enumerate()
            .map(|(j, w)| if j % 2 == 0 { *w } else { -*w })
            .sum::<f64>()
            / 231.0;
        assert!((zigzag[6].abs() - expected.abs()).abs() < 1e-12);
        assert!(zigzag[6].abs() < 0.6);
    }
}
