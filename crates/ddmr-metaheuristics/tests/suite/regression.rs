//! Regression values: exact fingerprints of runs recorded from the
//! pre-refactor implementation (commit a349d5a, before the step interface
//! and the generic driver), so the refactored optimizers must reproduce the
//! old ones bit for bit, HBPO composed from the BWOA and PSO steps included.
//!
//! One deliberate change since: the case "pso" was re-recorded on
//! 2026-12-15 when clamped PSO started reversing and halving the velocity
//! component of a clamped coordinate (SPSO 2011 confinement; see
//! [`Pso`]). It is the only recorded case whose result
//! changed: every other case, the two other PSO ones and the nine clamped
//! HBPO ones included (their PSO phase starts from BWOA's population and,
//! in these runs, no clamped coordinate changed the outcome), still gives
//! the pre-refactor values, which shows nothing else moved.
//!
//! A second deliberate change, on 2026-12-21: every `sin`, `cos`, `exp`,
//! `ln` and `powf` now comes from the `libm` crate instead of the standard
//! library (glibc gives a different last bit on CPUs with and without FMA;
//! docs/architecture.md, "Determinism"). It moves the test functions
//! (Rastrigin's and Ackley's cosines and exponentials, Schwefel's sine),
//! BWOA's spiral, SSA's `c1` and FPA's Levy scale. Seven cases were
//! re-recorded (fpa, hbpo_share03, hbpo_reflect_par, hbpo_target,
//! pso_clamp_v, csa_reject, bwoa_nongreedy); the other fifteen still give
//! their old values.
//!
//! A third, on 2026-12-24: PSO with `BoundaryHandling::Reinitialize` sets a
//! reinitialised coordinate's velocity component to zero (see [`Pso`]). The
//! one case with a reinitialising PSO phase, hbpo_reinit, was re-recorded;
//! every other case gives its values of before.

