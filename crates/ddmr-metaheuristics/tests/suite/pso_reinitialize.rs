//! PSO with `BoundaryHandling::Reinitialize`: a coordinate that left the box
//! is drawn anew inside it and its velocity component is set to zero, so the
//! particle's inertia does not carry it out of the box again.

use ddmr_metaheuristics::{BoundaryHandling, Bounds, Budget, Hbpo, Optimizer, Pso};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Runs (of 20 seeds) that reach a value at most 1e-6 on a 6-D sphere
/// centred at `centre` in [-100, 100]^6 with a budget of 30 x `iterations`.
fn converged_runs(opt: &dyn Optimizer, centre: f64, iterations: usize) -> usize {
    let bounds = Bounds::uniform(6, -100.0, 100.0).expect("valid");
    let budget = Budget::new(30, iterations).expect("valid");
    let f = |x: &[f64]| x.iter().map(|v| (v - centre).powi(2)).sum::<f64>();
    (0..20u64)
        .filter(|&seed| {
            let r = opt
                .minimize(&f, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            r.best_value <= 1e-6
        })
        .count()
}

/// Decision rule: at least 18 of 20 seeds reach 1e-6 with the optimum 20
/// and 10 from the bound, with a budget of 30 x 200. Before the fix (the
/// velocity kept as it was) 10 of 20 did at 80 and none at 90, where every
/// run stalled between 50 and 1000, also with 30 x 400. After it, 20 of 20
/// at both; with 30 x 100,
/// 19 of 20 reach 1e-6 at 80 and 10 of 20 at 90 (all within 4e-5): a
/// reinitialised coordinate lands anywhere in the box, so the swarm
/// gathers near the bound more slowly than when clamped there, hence the
/// larger budget here.
#[test]
fn reinitialized_pso_converges_near_the_bound() {
    let pso = Pso::default().with_boundary(BoundaryHandling::Reinitialize);
    for centre in [80.0, 90.0] {
        let ok = converged_runs(&pso, centre, 200);
        println!("PSO reinitialize, centre {centre}: {ok} of 20 converged");
        assert!(
            ok >= 18,
            "centre {centre}: {ok} of 20 reinitialized PSO runs reached 1e-6"
        );
    }
}

/// The same for HBPO's PSO phase (share 0: pure PSO).
#[test]
fn reinitialized_hbpo_converges_near_the_bound() {
    let hbpo = Hbpo::default()
        .with_bwoa_share(0.0)
        .expect("valid")
        .with_boundary(BoundaryHandling::Reinitialize);
    for centre in [80.0, 90.0] {
        let ok = converged_runs(&hbpo, centre, 200);
        println!("HBPO (share 0) reinitialize, centre {centre}: {ok} of 20 converged");
        assert!(
            ok >= 18,
            "centre {centre}: {ok} of 20 reinitialized HBPO runs reached 1e-6"
        );
    }
}

/// For comparison, the default (clamp) and reflection, with 30 x 100.
#[test]
fn clamped_and_reflected_pso_converge_near_the_bound() {
    for mode in [BoundaryHandling::Clamp, BoundaryHandling::Reflect] {
        let pso = Pso::default().with_boundary(mode);
        for centre in [80.0, 90.0] {
            let ok = converged_runs(&pso, centre, 100);
            println!("PSO {mode:?}, centre {centre}: {ok} of 20 converged");
            assert!(ok >= 18, "{mode:?}, centre {centre}: {ok} of 20 runs reached 1e-6");
        }
    }
}
