//! Convergence on the benchmark functions with the paper's parameters.
//!
//! Every asserted threshold was measured first (values in the comments, for
//! the seeds used here) and then given a margin; none was loosened to make an
//! algorithm pass. Where an algorithm is weak the test records how weak.

use crate::strategies;

use ddmr_metaheuristics::{Budget, Csa, Optimizer, Summary, TestFunction};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use strategies::all_optimizers;

/// (best of the initial population, final best) for each seed.
fn runs(
    opt: &dyn Optimizer,
    objective: &(dyn Fn(&[f64]) -> f64 + Sync),
    f: TestFunction,
    dim: usize,
    budget: &Budget,
    seeds: u64,
) -> Vec<(f64, f64, Vec<f64>)> {
    let bounds = f.bounds(dim).expect("valid");
    (0..seeds)
        .map(|seed| {
            let r = opt
                .minimize(
                    &|x: &[f64]| objective(x),
                    &bounds,
                    budget,
                    &mut ChaCha8Rng::seed_from_u64(seed),
                )
                .expect("valid run");
            (r.history[0].best_value, r.best_value, r.best_position)
        })
        .collect()
}

/// 10-D sphere on [-100, 100]^10, 30 agents x 500 iterations, seeds 0..3.
///
/// Measured (worst final value over the seeds; smallest improvement factor
/// initial best / final best):
///
/// | algorithm | worst final | smallest factor |
/// |---|---|---|
/// | PSO  | 8.0e-30  | 1.7e33 |
/// | FPA  | 7.7e-9   | 1.8e12 |
/// | CSA  | 6.6e2    | 25 (the paper's AP = 0.8 makes it mostly random search) |
/// | SSA  | 1.0e-9   | 1.6e13 |
/// | BWOA | 0 exactly | infinite (its moves scale positions towards the origin) |
/// | HBPO | 2.0e-221 | 6.9e224 |
#[test]
fn sphere_10d() {
    let f = TestFunction::Sphere;
    let budget = Budget::new(30, 500).expect("valid");
    // (worst final value allowed, smallest factor required); CSA's final
    // value is not bounded: it does not converge with the paper's parameters.
    let expect = [
        ("PSO", 1e-6, 1e25),
        ("FPA", 1e-7, 1e10),
        ("CSA", f64::INFINITY, 8.0),
        ("SSA", 1e-6, 1e10),
        ("BWOA", 0.0, f64::INFINITY),
        ("HBPO", 1e-6, 1e100),
    ];
    for (opt, (name, worst_allowed, factor)) in all_optimizers().iter().zip(expect) {
        assert_eq!(opt.name(), name);
        let r = runs(opt.as_ref(), &|x| f.evaluate(x), f, 10, &budget, 3);
        let worst = r.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
        let smallest = r.iter().map(|r| r.0 / r.1).fold(f64::INFINITY, f64::min);
        eprintln!("sphere_10d {name}: worst {worst:e}, smallest factor {smallest:e}");
        assert!(worst <= worst_allowed, "{name}: worst final {worst:e}");
        assert!(smallest >= factor, "{name}: improvement factor {smallest:e}");
    }
}

/// CSA's weakness above comes from the paper's parameters, not from the
/// algorithm: with Askarzadeh's own AP = 0.1 and fl = 2 the same runs reach
/// a worst final value of 3.1e-4 (measured) instead of 6.6e2.
#[test]
fn csa_with_askarzadehs_parameters() {
    let f = TestFunction::Sphere;
    let budget = Budget::new(30, 500).expect("valid");
    let csa = Csa::default()
        .with_awareness_probability(0.1)
        .and_then(|c| c.with_flight_length(2.0))
        .expect("valid");
    let r = runs(&csa, &|x| f.evaluate(x), f, 10, &budget, 3);
    let worst = r.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
    eprintln!("CSA with AP = 0.1, fl = 2: worst {worst:e}");
    assert!(worst < 1e-2, "{worst:e}");
}

/// BWOA's movement rules (eq. 20, 22) scale positions rather than
/// differences, so they pull towards the origin; shift the sphere's optimum
/// to x_i = 37 and BWOA stalls far from it while the others still converge.
///
/// Measured (median final value over seeds 0..3): PSO 0 (37 is exact),
/// FPA 7.8e-10, CSA 5.6e2, SSA 1.2e-9, BWOA 3.3e3, HBPO 8.2e-16 (its PSO phase
/// recovers from what BWOA hands over).
#[test]
fn shifted_sphere_exposes_bwoas_origin_bias() {
    let f = TestFunction::Sphere;
    let shifted = |x: &[f64]| x.iter().map(|v| (v - 37.0).powi(2)).sum::<f64>();
    let budget = Budget::new(30, 500).expect("valid");
    // Median final value: at most (PSO, FPA, CSA, SSA, HBPO) / at least (BWOA).
    let limits = [1e-10, 1e-6, f64::INFINITY, 1e-6, f64::NAN, 1e-10];
    for (opt, limit) in all_optimizers().iter().zip(limits) {
        let r = runs(opt.as_ref(), &shifted, f, 10, &budget, 3);
        let finals: Vec<f64> = r.iter().map(|r| r.1).collect();
        let median = Summary::of(&finals).expect("valid").median;
        eprintln!("shifted sphere {}: median {median:e}", opt.name());
        if opt.name() == "BWOA" {
            assert!(median > 1e2, "BWOA median {median:e}");
        } else {
            assert!(median <= limit, "{}: median {median:e}", opt.name());
        }
    }
}

/// 2-D Rastrigin and Ackley, the paper's 30 x 100, seeds 0..20: in how many
/// runs the best point lies in the global basin (every |x_i| < 0.5).
///
/// Measured: Rastrigin PSO 20, FPA 20, CSA 13, SSA 13, BWOA 20, HBPO 20;
/// Ackley PSO 20, FPA 20, CSA 14, SSA 20, BWOA 20, HBPO 20. Asserted with a
/// margin of two runs; CSA and SSA find the basin only in most runs.
#[test]
fn global_basin_of_rastrigin_and_ackley_2d() {
    let budget = Budget::new(30, 100).expect("valid");
    let minimum = [
        (TestFunction::Rastrigin, [18, 18, 11, 11, 18, 18]),
        (TestFunction::Ackley, [18, 18, 12, 18, 18, 18]),
    ];
    for (f, mins) in minimum {
        for (opt, min) in all_optimizers().iter().zip(mins) {
            let r = runs(opt.as_ref(), &|x| f.evaluate(x), f, 2, &budget, 20);
            let hits = r.iter().filter(|r| r.2.iter().all(|v| v.abs() < 0.5)).count();
            eprintln!("{} {}: {hits} of 20 in the global basin", f.name(), opt.name());
            assert!(hits >= min, "{} {}: {hits} of 20", f.name(), opt.name());
        }
    }
}
