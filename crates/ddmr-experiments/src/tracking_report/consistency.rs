//! The internal consistency of the paper's tracking tables, from the
//! published numbers alone.

use std::fmt::Write as _;

use super::capitalise;
use crate::table::{Table, fmt_sig};
use crate::tracking::{Trajectory, paper};

/// Checks of the paper's tracking tables against each other, computed from
/// the published numbers alone.
///
/// If `e_d` is close to the position error (small `d_o`) and `e_theta` to
/// the heading error, eq. 24 gives `ISE ≈ T (RMS_pos² + RMS_θ²)` for a run of
/// `T` seconds, so each row of Tables V and VII implies a duration
/// `T = ISE / (RMS_pos² + RMS_θ²)`; and `mean / RMS` of the position error
/// tells how concentrated the error is in time (1 for a constant error).
/// Also listed: gains that repeat exactly across rows or columns.
pub fn paper_consistency() -> String {
    let mut out = String::new();
    let _ = writeln!(out, "### Internal consistency of the paper's tracking tables\n");
    let _ = writeln!(
        out,
        "Eq. 24 with `e_d` ≈ position error and `e_θ` ≈ heading error gives ISE ≈ T (RMS_pos² + RMS_θ²), so each row \
         of Tables V and VII implies a run length T. One period of the reference is 62.8 s (circle) and 50 s \
         (infinity).\n"
    );
    let mut t = Table::new([
        "Trajectory",
        "Algorithm",
        "ISE",
        "RMS pos",
        "RMS θ",
        "implied T (s)",
        "periods",
        "mean/RMS pos",
    ]);
    for traj in [Trajectory::Circle, Trajectory::Infinity] {
        let period = if traj == Trajectory::Circle {
            20.0 * std::f64::consts::PI
        } else {
            50.0
        };
        let Some(errors) = paper::errors(traj) else { continue };
        for (i, alg) in paper::ALGORITHMS.iter().enumerate() {
            let ise = paper::ise(traj)[i];
            let [_, rms_th, mean_pos, rms_pos] = errors[i];
            let implied = paper::implied_horizon(traj, alg).unwrap_or(f64::NAN);
            t.push([
                capitalise(traj.slug()),
                alg.to_string(),
                fmt_sig(ise, 6),
                fmt_sig(rms_pos, 4),
                fmt_sig(rms_th, 4),
                fmt_sig(implied, 4),
                fmt_sig(implied / period, 3),
                fmt_sig(mean_pos / rms_pos, 3),
            ]);
        }
    }
    out.push_str(&t.to_markdown());
    out.push('\n');
    // Repeated gains
    let mut repeats = Vec::new();
    for traj in Trajectory::ALL {
        let g = paper::gains(traj);
        let names = ["Kp1", "Ki1", "Kd1", "Kp2", "Ki2", "Kd2"];
        for (i, row) in g.iter().enumerate() {
            for a in 0..6 {
                for b in a + 1..6 {
                    if row[a] == row[b] && row[a] != 0.0 && row[a] != 100.0 {
                        repeats.push(format!(
                            "{} {}: {} = {} = {}",
                            capitalise(traj.slug()),
                            paper::ALGORITHMS[i],
                            names[a],
                            names[b],
                            row[a]
                        ));
                    }
                }
            }
            for (j, other) in g.iter().enumerate().skip(i + 1) {
                let same: Vec<&str> = (0..6)
                    .filter(|&k| row[k] == other[k] && row[k] != 0.0 && row[k] != 100.0)
                    .map(|k| names[k])
                    .collect();
                if !same.is_empty() {
                    repeats.push(format!(
                        "{} {} and {} share {}",
                        capitalise(traj.slug()),
                        paper::ALGORITHMS[i],
                        paper::ALGORITHMS[j],
                        same.join(", ")
                    ));
                }
            }
        }
    }
    let _ = writeln!(
        out,
        "Gains that repeat exactly (other than the bounds 0 and 100): {}.\n",
        if repeats.is_empty() {
            "none".to_string()
        } else {
            repeats.join("; ")
        }
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn implied_durations_from_published_numbers() {
        let md = paper_consistency();
        let t = Table::parse_markdown(&md).unwrap();
        // Circle, BWOA: 178.3209477 / (0.42023^2 + 0.0392^2) = 1001.07 s (by hand).
        let row = t.rows.iter().find(|r| r[0] == "Circle" && r[1] == "BWOA").unwrap();
        let implied: f64 = row[5].parse().unwrap();
        assert!((implied - 1001.07).abs() < 0.5, "{implied}");
        // Infinity, HBPO: 110.1002824 / (0.47707^2 + 0.01984^2) = 482.96 s.
        let row = t.rows.iter().find(|r| r[0] == "Infinity" && r[1] == "HBPO").unwrap();
        let implied: f64 = row[5].parse().unwrap();
        assert!((implied - 482.96).abs() < 0.5, "{implied}");
        // Table VIII's BWOA row has Kd1 = Kd2 = 92.1403; Table III's BWOA and HBPO share Kp2 = 45.6146.
        assert!(md.contains("Infinity BWOA: Kd1 = Kd2 = 92.1403"), "{md}");
        assert!(md.contains("Step BWOA and HBPO share Kp2"), "{md}");
    }
}
