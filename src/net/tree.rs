//! A max segment tree for the farthest-point engine (`farthest.rs`).

use std::ops::Range;

/// A max segment tree over values `>= 0` stored in its leaves: the maximum and the
/// lowest index attaining it in O(log n), and a contiguous range of changed leaves
/// refreshed in `O(len + log n)`. It replaces a lazy max-heap: no stale entries, and
/// the ranges touched by one insertion share their ancestors.
#[derive(Clone, Debug)]
pub(crate) struct MaxTree {
    size: usize,
    node: Vec<f64>,
}

impl MaxTree {
    /// `n` leaves, all equal to `value`.
    pub fn new(n: usize, value: f64) -> MaxTree {
        let size = n.next_power_of_two().max(1);
        let mut node = vec![f64::NEG_INFINITY; 2 * size];
        node[size..size + n].fill(value);
        let mut tree = MaxTree { size, node };
        tree.refresh(0..size);
        tree
    }

    /// The leaves (index `c` is value `c`; padding leaves are `-inf`).
    pub fn leaves_mut(&mut self) -> &mut [f64] {
        &mut self.node[self.size..]
    }

    /// Leaf `c`.
    #[cfg(test)]
    pub fn leaf(&self, c: usize) -> f64 {
        self.node[self.size + c]
    }

    /// Recomputes the ancestors of the leaves in `range` (after they changed).
    pub fn refresh(&mut self, range: Range<usize>) {
        if range.is_empty() {
            return;
        }
        let (mut lo, mut hi) = ((self.size + range.start) >> 1, (self.size + range.end - 1) >> 1);
        while lo >= 1 {
            for i in lo..=hi {
                self.node[i] = self.node[2 * i].max(self.node[2 * i + 1]);
            }
            (lo, hi) = (lo >> 1, hi >> 1);
        }
    }

    /// The largest leaf.
    pub fn max(&self) -> f64 {
        self.node[1]
    }

    /// The lowest index of a largest leaf.
    pub fn argmax(&self) -> usize {
        let mut i = 1;
        while i < self.size {
            i = if self.node[2 * i] >= self.node[2 * i + 1] {
                2 * i
            } else {
                2 * i + 1
            };
        }
        i - self.size
    }
}

#[cfg(test)]
mod tests {
    use super::MaxTree;

    #[test]
    fn max_and_argmax_follow_range_updates() {
        let mut t = MaxTree::new(5, 1.0);
        assert_eq!((t.max(), t.argmax()), (1.0, 0));
        t.leaves_mut()[0] = 0.5;
        t.leaves_mut()[1] = 0.25;
        t.refresh(0..2);
        assert_eq!((t.max(), t.argmax()), (1.0, 2));
        t.leaves_mut()[2..5].fill(0.1);
        t.refresh(2..5);
        assert_eq!((t.max(), t.argmax(), t.leaf(1)), (0.5, 0, 0.25));
    }
}
