//! The lane kernel against the scalar reference loop, and its invariants:
//! a row's cost does not depend on its lane, the batch size or the width.

use ddmr_kinematics::{DiffDrive, Integrator, Pose2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{
    AntiWindup, Circle, DIVERGED_COST, Infinity, KanayamaCost, Pid, PidGains, Reference, SimConfig, Step,
    TrackingController, TrackingCost,
};

fn robot() -> DiffDrive {
    DiffDrive::default().with_max_wheel_speed(40.0).expect("valid")
}

/// A shorter run than the paper's, so the debug-build tests stay quick.
fn config(seconds: f64) -> SimConfig {
    SimConfig::default()
        .with_duration(seconds)
        .expect("valid")
        .with_initial_pose(Pose2::new(0.1, -0.2, 0.3))
        .expect("valid")
}

fn random_rows(seed: u64, rows: usize, dim: usize, hi: f64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..rows * dim).map(|_| rng.random_range(0.0..hi)).collect()
}

/// A start moved by this much (metres, along x) tells a stable run from a
/// sensitive one: see [`deviation`].
const NUDGE: f64 = 1e-12;

/// A run is stable when moving its start by [`NUDGE`] changes the scalar
/// reference's own cost by less than this, relative.
const STABLE: f64 = 1e-10;

/// The lane kernel against the scalar reference, over the rows of `rows`:
/// `(largest relative deviation on stable runs, rows that disagree on
/// divergence, stable runs)`.
///
/// "Stable" is decided by the reference alone: a closed loop that
/// contracts forgets a 1e-12 m change of its start, one that is chaotic
/// (many random gains in [0, 100] make the wheels bang between their
/// limits) amplifies it by many orders of magnitude, and then no two
/// implementations of `atan2` can agree beyond the last few digits either.
fn deviation<F, G, H>(rows: &[f64], dim: usize, lanes: F, reference: G, nudged: H) -> (f64, usize, usize)
where
    F: Fn(&[f64], &mut [f64]),
    G: Fn(&[f64]) -> f64,
    H: Fn(&[f64]) -> f64,
{
    let (first, _) = deviations(rows, dim, lanes, reference, &[&nudged]);
    (first.worst, first.mismatched, first.stable)
}

/// A cost of a row of gains.
type CostFn<'a> = dyn Fn(&[f64]) -> f64 + 'a;

/// The stable runs of a set and how far the lanes deviate on them.
#[derive(Debug, Default, Clone, Copy)]
struct Stats {
    /// The largest relative deviation.
    worst: f64,
    /// Stable runs.
    stable: usize,
    /// Stable runs that deviate by more than 1e-9.
    above: usize,
    /// Rows whose lanes and reference disagree on divergence, where the
    /// set's nudges agree with the reference on it.
    mismatched: usize,
}

impl Stats {
    fn add(&mut self, deviation: f64) {
        self.stable += 1;
        self.worst = self.worst.max(deviation);
        self.above += usize::from(deviation > 1e-9);
    }
}

