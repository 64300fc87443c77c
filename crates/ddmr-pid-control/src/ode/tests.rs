use super::*;
use approx::assert_abs_diff_eq;

struct Decay;
impl OdeSystem<1> for Decay {
    fn rhs(&self, _t: f64, y: &[f64; 1], _m: Mode) -> [f64; 1] {
        [-y[0]]
    }
}

struct Oscillator;
impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, y: &[f64; 2], _m: Mode) -> [f64; 2] {
        [y[1], -y[0]]
    }
}

struct Linear3(nalgebra::Matrix3<f64>);
impl OdeSystem<3> for Linear3 {
    fn rhs(&self, _t: f64, y: &[f64; 3], _m: Mode) -> [f64; 3] {
        let v = self.0 * nalgebra::Vector3::from(*y);
        [v[0], v[1], v[2]]
    }
}

/// `y' = 1` below 0.5 and `y' = 3` above: a jump at `t = 0.5`. With
/// `locate`, as modes and the switching function `y - 0.5`; without, as a
/// single branch that tests `y` itself.
struct Jump {
    locate: bool,
}
impl OdeSystem<1> for Jump {
    fn rhs(&self, _t: f64, y: &[f64; 1], m: Mode) -> [f64; 1] {
        let upper = if self.locate { m == Mode(1) } else { y[0] >= 0.5 };
        [if upper { 3.0 } else { 1.0 }]
    }
    fn mode(&self, _t: f64, y: &[f64; 1]) -> Mode {
        Mode(u32::from(y[0] >= 0.5))
    }
    fn switching(&self, _t: f64, y: &[f64; 1]) -> Option<f64> {
        self.locate.then_some(y[0] - 0.5)
    }
}

fn solve<S: OdeSystem<N>, const N: usize>(
    s: &S,
    o: OdeOptions,
    y0: [f64; N],
    t_end: f64,
) -> Result<OdeReport<N>, ControlError> {
    Dopri5::new(o).integrate(s, 0.0, y0, t_end, |_| true)
}

#[test]
fn exponential_decay_meets_both_tolerances() {
    let exact = libm::exp(-5.0f64);
    let tight = solve(&Decay, OdeOptions::tight(), [1.0], 5.0).unwrap();
    assert_abs_diff_eq!(tight.y[0], exact, epsilon = 1e-10);
    let loose = solve(&Decay, OdeOptions::ode45(), [1.0], 5.0).unwrap();
    assert_abs_diff_eq!(loose.y[0], exact, epsilon = 1e-4);
    assert!(
        loose.accepted < tight.accepted,
        "{} vs {}",
        loose.accepted,
        tight.accepted
    );
    // At most a fiftieth of the span per step.
    assert!(loose.accepted >= 50);
}

#[test]
fn harmonic_oscillator_over_100_periods_with_dense_output() {
    let periods = 100.0;
    let t_end = periods * 2.0 * core::f64::consts::PI;
    let mut worst: f64 = 0.0;
    let report = Dopri5::new(OdeOptions::tight())
        .integrate(&Oscillator, 0.0, [1.0, 0.0], t_end, |d| {
            // The 4th-order interpolant inside every step.
            for q in [0.25, 0.5, 0.75] {
                let t = d.t_start() + q * (d.t_end() - d.t_start());
                let y = d.at(t);
                worst = worst.max((y[0] - libm::cos(t)).abs()).max((y[1] + libm::sin(t)).abs());
            }
            true
        })
        .unwrap();
    assert_abs_diff_eq!(report.y[0], 1.0, epsilon = 1e-7);
    assert_abs_diff_eq!(report.y[1], 0.0, epsilon = 1e-7);
    assert!(worst < 1e-7, "dense output off by {worst}");
    assert_eq!(report.t, t_end);
}

#[test]
fn linear_three_state_system_matches_the_matrix_exponential() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for _ in 0..20 {
        let a = nalgebra::Matrix3::from_fn(|_, _| rng.random_range(-1.5..1.5));
        let y0 = [1.0, -0.5, 0.25];
        let t = 2.0;
        let exact = (a * t).exp() * nalgebra::Vector3::from(y0);
        let got = solve(&Linear3(a), OdeOptions::tight(), y0, t).unwrap();
        let scale = exact.amax().max(1.0);
        for i in 0..3 {
            assert_abs_diff_eq!(got.y[i], exact[i], epsilon = 1e-8 * scale);
        }
        let loose = solve(&Linear3(a), OdeOptions::ode45(), y0, t).unwrap();
        for i in 0..3 {
            assert_abs_diff_eq!(loose.y[i], exact[i], epsilon = 1e-2 * scale);
        }
    }
}

#[test]
fn a_jump_is_located_and_the_step_cut_there() {
    let o = OdeOptions::tight();
    let mut ends = Vec::new();
    let located = Dopri5::new(o)
        .integrate(&Jump { locate: true }, 0.0, [0.0], 1.0, |d| {
            ends.push(d.t_end());
            true
        })
        .unwrap();
    assert_eq!(located.switches, 1);
    // y = t until 0.5, then 0.5 + 3 (t - 0.5): 2 at t = 1.
    assert_abs_diff_eq!(located.y[0], 2.0, epsilon = 1e-12);
    let nearest = ends.iter().map(|t| (t - 0.5).abs()).fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-12, "no step ends at the switch (nearest {nearest})");
    // Without modes the solver steps across the jump by rejections, and
    // pays for it in steps and accuracy.
    let blind = solve(&Jump { locate: false }, o, [0.0], 1.0).unwrap();
    assert_eq!(located.rejected, 0);
    assert!(blind.rejected > 5, "{}", blind.rejected);
    assert!((blind.y[0] - 2.0).abs() > (located.y[0] - 2.0).abs());
    assert_eq!(blind.switches, 0);
}

