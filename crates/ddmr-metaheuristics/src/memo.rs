//! [`Memo`]: an objective that remembers the values it has computed.
//!
//! Optimizers evaluate the same point more than once: candidates clamped
//! onto the same corner of the bounds, copies of the best member, a point
//! that did not move. For a costly deterministic objective (a closed-loop
//! simulation, a planner run) those repeats are pure waste; [`Memo`] answers
//! them from a table keyed by the point's exact bits, and hands only the
//! points it has not seen, each once, to the wrapped objective's
//! [`Objective::evaluate_batch`].

use core::sync::atomic::{AtomicU64, Ordering};
use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::sync::{Mutex, MutexGuard, PoisonError};

use crate::{Batch, Objective};

/// Points a [`Memo`] keeps by default (`2^16`).
pub const DEFAULT_MEMO_CAPACITY: usize = 1 << 16;

/// The key of a point: the bit patterns of its coordinates, so two points
/// share a value only when they are the same doubles (`0.0` and `-0.0`
/// are different points, as are two NaN payloads).
type Key = Box<[u64]>;

fn key(x: &[f64]) -> Key {
    x.iter().map(|v| v.to_bits()).collect()
}

/// An [`Objective`] that remembers the values of the points it has
/// evaluated and answers repeats from memory.
///
/// The wrapped objective must be a function of the point's bits alone
/// (deterministic, no state that changes between calls): then an optimizer
/// run through a `Memo` gives exactly the result it gives without one, only
/// sooner when points repeat. In a batch, the points already known and the
/// repeats within the batch are answered from memory and the remaining
/// points, each once and in their order, go to the wrapped objective's
/// [`Objective::evaluate_batch`] (with the batch's
/// [`parallel`](Batch::parallel) flag).
///
/// The table holds at most [`Memo::capacity`] points; when a new point
/// would exceed it, the table is emptied first (values never change, only
/// which repeats are free). A `Memo` is `Sync`: one `Memo` shared by
/// several runs, on several threads, lets them reuse each other's values.
///
/// ```
/// use core::sync::atomic::{AtomicUsize, Ordering};
/// use ddmr::metaheuristics::{Batch, Memo, Objective};
///
/// # fn main() -> Result<(), ddmr::metaheuristics::OptimizeError> {
/// let calls = AtomicUsize::new(0);
/// let sphere = |x: &[f64]| {
///     calls.fetch_add(1, Ordering::Relaxed);
///     x.iter().map(|v| v * v).sum::<f64>()
/// };
/// let memo = Memo::new(sphere);
/// let mut out = [0.0; 3];
/// // The third row repeats the first: two evaluations, not three.
/// memo.evaluate_batch(Batch::new(&[1.0, 2.0, 3.0, 4.0, 1.0, 2.0], 2)?, &mut out);
/// assert_eq!(out, [5.0, 25.0, 5.0]);
/// assert_eq!(calls.load(Ordering::Relaxed), 2);
/// // Known points cost nothing.
/// assert_eq!(memo.evaluate(&[3.0, 4.0]), 25.0);
/// assert_eq!((memo.hits(), memo.misses()), (2, 2));
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct Memo<O> {
    inner: O,
    capacity: usize,
    table: Mutex<HashMap<Key, f64>>,
    hits: AtomicU64,
    misses: AtomicU64,
}

impl<O: Objective> Memo<O> {
    /// `inner` with an empty table of [`DEFAULT_MEMO_CAPACITY`] points.
    pub fn new(inner: O) -> Self {
        Self {
            inner,
            capacity: DEFAULT_MEMO_CAPACITY,
            table: Mutex::new(HashMap::new()),
            hits: AtomicU64::new(0),
            misses: AtomicU64::new(0),
        }
    }