/// [`deviation`] in one pass for two definitions of "stable": moving the
/// start as `nudged[0]` does moves the reference's cost by less than
/// [`STABLE`], and so does every one of `nudged`.
fn deviations<F, G>(rows: &[f64], dim: usize, lanes: F, reference: G, nudged: &[&CostFn<'_>]) -> (Stats, Stats)
where
    F: Fn(&[f64], &mut [f64]),
    G: Fn(&[f64]) -> f64,
{
    let n = rows.len() / dim;
    let mut batch = vec![0.0; n];
    lanes(rows, &mut batch);
    let (mut first, mut every) = (Stats::default(), Stats::default());
    let keeps = |f: &CostFn<'_>, g: &[f64], r: f64| ((f(g) - r) / r).abs() < STABLE;
    for (g, &b) in rows.chunks_exact(dim).zip(&batch) {
        let r = reference(g);
        let Some((head, rest)) = nudged.split_first() else {
            continue;
        };
        if r.is_finite() && b.is_finite() {
            if keeps(head, g, r) {
                let dev = ((b - r) / r).abs();
                first.add(dev);
                if rest.iter().all(|f| keeps(f, g, r)) {
                    every.add(dev);
                }
            }
        } else if r.is_finite() != b.is_finite() && head(g).is_finite() == r.is_finite() {
            first.mismatched += 1;
            if rest.iter().all(|f| f(g).is_finite() == r.is_finite()) {
                every.mismatched += 1;
            }
        }
    }
    (first, every)
}

/// [`config`] with the start moved by [`NUDGE`].
fn nudged(seconds: f64) -> SimConfig {
    config(seconds)
        .with_initial_pose(Pose2::new(0.1 + NUDGE, -0.2, 0.3))
        .expect("valid")
}

#[test]
fn tracking_lanes_agree_with_the_scalar_reference() {
    let references: [Box<dyn Reference>; 3] = [
        Box::new(Circle::paper()),
        Box::new(Infinity::paper()),
        Box::new(Step::default()),
    ];
    for (i, reference) in references.iter().enumerate() {
        let cost = TrackingCost::new(robot(), reference.as_ref(), &config(8.0)).expect("valid");
        let other = TrackingCost::new(robot(), reference.as_ref(), &nudged(8.0)).expect("valid");
        let rows = random_rows(10 + i as u64, 40, 6, 100.0);
        let (worst, mismatched, finite) = deviation(
            &rows,
            6,
            |g, o| cost.evaluate_batch(g, o),
            |g| cost.evaluate_reference(g),
            |g| other.evaluate_reference(g),
        );
        assert!(finite >= 10, "reference {i}: only {finite} stable runs");
        assert!(worst < 1e-9, "reference {i}: relative deviation {worst:e}");
        assert_eq!(mismatched, 0, "reference {i}");
    }
}

#[test]
fn kanayama_lanes_agree_with_the_scalar_reference() {
    for (i, reference) in [
        Box::new(Circle::paper()) as Box<dyn Reference>,
        Box::new(Infinity::paper()),
    ]
    .iter()
    .enumerate()
    {
        let cost = KanayamaCost::new(robot(), reference.as_ref(), &config(8.0)).expect("valid");
        let other = KanayamaCost::new(robot(), reference.as_ref(), &nudged(8.0)).expect("valid");
        let rows = random_rows(20 + i as u64, 40, 3, 100.0);
        let (worst, mismatched, finite) = deviation(
            &rows,
            3,
            |g, o| cost.evaluate_batch(g, o),
            |g| cost.evaluate_reference(g),
            |g| other.evaluate_reference(g),
        );
        assert!(finite >= 10, "reference {i}: only {finite} stable runs");
        assert!(worst < 1e-9, "reference {i}: relative deviation {worst:e}");
        assert_eq!(mismatched, 0, "reference {i}");
    }
}

#[test]
fn every_integrator_and_pid_option_agrees_with_the_reference() {
    let circle = Circle::paper();
    let pid = |aw: AntiWindup, tf: f64| {
        Pid::new(PidGains::default())
            .and_then(|p| p.with_output_limits(-1.5, 1.5))
            .and_then(|p| p.with_anti_windup(aw))
            .and_then(|p| p.with_derivative_filter(tf))
            .expect("valid")
    };
    let schemes = [
        AntiWindup::None,
        AntiWindup::Clamping,
        AntiWindup::BackCalculation { tracking_gain: 5.0 },
    ];
    // Euler and RK4 plants take the scalar path: the same bits as the reference.
    for integrator in [Integrator::Euler, Integrator::Rk4] {
        let cost = TrackingCost::new(robot().with_integrator(integrator), &circle, &config(2.0)).expect("valid");
        let rows = random_rows(29, 5, 6, 20.0);
        let mut out = [0.0; 5];
        cost.evaluate_batch(&rows, &mut out);
        for (g, o) in rows.chunks_exact(6).zip(out) {
            assert_eq!(o.to_bits(), cost.evaluate_reference(g).to_bits(), "{integrator:?}");
            assert_eq!(cost.evaluate(g).to_bits(), o.to_bits(), "{integrator:?}");
        }
    }
    for integrator in [Integrator::Exact] {
        for (k, &aw) in schemes.iter().enumerate() {
            let tf = [0.0, 0.02, 0.1][k];
            let plant = robot().with_integrator(integrator);
            let template = TrackingController::from_pids(pid(aw, tf), pid(aw, tf))
                .with_drive(DiffDrive::default().with_max_wheel_speed(25.0).expect("valid"));
            let cost = TrackingCost::new(plant, &circle, &config(5.0))
                .expect("valid")
                .with_template(template);
            let other = TrackingCost::new(plant, &circle, &nudged(5.0))
                .expect("valid")
                .with_template(template);
            let rows = random_rows(30 + k as u64, 16, 6, 5.0);
            let (worst, mismatched, finite) = deviation(
                &rows,
                6,
                |g, o| cost.evaluate_batch(g, o),
                |g| cost.evaluate_reference(g),
                |g| other.evaluate_reference(g),
            );
            assert!(finite >= 4, "{integrator:?} {aw:?}: {finite} stable runs");
            assert!(worst < 1e-9, "{integrator:?} {aw:?}: {worst:e}");
            assert_eq!(mismatched, 0, "{integrator:?} {aw:?}");
        }
    }
}

#[test]
fn a_rows_cost_does_not_depend_on_its_lane_or_the_batch_size() {
    let cost = TrackingCost::new(robot(), &Infinity::paper(), &config(3.0)).expect("valid");
    let rows = random_rows(40, 19, 6, 60.0);
    let single: Vec<u64> = rows.chunks_exact(6).map(|g| cost.evaluate(g).to_bits()).collect();
    // Every batch size, and every rotation of the rows (each row in every lane).
    for size in 1..=19 {
        for shift in [0, 1, 5, 11] {
            let picked: Vec<usize> = (0..size).map(|i| (i + shift) % 19).collect();
            let gains: Vec<f64> = picked.iter().flat_map(|&i| rows[i * 6..i * 6 + 6].to_vec()).collect();
            let mut out = vec![0.0; size];
            cost.evaluate_batch(&gains, &mut out);
            for (j, &i) in picked.iter().enumerate() {
                assert_eq!(out[j].to_bits(), single[i], "row {i} at position {j} of {size}");
            }
        }
    }
    // Kanayama's kernel too: sizes 2 to 15 (and 18, 19 after a full pass)
    // run in a padded sixteen-lane pass, 16 in a full one, 17 in a full
    // one and a single lane.
    let kanayama = KanayamaCost::new(robot(), &Circle::paper(), &config(3.0)).expect("valid");
    let rows = random_rows(42, 19, 3, 30.0);
    let single: Vec<u64> = rows.chunks_exact(3).map(|g| kanayama.evaluate(g).to_bits()).collect();
    for size in 1..=19 {
        for shift in [0, 7] {
            let picked: Vec<usize> = (0..size).map(|i| (i + shift) % 19).collect();
            let gains: Vec<f64> = picked.iter().flat_map(|&i| rows[i * 3..i * 3 + 3].to_vec()).collect();
            let mut out = vec![0.0; size];
            kanayama.evaluate_batch(&gains, &mut out);
            for (j, &i) in picked.iter().enumerate() {
                assert_eq!(
                    out[j].to_bits(),
                    single[i],
                    "Kanayama row {i} at position {j} of {size}"
                );
            }
        }
    }
}

/// The objective's parallel split (rayon tasks of one pass each) against
/// the serial call, for batch sizes around the pass width: the same bits.
#[cfg(feature = "parallel")]
#[test]
fn parallel_batches_give_the_serial_bits() {
    use ddmr_metaheuristics::{Batch, Objective};
    let cost = TrackingCost::new(robot(), &Circle::paper(), &config(2.0)).expect("valid");
    let rows = random_rows(41, 35, 6, 60.0);
    for size in [1, 15, 16, 17, 30, 33, 35] {
        let gains = &rows[..size * 6];
        let mut serial = vec![0.0; size];
        let mut parallel = vec![0.0; size];
        Objective::evaluate_batch(&cost, Batch::new(gains, 6).expect("rows"), &mut serial);
        let batch = Batch::new(gains, 6).expect("rows").with_parallel(true);
        Objective::evaluate_batch(&cost, batch, &mut parallel);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&serial), bits(&parallel), "batch of {size}");
    }
}

