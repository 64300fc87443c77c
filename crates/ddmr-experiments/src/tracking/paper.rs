//! The paper's published gains (Tables III, VI, VIII) and costs (Tables IV,
//! V, VII), for checking them against our simulation.

use ddmr_pid_control::TrackingGains;

use super::Trajectory;

/// Optimizer names in the paper's table order: the rows of every table
/// below. Published data, keyed by these names; which optimizers run
/// comes from [`ddmr_metaheuristics::registry()`], not from here.
pub const ALGORITHMS: [&str; 6] = ["BWOA", "SSA", "CSA", "FPA", "PSO", "HBPO"];

/// The optimizer whose superiority is the paper's hypothesis ("HBPO
/// tunes the PIDs better", "HBPO converges faster").
pub const HYPOTHESIS: &str = "HBPO";

/// The row of `algorithm` in the paper's tables, if the paper has one.
pub fn row(algorithm: &str) -> Option<usize> {
    ALGORITHMS.iter().position(|a| *a == algorithm)
}

/// The entry of `algorithm` in one of the per-algorithm tables below,
/// or `None` where the paper has no value for it: for example
/// `of(ise(Trajectory::Step), "HBPO")` is `Some(7.793504)`.
pub fn of<T>(table: [T; 6], algorithm: &str) -> Option<T> {
    let i = row(algorithm)?;
    table.into_iter().nth(i)
}

/// Tuned gains `[kp1, ki1, kd1, kp2, ki2, kd2]` per algorithm (paper order).
pub fn gains(t: Trajectory) -> [[f64; 6]; 6] {
    match t {
        // Table III
        Trajectory::Step => [
            [100.0, 100.0, 0.0, 45.6146, 0.0, 100.0],
            [42.9632, 50.3425, 20.0289, 62.7554, 1.8723, 81.7839],
            [11.9689, 50.9254, 0.0, 39.0076, 0.8895, 86.9655],
            [55.3151, 88.8281, 10.0719, 66.0847, 1.4761, 88.9655],
            [94.3493, 60.3425, 20.4682, 57.2069, 0.0, 100.0],
            // HBPO: the preset of pid-control, the one copy of these numbers.
            TrackingGains::paper_hbpo_step().to_array(),
        ],
        // Table VI
        Trajectory::Circle => [
            [4.9523, 3.5044, 0.5044, 7.6460, 4.9261, 0.0],
            [0.0, 15.3075, 57.6537, 74.3207, 79.0809, 78.2815],
            [0.0, 12.0816, 3.6663, 71.8918, 3.4893, 57.4392],
            [98.4396, 24.9320, 49.1363, 97.8517, 93.0542, 93.4386],
            [3.1701, 11.0525, 95.5090, 52.6500, 9.5805, 52.8107],
            TrackingGains::paper_hbpo_circle().to_array(),
        ],
        // Table VIII
        Trajectory::Infinity => [
            [29.9948, 82.8134, 92.1403, 22.7539, 9.0083, 92.1403],
            [16.9525, 10.1654, 5.9273, 7.2740, 12.0810, 17.6589],
            [11.6308, 5.2432, 71.1011, 69.7079, 13.3668, 2.4071],
            [42.2155, 6.0082, 58.6787, 17.1339, 3.0096, 85.0459],
            [76.5364, 13.5711, 97.9813, 67.6214, 87.9217, 5.7824],
            TrackingGains::paper_hbpo_infinity().to_array(),
        ],
    }
}

/// The published cost (ISE) per algorithm (Tables IV, V, VII).
pub fn ise(t: Trajectory) -> [f64; 6] {
    match t {
        Trajectory::Step => [7.794938, 7.796996, 7.793578, 7.795929, 7.795727, 7.793504],
        Trajectory::Circle => [
            178.3209477,
            178.4514863,
            177.5024909,
            182.1830604,
            179.054176,
            177.3844145,
        ],
        Trajectory::Infinity => [
            110.1105399,
            120.9838025,
            114.5678863,
            116.7042237,
            114.0221917,
            110.1002824,
        ],
    }
}

/// Published computation time per optimizer run, s (Tables IV, V, VII).
pub fn computation_time(t: Trajectory) -> [f64; 6] {
    match t {
        Trajectory::Step => [
            207.5861311,
            205.8857722,
            191.3467333,
            188.1626445,
            187.2791222,
            188.7617778,
        ],
        Trajectory::Circle => [
            210.6478667,
            237.7954556,
            203.5981778,
            200.9670556,
            225.2624778,
            213.9983889,
        ],
        Trajectory::Infinity => [229.3048556, 218.3599, 224.4454778, 204.961556, 215.9737222, 219.2750444],
    }
}

/// Published (mean |theta err|, RMS theta err, mean position err, RMS position err)
/// per algorithm, circle and infinity only (Tables V, VII).
pub fn errors(t: Trajectory) -> Option<[[f64; 4]; 6]> {
    match t {
        Trajectory::Step => None,
        Trajectory::Circle => Some([
            [0.010344, 0.0392, 0.077, 0.42023],
            [9.755e-3, 0.0783, 0.070955, 0.420155],
            [5.644e-3, 0.01828, 0.07851, 0.420955],
            [0.014711, 0.203044, 0.09808, 0.441666],
            [0.013466, 0.10554, 0.06951, 0.420788],
            [4.8e-3, 0.018166, 0.06788, 0.421388],
        ]),
        Trajectory::Infinity => Some([
            [5.844e-3, 0.016455, 0.10622, 0.48164],
            [0.014055, 0.035766, 0.115211, 0.49222],
            [0.02006, 0.034533, 0.129911, 0.48838],
            [0.01357, 0.041133, 0.105355, 0.48193],
            [5.677e-3, 0.021477, 0.1074, 0.481588],
            [7.955e-3, 0.01984, 0.105344, 0.47707],
        ]),
    }
}

/// The run length, s, that `algorithm`'s row of Table V or VII implies
/// through eq. 24 with `e_d` ≈ the position error and `e_theta` ≈ the
/// heading error: `ISE / (RMS_pos² + RMS_θ²)`. `None` for the step
/// (Table IV gives no RMS error) or an algorithm the paper lacks.
pub fn implied_horizon(t: Trajectory, algorithm: &str) -> Option<f64> {
    let [_, rms_th, _, rms_pos] = of(errors(t)?, algorithm)?;
    Some(of(ise(t), algorithm)? / (rms_pos * rms_pos + rms_th * rms_th))
}

/// Published step metrics (steady-state error, overshoot %, rise time) per algorithm (Table IV).
pub const STEP_METRICS: [[f64; 3]; 6] = [
    [2.140e-04, 0.012, 1.2726],
    [5.716e-05, 0.089, 1.2724],
    [1.204e-05, 0.03, 1.2696],
    [2.115e-05, 0.02, 1.2674],
    [5.340e-05, 9e-3, 1.2681],
    [6.223e-06, 0.028, 1.2701],
];