    /// At most `capacity` points in the table (0: remember nothing, every
    /// point goes to the wrapped objective). The table grows as points
    /// arrive; nothing is allocated up front.
    #[must_use]
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.capacity = capacity;
        self
    }

    /// The most points the table holds.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The wrapped objective.
    #[must_use]
    pub fn inner(&self) -> &O {
        &self.inner
    }

    /// The wrapped objective, dropping the table.
    #[must_use]
    pub fn into_inner(self) -> O {
        self.inner
    }

    /// Points answered from memory so far (known points, and repeats
    /// within a batch).
    #[must_use]
    pub fn hits(&self) -> u64 {
        self.hits.load(Ordering::Relaxed)
    }

    /// Points handed to the wrapped objective so far.
    #[must_use]
    pub fn misses(&self) -> u64 {
        self.misses.load(Ordering::Relaxed)
    }

    /// Points in the table now.
    #[must_use]
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether the table is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lock().is_empty()
    }

    /// Forgets every point (the counters stay).
    pub fn clear(&self) {
        self.lock().clear();
    }

    /// The table. A panic in another thread cannot leave it inconsistent
    /// (it is only touched by `HashMap` calls, never while the wrapped
    /// objective runs), so a poisoned lock is used as it is.
    fn lock(&self) -> MutexGuard<'_, HashMap<Key, f64>> {
        self.table.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Remembers `value` at `key`, emptying a full table first.
    fn remember(&self, table: &mut HashMap<Key, f64>, key: Key, value: f64) {
        if self.capacity == 0 {
            return;
        }
        if table.len() >= self.capacity && !table.contains_key(&key) {
            table.clear();
        }
        table.insert(key, value);
    }
}

impl<O: Objective> Objective for Memo<O> {
    fn evaluate(&self, x: &[f64]) -> f64 {
        let k = key(x);
        if let Some(&v) = self.lock().get(&k) {
            self.hits.fetch_add(1, Ordering::Relaxed);
            return v;
        }
        self.misses.fetch_add(1, Ordering::Relaxed);
        let v = self.inner.evaluate(x);
        self.remember(&mut self.lock(), k, v);
        v
    }

    fn dim(&self) -> Option<usize> {
        self.inner.dim()
    }

    fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
        let n = out.len().min(batch.len());
        let (head, tail) = out.split_at_mut(n);
        tail.fill(f64::INFINITY);
        let dim = batch.dim();
        // Each row: answered now, or the index of the first row with its
        // key among the rows that go to the wrapped objective.
        let mut pending: HashMap<Key, usize> = HashMap::new();
        let mut order: Vec<Key> = Vec::new();
        let mut source: Vec<Option<usize>> = Vec::with_capacity(n);
        let mut packed: Vec<f64> = Vec::new();
        {
            let table = self.lock();
            for (x, f) in batch.rows().take(n).zip(head.iter_mut()) {
                let k = key(x);
                if let Some(&v) = table.get(&k) {
                    *f = v;
                    source.push(None);
                    continue;
                }
                let next = order.len();
                match pending.entry(k) {
                    Entry::Occupied(e) => source.push(Some(*e.get())),
                    Entry::Vacant(e) => {
                        order.push(e.key().clone());
                        e.insert(next);
                        packed.extend_from_slice(x);
                        source.push(Some(next));
                    }
                }
            }
        }
        self.hits.fetch_add((n - order.len()) as u64, Ordering::Relaxed);
        if order.is_empty() {
            return;
        }
        self.misses.fetch_add(order.len() as u64, Ordering::Relaxed);
        let mut values = vec![f64::INFINITY; order.len()];
        // `packed` holds whole rows of `dim` values, so the shape is valid.
        if let Ok(fresh) = Batch::new(&packed, dim) {
            self.inner
                .evaluate_batch(fresh.with_parallel(batch.parallel()), &mut values);
        }
        for (f, s) in head.iter_mut().zip(&source) {
            if let Some(i) = s {
                *f = values[*i];
            }
        }
        let mut table = self.lock();
        for (k, v) in order.into_iter().zip(values) {
            self.remember(&mut table, k, v);
        }
    }
}

#[cfg(test)]
mod tests {
    use core::sync::atomic::AtomicUsize;

    use super::*;

    /// A sphere that counts the points it evaluates.
    struct Counted {
        points: AtomicUsize,
    }

    impl Objective for Counted {
        fn evaluate(&self, x: &[f64]) -> f64 {
            self.points.fetch_add(1, Ordering::Relaxed);
            x.iter().map(|v| v * v).sum()
        }
    }

    fn counted() -> Memo<Counted> {
        Memo::new(Counted {
            points: AtomicUsize::new(0),
        })
    }

    fn calls(m: &Memo<Counted>) -> usize {
        m.inner().points.load(Ordering::Relaxed)
    }

