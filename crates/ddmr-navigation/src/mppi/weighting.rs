//! The information-theoretic update: the control-cost term, softmax
//! weights at a temperature, and the weighted mean of the sampled twists.

/// Adds the control-cost term of Williams et al. (2017) as Nav2 writes it,
/// `gamma / std² x sum_k u_k (sampled_k - u_k)` per control, to every
/// rollout's cost (a zero standard deviation adds nothing for its
/// control). Arrays step-major as the samples. Compiled for the CPU's
/// widest lanes (the same bits in every version: nothing is fused).
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
pub(crate) fn add_control_cost(
    costs: &mut [f64],
    gamma: f64,
    (sv, sw): (f64, f64),
    (uv, uw): (&[f64], &[f64]),
    (v, w): (&[f64], &[f64]),
) {
    let batch = costs.len();
    for (std, u, sampled) in [(sv, uv, v), (sw, uw, w)] {
        if std <= 0.0 || gamma == 0.0 {
            continue;
        }
        let k = gamma / (std * std);
        for (row, &uk) in sampled.chunks_exact(batch).zip(u) {
            for (c, &s) in costs.iter_mut().zip(row) {
                *c += k * uk * (s - uk);
            }
        }
    }
}

/// Softmax weights of `costs` at `temperature` into `weights`:
/// `exp(-(c - min) / temperature)`, normalised to sum 1. Non-finite costs
/// get weight 0; if every cost is non-finite the weights are uniform.
pub(crate) fn softmax(costs: &[f64], temperature: f64, weights: &mut [f64]) {
    let min = costs
        .iter()
        .copied()
        .filter(|c| c.is_finite())
        .fold(f64::INFINITY, f64::min);
    if !min.is_finite() {
        weights.fill(1.0 / costs.len() as f64);
        return;
    }
    let mut sum = 0.0;
    for (w, &c) in weights.iter_mut().zip(costs) {
        *w = if c.is_finite() {
            libm::exp(-(c - min) / temperature)
        } else {
            0.0
        };
        sum += *w;
    }
    // The cheapest rollout has weight exp(0) = 1, so sum >= 1.
    for w in weights.iter_mut() {
        *w /= sum;
    }
}

/// Steps [`weighted_mean`] sums side by side.
const ROWS: usize = 8;

/// Rollouts [`row_sums`] reads of each step at a time.
const SPAN: usize = 4;

/// The sums `sum_i w_i x[l * batch + i]` of [`ROWS`] steps side by side,
/// each in the order of `i`: [`SPAN`] rollouts of every step are read at
/// once and their terms added one rollout after the other.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512dq+avx512vl+avx2+avx+fma", "x86_64+avx2+avx+fma"))]
fn row_sums(weights: &[f64], rows: &[f64]) -> [f64; ROWS] {
    let batch = weights.len();
    let mut acc = [0.0; ROWS];
    let whole = batch - batch % SPAN;
    for i in (0..whole).step_by(SPAN) {
        let mut block = [[0.0; ROWS]; SPAN];
        for (l, row) in rows.chunks_exact(batch).enumerate() {
            for (q, b) in block.iter_mut().enumerate() {
                b[l] = row[i + q];
            }
        }
        for (q, b) in block.iter().enumerate() {
            let w = weights[i + q];
            for (a, &x) in acc.iter_mut().zip(b) {
                *a += w * x;
            }
        }
    }
    for (i, &w) in weights.iter().enumerate().skip(whole) {
        for (l, a) in acc.iter_mut().enumerate() {
            *a += w * rows[l * batch + i];
        }
    }
    acc
}