use ddmr_metaheuristics::{
    BoundaryHandling, Budget, Bwoa, Csa, Fpa, Hbpo, OptimizationResult, Optimizer, Pso, Ssa, StopReason, TestFunction,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// FNV-1a over the bits of everything in a result but the wall time.
fn fingerprint(r: &OptimizationResult) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: u64| {
        for b in v.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    eat(r.best_value.to_bits());
    for x in &r.best_position {
        eat(x.to_bits());
    }
    for p in &r.history {
        eat(p.iteration as u64);
        eat(p.evaluations as u64);
        eat(p.best_value.to_bits());
    }
    eat(r.evaluations as u64);
    eat(match r.stop_reason {
        StopReason::Iterations => 1,
        StopReason::MaxEvaluations => 2,
        StopReason::Target => 3,
        StopReason::Stall => 4,
        _ => 5,
    });
    h
}

fn run(opt: &dyn Optimizer, f: TestFunction, dim: usize, budget: &Budget, seed: u64) -> OptimizationResult {
    opt.minimize(
        &|x: &[f64]| f.evaluate(x),
        &f.bounds(dim).expect("valid"),
        budget,
        &mut ChaCha8Rng::seed_from_u64(seed),
    )
    .expect("valid run")
}

/// (case name, optimizer, function, dimension, budget, seed).
type Case = (&'static str, Box<dyn Optimizer>, TestFunction, usize, Budget, u64);

fn cases() -> Vec<Case> {
    let b = |n, i| Budget::new(n, i).expect("valid");
    vec![
        (
            "pso",
            Box::new(Pso::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "fpa",
            Box::new(Fpa::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "csa",
            Box::new(Csa::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "ssa",
            Box::new(Ssa::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "bwoa",
            Box::new(Bwoa::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "hbpo",
            Box::new(Hbpo::default()),
            TestFunction::Rosenbrock,
            5,
            b(12, 30),
            1,
        ),
        (
            "hbpo_ackley",
            Box::new(Hbpo::default()),
            TestFunction::Ackley,
            4,
            b(10, 41),
            3,
        ),
        (
            "hbpo_share03",
            Box::new(Hbpo::default().with_bwoa_share(0.3).expect("valid")),
            TestFunction::Rastrigin,
            3,
            b(9, 20),
            5,
        ),
        (
            "hbpo_reinit",
            Box::new(Hbpo::default().with_boundary(BoundaryHandling::Reinitialize)),
            TestFunction::Schwefel226,
            3,
            b(8, 25),
            2,
        ),
        (
            "hbpo_reflect_par",
            Box::new(
                Hbpo::default()
                    .with_boundary(BoundaryHandling::Reflect)
                    .with_parallel(true),
            ),
            TestFunction::Griewank,
            3,
            b(8, 25),
            4,
        ),
        (
            "hbpo_maxeval",
            Box::new(Hbpo::default()),
            TestFunction::Rastrigin,
            3,
            b(10, 40).with_max_evaluations(137).expect("valid"),
            6,
        ),
        (
            "hbpo_maxeval_in_bwoa",
            Box::new(Hbpo::default()),
            TestFunction::Rastrigin,
            3,
            b(10, 40).with_max_evaluations(95).expect("valid"),
            6,
        ),
        (
            "hbpo_target",
            Box::new(Hbpo::default()),
            TestFunction::Sphere,
            3,
            b(10, 200).with_target(1e-3).expect("valid"),
            7,
        ),
        (
            "hbpo_stall",
            Box::new(Hbpo::default()),
            TestFunction::Rastrigin,
            2,
            b(6, 300).with_stall_limit(5).expect("valid"),
            8,
        ),
        (
            "pso_clamp_v",
            Box::new(Pso::default().with_velocity_clamp(0.2).expect("valid")),
            TestFunction::Ackley,
            4,
            b(10, 20),
            9,
        ),
        (
            "fpa_reinit",
            Box::new(Fpa::default().with_boundary(BoundaryHandling::Reinitialize)),
            TestFunction::Schwefel226,
            4,
            b(10, 20),
            9,
        ),
        (
            "csa_reject",
            Box::new(Csa::default().with_reject_infeasible(true)),
            TestFunction::Schwefel226,
            3,
            b(10, 20).with_max_evaluations(150).expect("valid"),
            10,
        ),
        (
            "ssa_leaders",
            Box::new(Ssa::default().with_leaders(3).expect("valid")),
            TestFunction::Griewank,
            4,
            b(10, 20).with_stall_limit(3).expect("valid"),
            11,
        ),
        (
            "bwoa_nongreedy",
            Box::new(Bwoa::default().with_greedy_selection(false)),
            TestFunction::Ackley,
            4,
            b(10, 20).with_target(0.5).expect("valid"),
            12,
        ),
        (
            "pso_one_iter",
            Box::new(Pso::default()),
            TestFunction::Sphere,
            2,
            b(3, 1),
            13,
        ),
        (
            "hbpo_custom",
            Box::new(
                Hbpo::default()
                    .with_pso(
                        Pso::default()
                            .with_inertia(0.7)
                            .expect("valid")
                            .with_velocity_clamp(0.3)
                            .expect("valid"),
                    )
                    .with_bwoa(Bwoa::default().with_greedy_selection(false)),
            ),
            TestFunction::Ackley,
            3,
            b(8, 30),
            14,
        ),
        (
            "hbpo_one_iter",
            Box::new(Hbpo::default()),
            TestFunction::Sphere,
            2,
            b(3, 1),
            13,
        ),
    ]
}

/// (case, best value, evaluations, fingerprint) as printed by the
/// pre-refactor code at commit a349d5a, but for "pso" (see the module docs).
const RECORDED: &[(&str, f64, usize, u64)] = &[
    // Re-recorded 2026-12-21 where the values changed when `libm` replaced
    // the standard library's transcendental functions (see the module
    // comment).
    // Re-recorded 2026-12-15 for the velocity reversal at clamped bounds;
    // at a349d5a: ("pso", 1.746872594427637e2, 372, 0x9b4e1b60c5a49a76).
    ("pso", 1.3521216323537353e3, 372, 0xc745d358c8e43d7e),
    ("fpa", 5.023719495799931e3, 372, 0x902b65070735586d),
    ("csa", 3.86962015975587e5, 372, 0xed791a21e15d36c4),
    ("ssa", 1.0517332418959204e3, 372, 0x48a50775f60362a2),
    ("bwoa", 3.948458971882503e0, 372, 0x900ce8d4f7a3857f),
    ("hbpo", 3.9601476987786843e0, 372, 0x40d8c80e83ade050),
    ("hbpo_ackley", 6.185718604001522e-12, 420, 0x054c992b696ad67e),
    ("hbpo_share03", 6.1762183598796945e0, 189, 0x4d312b434e08c890),
    // Re-recorded 2026-12-24 for the zeroed velocity of a reinitialised
    // coordinate; before: ("hbpo_reinit", -1.1359361930944144e3, 208, 0x244afba04f374cf1).
    ("hbpo_reinit", -1.1376195220269758e3, 208, 0xa5034d57be9b3175),
    ("hbpo_reflect_par", 1.2532616077245984e-2, 208, 0x959481b93fdb82f4),
    ("hbpo_maxeval", 3.141957094499048e-7, 137, 0x4f38ca5209306792),
    ("hbpo_maxeval_in_bwoa", 2.9093133881328725e0, 95, 0xa4ff6aa1efcaeb1c),
    ("hbpo_target", 9.468439355112691e-4, 110, 0x0f691d2d43bc6566),
    ("hbpo_stall", 0e0, 174, 0xbc226caae5b422b7),
    ("pso_clamp_v", 2.078160929623739e0, 210, 0xff06e96654b80427),
    ("fpa_reinit", -1.3023810212048074e3, 210, 0xedb2b9c8ee2ebbc2),
    ("csa_reject", -7.314210240816772e2, 150, 0xf497de9546847e9a),
    ("ssa_leaders", 2.0397204062262563e1, 50, 0xc6dec2f19ac0123d),
    ("bwoa_nongreedy", 1.5499940494216435e-2, 100, 0xaf10f4d578a7c984),
    ("pso_one_iter", 3.9360307620124254e3, 6, 0x1c4ae1c3805bbb7c),
    ("hbpo_custom", 4.468574856437795e-1, 248, 0x27742c519b9e0eac),
    ("hbpo_one_iter", 9.269876295042991e1, 6, 0x03d18ef90e9cc352),
];

/// Runs the recorded cases whose name `select` accepts and checks them
/// against the recorded values; returns how many were checked.
fn check(select: impl Fn(&str) -> bool) -> usize {
    let cases = cases();
    assert_eq!(RECORDED.len(), cases.len());
    let mut failures = Vec::new();
    let mut checked = 0;
    for ((name, opt, f, dim, budget, seed), &(recorded, value, evaluations, print)) in cases.iter().zip(RECORDED) {
        assert_eq!(*name, recorded);
        if !select(name) {
            continue;
        }
        checked += 1;
        let r = run(opt.as_ref(), *f, *dim, budget, *seed);
        let line = format!(
            "(\"{name}\", {:e}, {}, {:#018x}),",
            r.best_value,
            r.evaluations,
            fingerprint(&r)
        );
        println!("{line}");
        if r.best_value.to_bits() != value.to_bits() || r.evaluations != evaluations || fingerprint(&r) != print {
            failures.push(line);
        }
    }
    assert!(
        failures.is_empty(),
        "runs differ from the recorded ones:\n{}",
        failures.join("\n")
    );
    checked
}

/// HBPO composed from the BWOA and PSO steps gives the pre-refactor HBPO's
/// runs: every split, hand-over, stop rule and boundary mode recorded.
#[test]
fn hbpo_through_composition_equals_the_pre_refactor_hbpo() {
    assert_eq!(check(|name| name.starts_with("hbpo")), 11);
}

/// The five other optimizers through the generic driver give the pre-refactor runs.
#[test]
fn the_other_optimizers_equal_the_pre_refactor_ones() {
    assert_eq!(check(|name| !name.starts_with("hbpo")), 11);
}