    #[test]
    fn repeats_within_and_across_batches_are_evaluated_once() {
        let m = counted();
        let rows = [1.0, 0.0, 2.0, 0.0, 1.0, 0.0, 1.0, 0.0, 3.0, 0.0];
        let mut out = [0.0; 5];
        m.evaluate_batch(Batch::new(&rows, 2).unwrap(), &mut out);
        assert_eq!(out, [1.0, 4.0, 1.0, 1.0, 9.0]);
        assert_eq!(calls(&m), 3);
        assert_eq!((m.hits(), m.misses(), m.len()), (2, 3, 3));
        m.evaluate_batch(Batch::new(&rows, 2).unwrap(), &mut out);
        assert_eq!(out, [1.0, 4.0, 1.0, 1.0, 9.0]);
        assert_eq!(calls(&m), 3);
        assert_eq!(m.evaluate(&[2.0, 0.0]), 4.0);
        assert_eq!(m.evaluate(&[0.0, 5.0]), 25.0);
        assert_eq!((calls(&m), m.hits(), m.misses()), (4, 8, 4));
    }

    #[test]
    fn keys_are_exact_bits() {
        let m = counted();
        assert_eq!(m.evaluate(&[0.0]), 0.0);
        assert_eq!(m.evaluate(&[-0.0]), 0.0);
        assert_eq!(m.evaluate(&[f64::NAN]).to_bits(), f64::NAN.to_bits());
        assert_eq!(m.evaluate(&[f64::NAN]).to_bits(), f64::NAN.to_bits());
        assert_eq!(
            m.evaluate(&[1.0 + f64::EPSILON]),
            (1.0 + f64::EPSILON) * (1.0 + f64::EPSILON)
        );
        assert_eq!(calls(&m), 4);
    }

    #[test]
    fn a_full_table_is_emptied_and_zero_capacity_remembers_nothing() {
        let m = counted().with_capacity(2);
        for x in [1.0, 2.0, 1.0, 3.0, 2.0] {
            let _ = m.evaluate(&[x]);
            assert!(m.len() <= 2);
        }
        // 1, 2 evaluated; 1 hit; 3 empties the table; 2 evaluated again.
        assert_eq!(calls(&m), 4);
        let none = counted().with_capacity(0);
        let mut out = [0.0; 3];
        none.evaluate_batch(Batch::new(&[1.0, 1.0, 1.0], 1).unwrap(), &mut out);
        assert_eq!(out, [1.0; 3]);
        // Repeats within the batch still go once; nothing stays.
        assert_eq!((calls(&none), none.len()), (1, 0));
        let _ = none.evaluate(&[1.0]);
        assert_eq!(calls(&none), 2);
    }

    #[test]
    fn short_and_long_outputs_are_filled_as_evaluate_each_fills_them() {
        let m = counted();
        let b = Batch::new(&[1.0, 2.0, 3.0], 1).unwrap();
        let mut long = [0.0; 5];
        m.evaluate_batch(b, &mut long);
        assert_eq!(long, [1.0, 4.0, 9.0, f64::INFINITY, f64::INFINITY]);
        let mut short = [0.0; 2];
        m.evaluate_batch(b, &mut short);
        assert_eq!(short, [1.0, 4.0]);
        assert_eq!(calls(&m), 3);
    }

    #[test]
    fn the_parallel_flag_reaches_the_wrapped_objective() {
        struct Flag(AtomicUsize);
        impl Objective for Flag {
            fn evaluate(&self, x: &[f64]) -> f64 {
                x[0]
            }
            fn evaluate_batch(&self, batch: Batch<'_>, out: &mut [f64]) {
                self.0.fetch_add(usize::from(batch.parallel()), Ordering::Relaxed);
                crate::evaluate_each(self, batch, out);
            }
        }
        let m = Memo::new(Flag(AtomicUsize::new(0)));
        let mut out = [0.0; 2];
        m.evaluate_batch(Batch::new(&[1.0, 2.0], 1).unwrap().with_parallel(true), &mut out);
        m.evaluate_batch(Batch::new(&[3.0, 4.0], 1).unwrap(), &mut out);
        assert_eq!(m.inner().0.load(Ordering::Relaxed), 1);
        assert_eq!(m.dim(), None);
        assert_eq!(m.into_inner().0.load(Ordering::Relaxed), 1);
    }
}