/// The weighted mean of the sampled sequences, `out[k] = sum_i w_i x[k * batch + i]`,
/// each sum in the order of `i` from 0 ([`ROWS`] steps at a time, so the
/// additions of different steps overlap; every sum is the same as alone).
pub(crate) fn weighted_mean(weights: &[f64], samples: &[f64], out: &mut [f64]) {
    let batch = weights.len();
    if batch == 0 {
        return;
    }
    let steps = out.len().min(samples.len() / batch);
    let (out, samples) = (&mut out[..steps], &samples[..steps * batch]);
    let mut outs = out.chunks_exact_mut(ROWS);
    let mut rows = samples.chunks_exact(ROWS * batch);
    for (o, rows) in (&mut outs).zip(&mut rows) {
        o.copy_from_slice(&row_sums(weights, rows));
    }
    for (o, row) in outs
        .into_remainder()
        .iter_mut()
        .zip(rows.remainder().chunks_exact(batch))
    {
        *o = row.iter().zip(weights).fold(0.0, |acc, (x, w)| acc + w * x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temperature_to_zero_picks_the_cheapest_and_to_infinity_averages() {
        let costs = [3.0, 1.0, 2.0, 1.5];
        // Two steps of four rollouts, step-major.
        let samples = [10.0, 20.0, 30.0, 40.0, 1.0, 2.0, 3.0, 4.0];
        let mut w = [0.0; 4];
        let mut out = [0.0; 2];
        softmax(&costs, 1e-6, &mut w);
        assert_eq!(w, [0.0, 1.0, 0.0, 0.0]);
        weighted_mean(&w, &samples, &mut out);
        assert_eq!(out, [20.0, 2.0]);
        softmax(&costs, 1e12, &mut w);
        for x in w {
            assert!((x - 0.25).abs() < 1e-11);
        }
        weighted_mean(&w, &samples, &mut out);
        assert!((out[0] - 25.0).abs() < 1e-9 && (out[1] - 2.5).abs() < 1e-9);
        // Temperature 1: exp(-(c - 1)) normalised.
        softmax(&costs, 1.0, &mut w);
        let e: Vec<f64> = costs.iter().map(|c| libm::exp(-(c - 1.0_f64))).collect();
        let s: f64 = e.iter().sum();
        for (x, y) in w.iter().zip(&e) {
            assert!((x - y / s).abs() < 1e-15);
        }
        // Non-finite costs weigh nothing; all non-finite: uniform.
        softmax(&[f64::NAN, 5.0, f64::INFINITY, 7.0], 1e-6, &mut w);
        assert_eq!(w, [0.0, 1.0, 0.0, 0.0]);
        softmax(&[f64::NAN; 4], 1.0, &mut w);
        assert_eq!(w, [0.25; 4]);
    }

    #[test]
    fn weighted_means_side_by_side_are_the_plain_sums() {
        // Uneven values whose sums round differently in another order.
        let value = |j: usize| ((j * 7919) % 1009) as f64 / 7.0 - 60.0 + 1e-9 * j as f64;
        for (batch, steps) in [(1, 1), (3, 8), (5, 17), (13, 7), (64, 56), (1000, 3)] {
            let samples: Vec<f64> = (0..batch * steps).map(value).collect();
            let weights: Vec<f64> = (0..batch).map(|i| value(i + 11) / 900.0).collect();
            let mut out = vec![0.0; steps];
            weighted_mean(&weights, &samples, &mut out);
            for (k, o) in out.iter().enumerate() {
                let mut sum = 0.0;
                for i in 0..batch {
                    sum += weights[i] * samples[k * batch + i];
                }
                assert_eq!(o.to_bits(), sum.to_bits(), "{batch} x {steps}, step {k}");
            }
        }
        // Fewer samples than steps: the steps without samples are left.
        let mut out = [7.0; 3];
        weighted_mean(&[0.5, 0.5], &[2.0, 4.0], &mut out);
        assert_eq!(out, [3.0, 7.0, 7.0]);
        weighted_mean(&[], &[], &mut out);
        assert_eq!(out, [3.0, 7.0, 7.0]);
    }

    #[test]
    fn control_cost_is_gamma_over_variance_times_u_dot_noise() {
        // One step, two rollouts: u = (1, 0.5); samples (1.2, 0.1) and (0.9, 0.7).
        let mut costs = [0.0, 0.0];
        add_control_cost(
            &mut costs,
            0.015,
            (0.2, 0.4),
            (&[1.0], &[0.5]),
            (&[1.2, 0.9], &[0.1, 0.7]),
        );
        let a = 0.015 / 0.04 * 1.0 * 0.2 + 0.015 / 0.16 * 0.5 * -0.4;
        let b = 0.015 / 0.04 * 1.0 * -0.1 + 0.015 / 0.16 * 0.5 * 0.2;
        assert!((costs[0] - a).abs() < 1e-15 && (costs[1] - b).abs() < 1e-15);
        let mut zero = [0.0, 0.0];
        add_control_cost(
            &mut zero,
            0.015,
            (0.0, 0.0),
            (&[1.0], &[0.5]),
            (&[1.2, 0.9], &[0.1, 0.7]),
        );
        assert_eq!(zero, [0.0, 0.0]);
    }
}
