//! The open list's entries: their order, and their costs kept as integers
//! that compare as [`f64::total_cmp`] orders the costs.

use std::cmp::Ordering;

/// `x`'s place in [`f64::total_cmp`]'s order, as an integer (the same
/// transform of its bits: the integers compare as the doubles do there).
#[inline]
fn order_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// The double at [`order_key`] `key` (the transform undoes itself).
#[inline]
fn from_order_key(key: i64) -> f64 {
    f64::from_bits((key ^ (((key >> 63) as u64) >> 1) as i64) as u64)
}

/// An open-list entry: smallest `f` first, then the largest `g` (both by
/// [`f64::total_cmp`], kept as their [`order_key`]s), then the oldest node.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    f: i64,
    g: i64,
    pub(crate) idx: u32,
}

impl Entry {
    /// The entry of node `idx` at `f` and `g`.
    #[inline]
    pub(crate) fn new(f: f64, g: f64, idx: u32) -> Self {
        Self {
            f: order_key(f),
            g: order_key(g),
            idx,
        }
    }

    /// Its `f`.
    #[inline]
    pub(crate) fn f(&self) -> f64 {
        from_order_key(self.f)
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl Ord for Entry {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: the greatest entry is popped first.
        other
            .f
            .cmp(&self.f)
            .then_with(|| self.g.cmp(&other.g))
            .then_with(|| other.idx.cmp(&self.idx))
    }
}

impl PartialOrd for Entry {
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_keys_compare_as_total_cmp_and_give_the_double_back() {
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_0000_dead_beef),
        ];
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push(f64::from_bits(x));
            values.push(f64::from_bits(x >> 12) * 1e-300);
        }
        for &a in &values {
            assert_eq!(from_order_key(order_key(a)).to_bits(), a.to_bits());
            for &b in values.iter().take(40) {
                assert_eq!(order_key(a).cmp(&order_key(b)), a.total_cmp(&b), "{a:e} against {b:e}");
            }
        }
    }

    #[test]
    fn entries_pop_smallest_f_then_largest_g_then_oldest() {
        let mut heap = std::collections::BinaryHeap::new();
        for (f, g, idx) in [
            (2.0, 1.0, 0),
            (1.0, 0.5, 1),
            (1.0, 0.7, 2),
            (1.0, 0.7, 3),
            (-0.0, 0.0, 4),
            (0.0, 0.0, 5),
        ] {
            heap.push(Entry::new(f, g, idx));
        }
        let order: Vec<u32> = std::iter::from_fn(|| heap.pop().map(|e| e.idx)).collect();
        // -0.0 before 0.0 (total order), then f = 1 by the larger g, the
        // older first.
        assert_eq!(order, [4, 5, 2, 3, 1, 0]);
    }
}
