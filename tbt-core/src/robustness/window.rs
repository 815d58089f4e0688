//! Sliding-window aggregates with amortized O(1) work per element.
//!
//! * [`MonoDeque`]: the maximum (or minimum) of a window whose two ends only
//!   move right, kept as a deque of candidates with decreasing (increasing)
//!   values (Lemire's "streaming maximum-minimum filter"): an element is
//!   pushed once and popped once, whatever the window sizes.
//! * [`ClampQueue`]: the composition of the "clamp" functions
//!   `x ↦ max(l, min(h, x))` over a window, the aggregate behind `until`.
//!   Composition is associative but not commutative, so the window is a
//!   queue made of two stacks of partial compositions (each element is moved
//!   from the back stack to the front stack at most once).

/// The maximum (`max = true`) or minimum of a sliding window of
/// `(position, value)` pairs pushed in position order.
///
/// The candidates are `items[head..]` (a vector whose popped front is
/// dropped once it is as long as what is kept, so that every operation is
/// amortized O(1) and the room stays within a few times the window).
#[derive(Clone, Debug)]
pub(crate) struct MonoDeque {
    max: bool,
    head: usize,
    items: Vec<(usize, f64)>,
}

impl MonoDeque {
    pub(crate) fn new(max: bool) -> MonoDeque {
        MonoDeque { max, head: 0, items: Vec::new() }
    }

    /// Appends position `l` with value `v`; drops the candidates it dominates.
    #[inline]
    pub(crate) fn push(&mut self, l: usize, v: f64) {
        if self.max {
            while self.items.len() > self.head && self.items[self.items.len() - 1].1 <= v {
                self.items.pop();
            }
        } else {
            while self.items.len() > self.head && self.items[self.items.len() - 1].1 >= v {
                self.items.pop();
            }
        }
        self.items.push((l, v));
    }

    /// Forgets every position below `lo`.
    #[inline]
    pub(crate) fn pop_below(&mut self, lo: usize) {
        while self.head < self.items.len() && self.items[self.head].0 < lo {
            self.head += 1;
        }
        if self.head >= (self.items.len() - self.head).max(16) {
            self.items.drain(..self.head);
            self.head = 0;
        }
    }

    /// The candidates, oldest first: positions increase and values
    /// decrease (`max`) or increase, each candidate's value being the
    /// aggregate of every position pushed from it on.
    #[inline]
    pub(crate) fn candidates(&self) -> &[(usize, f64)] {
        &self.items[self.head..]
    }

    /// The aggregate, or `empty` if the window is empty.
    #[inline]
    pub(crate) fn get(&self, empty: f64) -> f64 {
        self.items.get(self.head).map_or(empty, |&(_, v)| v)
    }
}

/// The function `x ↦ max(l, min(h, x))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clamp {
    pub(crate) l: f64,
    pub(crate) h: f64,
}

impl Clamp {
    /// The identity.
    pub(crate) const ID: Clamp = Clamp { l: f64::NEG_INFINITY, h: f64::INFINITY };

    /// `self ∘ inner`: `max(l1, min(h1, max(l2, min(h2, x))))` is
    /// `max(max(l1, min(h1, l2)), min(min(h1, h2), x))`.
    #[inline]
    pub(crate) fn after(self, inner: Clamp) -> Clamp {
        Clamp { l: self.l.max(self.h.min(inner.l)), h: self.h.min(inner.h) }
    }
}

/// The composition `f_first ∘ … ∘ f_last` of the clamps in a FIFO window.
#[derive(Clone, Debug)]
pub(crate) struct ClampQueue {
    /// Partial compositions, oldest element on top: entry `j` is element `j`
    /// composed with every element pushed onto this stack before it (newer).
    front: Vec<Clamp>,
    /// The raw elements of the back stack, oldest first.
    back: Vec<Clamp>,
    /// The composition of `back`.
    back_all: Clamp,
    /// Position of the oldest element.
    first: usize,
}

impl ClampQueue {
    pub(crate) fn new() -> ClampQueue {
        ClampQueue { front: Vec::new(), back: Vec::new(), back_all: Clamp::ID, first: 0 }
    }

    pub(crate) fn len(&self) -> usize {
        self.front.len() + self.back.len()
    }

    /// Appends the clamp of position `l` (positions must be consecutive
    /// while the queue is not empty).
    #[inline]
    pub(crate) fn push(&mut self, l: usize, c: Clamp) {
        if self.len() == 0 {
            self.first = l;
        }
        debug_assert_eq!(self.first + self.len(), l);
        self.back.push(c);
        self.back_all = self.back_all.after(c);
    }

    /// Forgets every position below `lo`.
    #[inline]
    pub(crate) fn pop_below(&mut self, lo: usize) {
        while self.len() > 0 && self.first < lo {
            if self.front.is_empty() {
                let mut acc = Clamp::ID;
                while let Some(c) = self.back.pop() {
                    acc = c.after(acc);
                    self.front.push(acc);
                }
                self.back_all = Clamp::ID;
            }
            self.front.pop();
            self.first += 1;
        }
    }

    /// The composition of the window.
    #[inline]
    pub(crate) fn get(&self) -> Clamp {
        self.front.last().copied().unwrap_or(Clamp::ID).after(self.back_all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_queue_composes_in_order() {
        // Compare with folding the window directly, on a pseudo-random sequence.
        let vals: Vec<Clamp> = (0..200u64)
            .map(|k| {
                let a = ((k * 7919) % 97) as f64 - 48.0;
                let b = ((k * 104_729) % 89) as f64 - 44.0;
                Clamp { l: a, h: b }
            })
            .collect();
        let mut q = ClampQueue::new();
        let (mut lo, mut hi) = (0, 0);
        for step in 0..400usize {
            if step % 3 != 2 && hi < vals.len() {
                q.push(hi, vals[hi]);
                hi += 1;
            } else if lo < hi {
                lo += 1;
                q.pop_below(lo);
            }
            let want = vals[lo..hi].iter().rev().fold(Clamp::ID, |acc, c| c.after(acc));
            assert_eq!(q.get(), want, "window {lo}..{hi}");
        }
    }

    #[test]
    fn mono_deque_is_the_window_max() {
        let vals: Vec<f64> = (0..300u64).map(|k| ((k * 2_654_435_761) % 1000) as f64).collect();
        let mut d = MonoDeque::new(true);
        let mut m = MonoDeque::new(false);
        for hi in 0..vals.len() {
            d.push(hi, vals[hi]);
            m.push(hi, vals[hi]);
            let lo = hi.saturating_sub(9);
            d.pop_below(lo);
            m.pop_below(lo);
            let w = &vals[lo..=hi];
            assert_eq!(d.get(f64::NEG_INFINITY), w.iter().copied().fold(f64::NEG_INFINITY, f64::max));
            assert_eq!(m.get(f64::INFINITY), w.iter().copied().fold(f64::INFINITY, f64::min));
        }
    }
}