#[test]
fn bad_rows_cost_infinity_and_leave_the_others_alone() {
    let cost = TrackingCost::new(robot(), &Circle::paper(), &config(2.0)).expect("valid");
    let good = [5.0, 0.0, 0.0, 10.0, 0.0, 0.0];
    let mut gains = Vec::new();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        gains.extend_from_slice(&good);
        gains.extend_from_slice(&[1.0, bad, 0.0, 1.0, 0.0, 0.0]);
    }
    let mut out = vec![0.0; 7]; // one row more than `gains` holds
    cost.evaluate_batch(&gains, &mut out);
    let expected = cost.evaluate(&good);
    assert!(expected.is_finite());
    for pair in out[..6].chunks_exact(2) {
        assert_eq!(pair[0].to_bits(), expected.to_bits());
        assert_eq!(pair[1], DIVERGED_COST);
    }
    assert_eq!(out[6], DIVERGED_COST);
    assert_eq!(cost.evaluate(&good[..5]), DIVERGED_COST);
    let kanayama = KanayamaCost::new(robot(), &Circle::paper(), &config(2.0)).expect("valid");
    let mut out = [0.0; 2];
    kanayama.evaluate_batch(&[2.0, 25.0, 10.0, 2.0, -1.0, 10.0], &mut out);
    assert!(out[0].is_finite());
    assert_eq!(out[1], DIVERGED_COST);
}

