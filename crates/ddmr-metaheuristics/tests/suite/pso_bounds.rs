//! PSO at a clamped bound: the velocity component of a coordinate clamped to
//! a bound is reversed and halved (SPSO 2011), so the particle is not pushed
//! out again and again and the swarm does not stall at the bound.

use ddmr_metaheuristics::{BoundaryHandling, Bounds, Budget, Hbpo, Optimizer, Pso};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Runs (of 20 seeds) whose best position has a coordinate exactly at the
/// upper bound +100, on a 6-D sphere centred at 80 in [-100, 100]^6 with a
/// budget of 30 x 100. The optimum (80, ..., 80) is inside, 20 from the bound.
fn stuck_runs(opt: &dyn Optimizer) -> usize {
    let bounds = Bounds::uniform(6, -100.0, 100.0).expect("valid");
    let budget = Budget::new(30, 100).expect("valid");
    let f = |x: &[f64]| x.iter().map(|v| (v - 80.0).powi(2)).sum::<f64>();
    (0..20u64)
        .filter(|&seed| {
            let r = opt
                .minimize(&f, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(seed))
                .expect("valid run");
            r.best_position.contains(&100.0)
        })
        .count()
}

/// Before the fix, 13 of 20 clamped PSO runs ended with a coordinate stuck
/// at exactly +100 (with reflection: 0 of 20); zeroing the velocity
/// component instead left 9 of 20; the damped reversal leaves 0.
#[test]
fn clamped_pso_does_not_stall_at_the_bound() {
    let clamp = stuck_runs(&Pso::default());
    let reflect = stuck_runs(&Pso::default().with_boundary(BoundaryHandling::Reflect));
    println!("PSO stuck runs: clamp {clamp}, reflect {reflect}");
    assert_eq!(reflect, 0);
    assert!(clamp <= 1, "{clamp} of 20 clamped PSO runs stuck at the bound");
}

/// HBPO's PSO phase follows the same rule. Share 0 is pure PSO (the same
/// runs); the default half-and-half split must not stall either.
#[test]
fn clamped_hbpo_does_not_stall_at_the_bound() {
    let pure = stuck_runs(&Hbpo::default().with_bwoa_share(0.0).expect("valid"));
    let half = stuck_runs(&Hbpo::default());
    println!("HBPO stuck runs: share 0 {pure}, share 0.5 {half}");
    assert!(pure <= 1, "{pure} of 20 HBPO (share 0) runs stuck at the bound");
    assert!(half <= 1, "{half} of 20 HBPO runs stuck at the bound");
}