#[test]
fn bad_inputs_and_blow_ups_are_errors_not_spins() {
    let d = Dopri5::new(OdeOptions::ode45());
    assert!(matches!(
        d.integrate(&Decay, 1.0, [1.0], 1.0, |_| true),
        Err(ControlError::Param(_))
    ));
    assert!(matches!(
        d.integrate(&Decay, 0.0, [f64::NAN], 1.0, |_| true),
        Err(ControlError::Param(_))
    ));
    assert!(matches!(
        d.integrate(&Decay, f64::NEG_INFINITY, [1.0], 1.0, |_| true),
        Err(ControlError::Param(_))
    ));
    // y' = y^2 from 1 blows up at t = 1.
    struct Blow;
    impl OdeSystem<1> for Blow {
        fn rhs(&self, _t: f64, y: &[f64; 1], _m: Mode) -> [f64; 1] {
            [y[0] * y[0]]
        }
    }
    let e = d.integrate(&Blow, 0.0, [1.0], 2.0, |_| true).unwrap_err();
    assert!(
        matches!(e, ControlError::StepSizeUnderflow { t, .. } if (t - 1.0).abs() < 1e-3),
        "{e}"
    );
    let capped = Dopri5::new(OdeOptions::tight().with_max_steps(10).unwrap());
    assert!(matches!(
        capped.integrate(&Oscillator, 0.0, [1.0, 0.0], 100.0, |_| true),
        Err(ControlError::TooManyOdeSteps { steps: 10, .. })
    ));
    // The observer stops a run.
    let mut n = 0;
    let r = d
        .integrate(&Oscillator, 0.0, [1.0, 0.0], 100.0, |_| {
            n += 1;
            n < 3
        })
        .unwrap();
    assert!(r.stopped && r.accepted == 3 && r.t < 100.0);
    assert!(OdeOptions::ode45().with_tolerances(0.0, 1e-6).is_err());
    assert!(OdeOptions::ode45().with_tolerances(1e-3, -1.0).is_err());
    assert!(OdeOptions::ode45().with_max_step(f64::NAN).is_err());
    assert!(OdeOptions::ode45().with_max_steps(0).is_err());
}

#[test]
fn ulp_is_the_spacing_of_doubles() {
    assert_eq!(ulp(1.0), f64::EPSILON);
    assert_eq!(ulp(-2.0), 2.0 * f64::EPSILON);
    assert!(ulp(0.0) > 0.0);
    assert_eq!(1.0 + ulp(1.0), f64::from_bits(1.0f64.to_bits() + 1));
}

/// `theta' = 2 + sin(theta)`: a phase that winds, one turn every
/// `2 pi / sqrt(3)` s exactly (the integral of `1 / (2 + sin)` over a turn).
struct Winding {
    angle: bool,
}
impl OdeSystem<1> for Winding {
    fn rhs(&self, _t: f64, y: &[f64; 1], _m: Mode) -> [f64; 1] {
        [2.0 + libm::sin(y[0])]
    }
    fn is_absolute(&self, _i: usize) -> bool {
        self.angle
    }
}

#[test]
fn an_angle_is_held_to_the_absolute_tolerance_however_far_it_winds() {
    // After 50 turns the phase is exactly 100 pi. Under ode45's relative
    // rule its tolerance grows to 1e-3 of 314 rad a step; held as an
    // angle, it stays 1e-6 a step.
    let turns = 50.0;
    let t_end = turns * core::f64::consts::TAU / libm::sqrt(3.0f64);
    let exact = turns * core::f64::consts::TAU;
    let error = |angle: bool| {
        let r = solve(&Winding { angle }, OdeOptions::ode45(), [0.0], t_end).unwrap();
        ((r.y[0] - exact).abs(), r.accepted)
    };
    let (relative, relative_steps) = error(false);
    let (absolute, absolute_steps) = error(true);
    // Held as an angle: within the local tolerance summed over the steps
    // (6.7e-5 after 798 steps); under the relative rule, 35 rad off after 86.
    let bound = 1e-6 * absolute_steps as f64;
    assert!(
        absolute < bound,
        "as an angle: {absolute:e} after {absolute_steps} steps"
    );
    assert!(
        relative > 1.0,
        "relative rule: {relative:e} after {relative_steps} steps"
    );
}

/// The leading components of the dense output are the whole output's,
/// bit for bit, at the nodes and between them, and zero beyond the state.
#[test]
fn the_dense_outputs_head_is_its_leading_components() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let a = nalgebra::Matrix3::from_fn(|_, _| rng.random_range(-1.5..1.5));
    let mut checked = 0;
    Dopri5::new(OdeOptions::ode45())
        .integrate(&Linear3(a), 0.0, [1.0, -0.5, 0.25], 3.0, |d| {
            for u in [0.0, 0.13, 0.5, 0.77, 1.0] {
                let t = d.t_start() + u * (d.t_end() - d.t_start());
                let (whole, two, five) = (d.at(t), d.head_at::<2>(t), d.head_at::<5>(t));
                assert_eq!(two.map(f64::to_bits), [whole[0].to_bits(), whole[1].to_bits()]);
                assert_eq!(
                    five[..3].iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    whole.map(f64::to_bits)
                );
                assert_eq!(five[3..], [0.0, 0.0]);
                checked += 1;
            }
            true
        })
        .unwrap();
    assert!(checked >= 10, "{checked} points");
}
