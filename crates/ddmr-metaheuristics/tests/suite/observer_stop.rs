//! An observer that asks the run to stop ends it after the iteration it
//! observed, for every registered optimizer.

use ddmr_metaheuristics::{Budget, Observer, Progress, StopReason, TestFunction, registry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Asks to stop once it has seen iteration `at`.
struct StopAt {
    at: usize,
    seen: Vec<usize>,
}

impl Observer for StopAt {
    fn observe(&mut self, p: &Progress<'_>) {
        self.seen.push(p.iteration);
    }

    fn stop_requested(&self) -> bool {
        self.seen.last().is_some_and(|&i| i >= self.at)
    }
}

#[test]
fn an_observer_stops_every_optimizer() {
    let f = TestFunction::Sphere;
    let bounds = f.bounds(4).expect("valid");
    let budget = Budget::new(20, 1000).expect("valid");
    for entry in registry() {
        let opt = entry.optimizer();
        let mut observer = StopAt {
            at: 3,
            seen: Vec::new(),
        };
        let r = opt
            .minimize_observed(
                &|x: &[f64]| f.evaluate(x),
                &bounds,
                &budget,
                &mut ChaCha8Rng::seed_from_u64(1),
                &mut observer,
            )
            .expect("valid run");
        assert_eq!(r.stop_reason, StopReason::Stopped, "{}", opt.name());
        assert_eq!(observer.seen, [0, 1, 2, 3], "{}", opt.name());
        assert_eq!(r.history.len(), 4, "{}", opt.name());
    }
    // Stopping at iteration 0 leaves the initial population only.
    let opt = registry()[0].optimizer();
    let mut observer = StopAt {
        at: 0,
        seen: Vec::new(),
    };
    let r = opt
        .minimize_observed(
            &|x: &[f64]| f.evaluate(x),
            &bounds,
            &budget,
            &mut ChaCha8Rng::seed_from_u64(1),
            &mut observer,
        )
        .expect("valid run");
    assert_eq!((r.stop_reason, r.evaluations), (StopReason::Stopped, 20));
}
