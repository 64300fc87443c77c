//! Optimizers written outside the crate, on the public `Step` and `Run`
//! only, run through the crate's driver: budget and stop rules, history,
//! observer, reproducibility and the error for slices of the wrong length.

use std::sync::Mutex;

use ddmr_metaheuristics::{
    BoundaryHandling, Bounds, Budget, OptimizeError, Optimizer, Progress, Run, RunOptions, Step, StopReason,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pure random search: a fresh uniform population every iteration, drawn
/// around the box by `overshoot` (a fraction of each width) on each side and
/// repaired, so the boundary handling is exercised.
struct RandomSearch {
    overshoot: f64,
    options: RunOptions,
}

impl RandomSearch {
    fn new(overshoot: f64) -> Self {
        Self {
            overshoot,
            options: RunOptions::new(),
        }
    }
}

struct Population {
    positions: Vec<f64>,
    fitness: Vec<f64>,
}

impl Step for RandomSearch {
    const NAME: &'static str = "random search";
    type State = Population;

    fn options(&self) -> RunOptions {
        self.options
    }

    fn init(&self, run: &mut Run<'_>, rng: &mut ChaCha8Rng) -> Population {
        let (positions, fitness) = run.initial_population(rng);
        Population { positions, fitness }
    }

    fn step(&self, s: &mut Population, run: &mut Run<'_>, rng: &mut ChaCha8Rng) {
        let d = run.dim();
        let bounds = run.bounds();
        for row in s.positions.chunks_exact_mut(d) {
            for (j, x) in row.iter_mut().enumerate() {
                let (lo, hi) = (bounds.lower()[j], bounds.upper()[j]);
                let margin = self.overshoot * (hi - lo);
                *x = lo - margin + (hi - lo + 2.0 * margin) * rng.random::<f64>();
            }
            run.repair(row, rng);
        }
        run.evaluate(&s.positions, &mut s.fitness);
    }
}

/// An objective that records every point and value it is asked for.
struct Recorded {
    calls: Mutex<Vec<(Vec<f64>, f64)>>,
}

impl Recorded {
    fn new() -> Self {
        Self {
            calls: Mutex::new(Vec::new()),
        }
    }

    fn calls(&self) -> Vec<(Vec<f64>, f64)> {
        self.calls.lock().map(|c| c.clone()).unwrap_or_default()
    }
}

impl ddmr_metaheuristics::Objective for Recorded {
    fn evaluate(&self, x: &[f64]) -> f64 {
        let value = x.iter().map(|v| v * v).sum::<f64>();
        if let Ok(mut calls) = self.calls.lock() {
            calls.push((x.to_vec(), value));
        }
        value
    }
}

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

#[test]
fn random_search_runs_through_the_driver_with_budget_history_and_observer() -> Result<(), OptimizeError> {
    let bounds = Bounds::uniform(2, -1.0, 1.0)?;
    let budget = Budget::new(20, 99)?;
    let mut seen: Vec<(usize, usize, f64, &'static str)> = Vec::new();
    let mut observer = |p: &Progress<'_>| seen.push((p.iteration, p.evaluations, p.best_value, p.algorithm));
    let optimizer = RandomSearch::new(0.0);
    let result = optimizer.minimize_observed(
        &sphere,
        &bounds,
        &budget,
        &mut ChaCha8Rng::seed_from_u64(11),
        &mut observer,
    )?;
    assert_eq!(optimizer.name(), "random search");
    assert_eq!(result.stop_reason, StopReason::Iterations);
    assert_eq!(result.iterations(), 99);
    assert_eq!(result.evaluations, budget.full_evaluations());
    // 2,000 uniform points in [-1, 1]^2: P(all above 0.05) = (1 - 0.05 pi / 4)^2000 < 1e-34.
    assert!(result.best_value < 0.05, "{}", result.best_value);
    assert_eq!(result.best_value, sphere(&result.best_position));
    // The observer: once after the initial population and once per iteration, in order.
    assert_eq!(seen.len(), 100);
    for (i, (iteration, evaluations, best, algorithm)) in seen.iter().enumerate() {
        assert_eq!(*iteration, i);
        assert_eq!(*evaluations, 20 * (i + 1));
        assert_eq!(best.to_bits(), result.history[i].best_value.to_bits());
        assert_eq!(*algorithm, "random search");
    }
    assert!(result.history.windows(2).all(|w| w[1].best_value <= w[0].best_value));
    Ok(())
}

#[test]
fn the_best_is_the_minimum_of_every_value_the_objective_returned() -> Result<(), OptimizeError> {
    let bounds = Bounds::uniform(3, -2.0, 2.0)?;
    let budget = Budget::new(7, 30)?;
    let objective = Recorded::new();
    let result = RandomSearch::new(0.5).minimize(&objective, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(3))?;
    let calls = objective.calls();
    assert_eq!(calls.len(), result.evaluations);
    let (best_x, best_f) = calls
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("the run evaluated something");
    assert_eq!(best_f.to_bits(), result.best_value.to_bits());
    assert_eq!(best_x, &result.best_position);
    // Half a width of overshoot on each side: about half of the
    // coordinates were drawn outside, and every one was repaired first.
    assert!(calls.iter().all(|(x, _)| x.iter().all(|v| (-2.0..=2.0).contains(v))));
    Ok(())
}

#[test]
fn the_stop_rules_apply_to_a_user_step() -> Result<(), OptimizeError> {
    let bounds = Bounds::uniform(2, -1.0, 1.0)?;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let limited = Budget::new(10, 1_000)?.with_max_evaluations(95)?;
    let r = RandomSearch::new(0.0).minimize(&sphere, &bounds, &limited, &mut rng)?;
    assert_eq!(r.stop_reason, StopReason::MaxEvaluations);
    assert_eq!(r.evaluations, 95);
    let target = Budget::new(10, 1_000)?.with_target(0.01)?;
    let r = RandomSearch::new(0.0).minimize(&sphere, &bounds, &target, &mut rng)?;
    assert_eq!(r.stop_reason, StopReason::Target);
    assert!(r.best_value <= 0.01);
    assert!(r.history[r.history.len() - 2].best_value > 0.01);
    Ok(())
}

#[test]
fn same_seed_same_bits_with_every_boundary_handling_serial_or_parallel() -> Result<(), OptimizeError> {
    let bounds = Bounds::uniform(4, -3.0, 3.0)?;
    let budget = Budget::new(16, 25)?;
    for boundary in [
        BoundaryHandling::Clamp,
        BoundaryHandling::Reflect,
        BoundaryHandling::Reinitialize,
    ] {
        let run = |parallel: bool| {
            let optimizer = RandomSearch {
                overshoot: 0.3,
                options: RunOptions::new().with_boundary(boundary).with_parallel(parallel),
            };
            optimizer.minimize(&sphere, &bounds, &budget, &mut ChaCha8Rng::seed_from_u64(8))
        };
        let (a, b, c) = (run(false)?, run(true)?, run(false)?);
        let bits = |r: &ddmr_metaheuristics::OptimizationResult| -> Vec<u64> {
            r.history
                .iter()
                .map(|h| h.best_value.to_bits())
                .chain(r.best_position.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(bits(&a), bits(&b), "{boundary:?}");
        assert_eq!(bits(&a), bits(&c), "{boundary:?}");
    }
    Ok(())
}

/// A step that calls the run with slices of the wrong length once, at
/// iteration `at` (0: in `init`).
struct Misfit {
    at: usize,
    call: usize,
}

impl Step for Misfit {
    const NAME: &'static str = "misfit";
    type State = ();

    fn init(&self, run: &mut Run<'_>, rng: &mut ChaCha8Rng) {
        run.initial_population(rng);
        if self.at == 0 {
            self.misuse(run, rng);
        }
    }

    fn step(&self, _: &mut (), run: &mut Run<'_>, rng: &mut ChaCha8Rng) {
        if run.iteration() == self.at {
            self.misuse(run, rng);
        }
    }
}

impl Misfit {
    fn misuse(&self, run: &mut Run<'_>, rng: &mut ChaCha8Rng) {
        let mut fitness = [1.0; 2];
        match self.call {
            0 => run.evaluate(&[0.0; 5], &mut fitness),
            1 => run.evaluate_selected(&[0.0; 6], &mut fitness, Some(&[true])),
            _ => run.repair(&mut [9.0; 4], rng),
        }
        if self.call < 2 {
            assert_eq!(fitness, [f64::INFINITY; 2]);
        }
    }
}

#[test]
fn slices_of_the_wrong_length_end_the_run_with_a_typed_error() -> Result<(), OptimizeError> {
    let bounds = Bounds::uniform(3, -1.0, 1.0)?;
    let budget = Budget::new(4, 10)?;
    let expected = [(5, 6), (1, 2), (4, 3)];
    for (call, (given, wants)) in expected.into_iter().enumerate() {
        for at in [0, 1, 7] {
            let mut observed = 0;
            let mut observer = |_: &Progress<'_>| observed += 1;
            let err = Misfit { at, call }
                .minimize_observed(
                    &sphere,
                    &bounds,
                    &budget,
                    &mut ChaCha8Rng::seed_from_u64(1),
                    &mut observer,
                )
                .err();
            match err {
                Some(OptimizeError::StepShape {
                    call: name,
                    given: g,
                    expected: e,
                }) => {
                    assert_eq!((g, e), (given, wants), "call {call} at {at}: {name}");
                    assert!(name.starts_with("Run::"));
                }
                other => panic!("call {call} at {at}: {other:?}"),
            }
            // The iterations before the faulty one were observed, not that one.
            assert_eq!(observed, at, "call {call}");
        }
    }
    Ok(())
}