#[test]
fn diverging_lanes_cost_infinity_as_in_the_reference() {
    // The paper's circle gains are unstable at dt = 0.01 s (docs/paper-reproduction.md).
    let cost = TrackingCost::new(DiffDrive::default(), &Circle::paper(), &config(30.0)).expect("valid");
    let paper = crate::TrackingGains::paper_hbpo_circle().to_array();
    assert_eq!(cost.evaluate_reference(&paper), DIVERGED_COST);
    let mut gains = paper.to_vec();
    gains.extend_from_slice(&[5.0, 0.0, 0.0, 10.0, 0.0, 0.0]);
    let mut out = [0.0; 2];
    cost.evaluate_batch(&gains, &mut out);
    assert_eq!(out[0], DIVERGED_COST);
    assert!(out[1].is_finite());
}

#[test]
fn pid_lanes_mirror_pid_step_by_step() {
    use super::pid::PidLanes;
    let schemes = [
        AntiWindup::None,
        AntiWindup::Clamping,
        AntiWindup::BackCalculation { tracking_gain: 5.0 },
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(50);
    for (k, &aw) in schemes.iter().enumerate() {
        for angle in [false, true] {
            let tf = [0.0, 0.02, 0.1][k];
            let gains = PidGains::new(
                rng.random_range(0.0..20.0),
                rng.random_range(0.0..20.0),
                rng.random_range(0.0..2.0),
            );
            let mut pid = Pid::new(gains)
                .and_then(|p| p.with_output_limits(-0.8, 0.8))
                .and_then(|p| p.with_anti_windup(aw))
                .and_then(|p| p.with_derivative_filter(tf))
                .expect("valid")
                .with_angle_input(angle);
            let dt = 0.01;
            let mut lanes = PidLanes::<f64>::new(&pid, [gains.kp, gains.ki, gains.kd], dt);
            for step in 0..2000 {
                let e = rng.random_range(-4.0..4.0);
                let a = pid.update(e, dt);
                let b = lanes.update(e, dt, 1.0 / dt);
                assert!(
                    (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                    "{aw:?} angle {angle} step {step}: {a} vs {b}"
                );
                let applied = if step % 3 == 0 { 0.5 * a } else { a };
                pid.track_applied(applied);
                lanes.track_applied(applied);
            }
        }
    }
}

#[test]
fn saturation_plant_step_and_errors_mirror_the_scalar_ones() {
    use ddmr_kinematics::{Plant, Twist};

    use super::controllers::{Target, paper_errors};
    use super::plant::{PoseLanes, plant_step, saturate};
    let mut rng = ChaCha8Rng::seed_from_u64(51);
    let circle = Circle::paper();
    for integrator in [Integrator::Exact] {
        for drive in [DiffDrive::default(), robot()] {
            let drive = drive.with_integrator(integrator);
            for _ in 0..2000 {
                let v = rng.random_range(-3.0..3.0);
                let w = rng.random_range(-150.0..150.0);
                let t = drive.saturate_twist(Twist::new(v, w));
                let (sv, sw) = saturate(&drive, v, w);
                assert!((t.v - sv).abs() <= 1e-14 && (t.omega - sw).abs() <= 1e-12, "{v} {w}");
                let pose = Pose2::new(
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.0..3.0),
                    rng.random_range(-3.2..3.2),
                );
                let p = drive.step(&pose, &Twist::new(v, w), 0.01);
                let lanes = PoseLanes::<f64>::new(pose.x, pose.y, pose.theta);
                let q = plant_step(&drive, &lanes, v, w, 0.01, true);
                assert!((p.x - q.x).abs() < 1e-14 && (p.y - q.y).abs() < 1e-14, "{integrator:?}");
                // The heading vector: unit length and the plant's heading.
                assert!((libm::hypot(q.c, q.s) - 1.0).abs() < 1e-15, "{integrator:?}");
                assert!(
                    ddmr_kinematics::normalize_angle(p.theta - libm::atan2(q.s, q.c)).abs() < 1e-14,
                    "{integrator:?}"
                );
                // The angle, where kept, is the plant's own.
                assert!(
                    ddmr_kinematics::normalize_angle(p.theta - q.theta).abs() < 1e-14
                        && q.theta > -core::f64::consts::PI
                        && q.theta <= core::f64::consts::PI,
                    "{integrator:?}"
                );
                let r = circle.sample(rng.random_range(0.0..60.0));
                let target = Target {
                    sample: &r,
                    heading: (libm::cos(r.pose.theta), libm::sin(r.pose.theta)),
                };
                let (a1, a2) = crate::paper_errors(&pose, &r.pose, 0.05);
                let (b1, b2) = paper_errors(&lanes, target, 0.05);
                assert!((a1 - b1).abs() < 1e-14 && ddmr_kinematics::normalize_angle(a2 - b2).abs() < 1e-14);
                // Within the line-of-sight distance: the reference's heading.
                let near = Pose2::new(r.pose.x + 1e-10, r.pose.y, pose.theta);
                let (a1, a2) = crate::paper_errors(&near, &r.pose, 0.05);
                let (b1, b2) = paper_errors(&PoseLanes::<f64>::new(near.x, near.y, near.theta), target, 0.05);
                assert!((a1 - b1).abs() < 1e-14 && ddmr_kinematics::normalize_angle(a2 - b2).abs() < 1e-14);
            }
        }
    }
}

/// The measurement behind the claim in the docs (run in release:
/// `cargo test --release -p ddmr-pid-control --lib -- --ignored --nocapture`):
/// 10,000 random gain vectors in the experiments' box [0, 100], on the
/// experiments' set-up (robot at the origin, 40 rad/s wheels, the whole
/// reference), lane kernel against the scalar reference. Two stability
/// tests: the start moved along x only (the first measurement's), and moved
/// in each of +x, -x, +y, -y and +theta. Every run that passes the first
/// test and deviates by more than 1e-9 fails the second: a 1e-12 nudge of
/// its start in y or theta moves the reference's own cost by 1.4e-9 or
/// more (up to 0.9 relative), so no implementation whose `atan2` rounds
/// differently can agree with it to 1e-9 (docs/benchmarks.md).
#[test]
#[ignore = "a measurement of about two minutes in release; prints its numbers"]
fn deviation_over_10000_random_gain_vectors() {
    let setup = SimConfig::default();
    let s = setup.initial_pose();
    let starts = [
        Pose2::new(s.x + NUDGE, s.y, s.theta),
        Pose2::new(s.x - NUDGE, s.y, s.theta),
        Pose2::new(s.x, s.y + NUDGE, s.theta),
        Pose2::new(s.x, s.y - NUDGE, s.theta),
        Pose2::new(s.x, s.y, s.theta + NUDGE),
    ];
    let nudged: Vec<SimConfig> = starts
        .iter()
        .map(|p| setup.with_initial_pose(*p).expect("valid"))
        .collect();
    let references: [(&str, Box<dyn Reference>); 3] = [
        ("circle", Box::new(Circle::paper())),
        ("infinity", Box::new(Infinity::paper())),
        ("step", Box::new(Step::default())),
    ];
    for (k, (name, reference)) in references.iter().enumerate() {
        let pid = |c: &SimConfig| TrackingCost::new(robot(), reference.as_ref(), c).expect("valid");
        let kanayama = |c: &SimConfig| KanayamaCost::new(robot(), reference.as_ref(), c).expect("valid");
        let pid_costs: Vec<_> = nudged.iter().map(pid).collect();
        let kanayama_costs: Vec<_> = nudged.iter().map(kanayama).collect();
        let pid_refs: Vec<_> = pid_costs
            .iter()
            .map(|c| move |g: &[f64]| c.evaluate_reference(g))
            .collect();
        let kanayama_refs: Vec<_> = kanayama_costs
            .iter()
            .map(|c| move |g: &[f64]| c.evaluate_reference(g))
            .collect();
        let pid_all: Vec<&CostFn<'_>> = pid_refs.iter().map(|f| f as &CostFn<'_>).collect();
        let kanayama_all: Vec<&CostFn<'_>> = kanayama_refs.iter().map(|f| f as &CostFn<'_>).collect();
        let cost = pid(&setup);
        let rows = random_rows(1000, 10_000, 6, 100.0);
        let lanes = |g: &[f64], o: &mut [f64]| cost.evaluate_batch(g, o);
        let reference_cost = |g: &[f64]| cost.evaluate_reference(g);
        let (x, every) = deviations(&rows, 6, lanes, reference_cost, &pid_all);
        let mismatched = x.mismatched;
        let (worst_x, stable_x, above_x) = (x.worst, x.stable, x.above);
        let (worst, stable, above) = (every.worst, every.stable, every.above);
        println!(
            "PID {name}: nudged along x: {stable_x} of 10000 stable, largest relative deviation {worst_x:.2e}, {above_x} above 1e-9; \
             in every direction: {stable} stable, largest {worst:.2e}, {above} above 1e-9; {mismatched} divergence mismatches"
        );
        assert!(mismatched == 0 && above == 0, "{above} of {stable} above 1e-9");
        // Runs stable along x only that still deviate are rare: 4 to 6 per
        // reference in about 6,000 to 8,400 (they fail the every-direction
        // test, so the model does not fix their cost to 1e-9).
        assert!(above_x * 500 <= stable_x, "{above_x} of {stable_x} above 1e-9");
        if k == 2 {
            continue; // Kanayama's cost is not run on the step.
        }
        let cost = kanayama(&setup);
        let rows = random_rows(2000, 10_000, 3, 100.0);
        let (_, every) = deviations(
            &rows,
            3,
            |g, o| cost.evaluate_batch(g, o),
            |g| cost.evaluate_reference(g),
            &kanayama_all,
        );
        let (worst, stable, above, mismatched) = (every.worst, every.stable, every.above, every.mismatched);
        println!(
            "Kanayama {name}: in every direction: {stable} of 10000 stable, largest relative deviation {worst:.2e}, {above} above 1e-9, {mismatched} divergence mismatches"
        );
        assert!(mismatched == 0 && above == 0, "{above} of {stable} above 1e-9");
    }
}

