//! Storage by absolute position: [`Ring`], a power-of-two ring of
//! per-position values, and [`Queue`], a FIFO of witness positions.
//!
//! Written here rather than taken from a crate: the ring is indexed by
//! absolute position (slot `l & mask`), which `VecDeque` does not offer, and
//! both are a few lines on the hot path of every step.

/// A ring of per-position values indexed by absolute position: position `l`
/// lives in slot `l & mask`. The engine keeps every live span shorter than
/// the capacity.
#[derive(Clone, Debug, Default)]
pub(super) struct Ring<T> {
    slots: Vec<T>,
}

impl<T: Copy + Default> Ring<T> {
    /// The number of slots (a power of two, or 0 before the first resize).
    #[inline]
    pub(super) fn capacity(&self) -> usize {
        self.slots.len()
    }
    #[inline]
    pub(super) fn get(&self, l: usize) -> T {
        self.slots[l & (self.slots.len() - 1)]
    }
    #[inline]
    pub(super) fn set(&mut self, l: usize, v: T) {
        let mask = self.slots.len() - 1;
        self.slots[l & mask] = v;
    }
    /// Re-places the live positions `[lo, hi)` into a ring of `capacity`
    /// slots.
    pub(super) fn resize(&mut self, capacity: usize, lo: usize, hi: usize) {
        let mut slots = vec![T::default(); capacity];
        if !self.slots.is_empty() {
            for l in lo..hi {
                slots[l & (capacity - 1)] = self.get(l);
            }
        }
        self.slots = slots;
    }
}

/// A FIFO of positions: a vector read from `head` on, emptied when drained
/// (cheaper than a ring for the short queues of witnesses).
#[derive(Clone, Debug, Default)]
pub(super) struct Queue {
    items: Vec<usize>,
    head: usize,
}

impl Queue {
    #[inline]
    pub(super) fn push_back(&mut self, l: usize) {
        self.items.push(l);
    }
    #[inline]
    pub(super) fn front(&self) -> Option<usize> {
        self.items.get(self.head).copied()
    }
    #[inline]
    pub(super) fn pop_front(&mut self) {
        self.head += 1;
        if self.head == self.items.len() {
            self.items.clear();
            self.head = 0;
        } else if self.head >= 1024 && 2 * self.head >= self.items.len() {
            self.items.drain(..self.head);
            self.head = 0;
        }
    }
    pub(super) fn clear(&mut self) {
        self.items.clear();
        self.head = 0;
    }
}