#[test]
fn one_test_for_caps_and_saturation_gives_the_three_stages_bits() {
    use super::controllers::{cap, cap_and_saturate};
    use super::plant::saturate;
    let mut rng = ChaCha8Rng::seed_from_u64(52);
    let special = [
        0.0,
        -0.0,
        1e-300,
        -5.0,
        1e8,
        -2e9,
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let drives = [
        DiffDrive::default(),
        robot(),
        // A track so narrow that the wheel limit no longer bounds `omega`
        // below the cap: the general path only.
        DiffDrive::new(0.033, 1e-12)
            .and_then(|d| d.with_max_wheel_speed(40.0))
            .expect("valid"),
    ];
    for drive in drives {
        for i in 0..4000 {
            let pick = |rng: &mut ChaCha8Rng| {
                if i % 4 == 0 {
                    special[rng.random_range(0..special.len())]
                } else {
                    rng.random_range(-5.0..5.0) * 10f64.powi(rng.random_range(-2..4))
                }
            };
            let (v, w) = (pick(&mut rng), pick(&mut rng));
            let (a, b) = cap_and_saturate(&drive, v, w);
            let (c, d) = saturate(&drive, cap(v), cap(w));
            assert_eq!((a.to_bits(), b.to_bits()), (c.to_bits(), d.to_bits()), "{v} {w}");
        }
    }
}
