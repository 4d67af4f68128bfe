//! The global planner's open list: a priority queue of `(f, cell)` keys that pops the
//! smallest key exactly (f first, then the cell index), as a binary heap of all keys would,
//! but keeps only the keys of one narrow band of f in a heap.
//!
//! Keys are sorted into buckets of f by width `1 / buckets_per_unit`: the bucket of the
//! cursor is a binary heap, the next `RING` buckets are plain vectors in a ring, and keys
//! beyond them wait in a second heap. A key whose bucket is at or below the cursor goes into
//! the cursor's heap, so that heap always holds every key of bucket ≤ cursor and its top is
//! the smallest key of all. When it runs empty the cursor moves to the next bucket holding
//! keys and that bucket's vector becomes the heap.
//!
//! A* with a consistent heuristic pops f in nearly increasing order and pushes keys at most
//! a few steps' cost above the last one popped, so almost every push is an append to a
//! vector and every pop is from a heap of one bucket's keys; nothing depends on that for
//! correctness (keys below the cursor and beyond the ring are handled).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Buckets after the cursor's kept as vectors (a power of two).
const RING: usize = 1024;

/// A key: the bits of a non-negative `f64` f (which order as its value) above a cell index.
type Key = u128;

#[derive(Clone, Debug)]
pub(super) struct OpenList {
    buckets_per_unit: f64,
    /// The bucket of `current`.
    cursor: u64,
    /// Every key of bucket ≤ `cursor`.
    current: BinaryHeap<Reverse<Key>>,
    /// Keys of bucket `b` for `cursor < b < cursor + RING`, at `b % RING`.
    ring: Vec<Vec<Reverse<Key>>>,
    /// Keys in `ring`.
    in_ring: usize,
    /// Keys of bucket ≥ `cursor + RING` when pushed (some may lie within the ring's reach
    /// since the cursor moved).
    far: BinaryHeap<Reverse<Key>>,
}

impl OpenList {
    /// An empty list with buckets of f `1 / buckets_per_unit` wide (positive, finite).
    pub(super) fn new(buckets_per_unit: f64) -> Self {
        Self {
            buckets_per_unit,
            cursor: 0,
            current: BinaryHeap::new(),
            ring: vec![Vec::new(); RING],
            in_ring: 0,
            far: BinaryHeap::new(),
        }
    }

    /// Empties the list (keeping its allocations).
    pub(super) fn clear(&mut self) {
        self.current.clear();
        if self.in_ring > 0 {
            self.ring.iter_mut().for_each(Vec::clear);
        }
        self.in_ring = 0;
        self.far.clear();
        self.cursor = 0;
    }

    #[inline]
    fn bucket(&self, f: f64) -> u64 {
        // Monotone in f (a float product and a saturating conversion both are).
        (f * self.buckets_per_unit) as u64
    }

    #[inline]
    fn bucket_of(&self, key: Key) -> u64 {
        self.bucket(f64::from_bits((key >> 32) as u64))
    }

    /// Adds `cell` with priority `f` (non-negative, not NaN).
    #[inline]
    pub(super) fn push(&mut self, f: f64, cell: u32) {
        let key = (Key::from(f.to_bits()) << 32) | Key::from(cell);
        let bucket = self.bucket(f);
        if bucket <= self.cursor {
            self.current.push(Reverse(key));
        } else if bucket - self.cursor < RING as u64 {
            self.ring[bucket as usize % RING].push(Reverse(key));
            self.in_ring += 1;
        } else {
            self.far.push(Reverse(key));
        }
    }

    /// The cell of the smallest key of the current band, if it holds any (what `pop` will
    /// most likely return next).
    #[inline]
    pub(super) fn peek(&self) -> Option<u32> {
        self.current.peek().map(|&Reverse(key)| key as u32)
    }

    /// Removes and returns the cell of the smallest key.
    #[inline]
    pub(super) fn pop(&mut self) -> Option<u32> {
        loop {
            if let Some(Reverse(key)) = self.current.pop() {
                return Some(key as u32);
            }
            if !self.advance() {
                return None;
            }
        }
    }

    /// Moves the cursor to the next bucket holding keys and makes them the heap (with
    /// `current` empty). False when the list is empty.
    #[cold]
    fn advance(&mut self) -> bool {
        loop {
            if self.in_ring == 0 {
                let Some(&Reverse(key)) = self.far.peek() else {
                    return false;
                };
                self.cursor = self.bucket_of(key);
            } else {
                self.cursor += 1;
            }
            let slot = self.cursor as usize % RING;
            if !self.ring[slot].is_empty() {
                let keys = std::mem::take(&mut self.ring[slot]);
                self.in_ring -= keys.len();
                // The emptied heap's allocation serves the slot next time.
                let spare = std::mem::replace(&mut self.current, BinaryHeap::from(keys));
                self.ring[slot] = spare.into_vec();
            }
            // Far keys that the moved cursor brings within reach.
            while let Some(&Reverse(key)) = self.far.peek() {
                let bucket = self.bucket_of(key);
                if bucket.saturating_sub(self.cursor) >= RING as u64 {
                    break;
                }
                self.far.pop();
                if bucket <= self.cursor {
                    self.current.push(Reverse(key));
                } else {
                    self.ring[bucket as usize % RING].push(Reverse(key));
                    self.in_ring += 1;
                }
            }
            if !self.current.is_empty() {
                return true;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    /// Pops in the order of one binary heap of all keys, for pushes interleaved with pops
    /// the way A* makes them, and for keys below the cursor and far beyond the ring.
    #[test]
    fn pops_in_the_order_of_one_heap() {
        let mut rng = SplitMix64::new(5);
        for round in 0..40 {
            let width = [1.0, 16.0, 320.0, 0.01][round % 4];
            let mut list = OpenList::new(width);
            let mut reference = BinaryHeap::new();
            let mut last = 0.0f64;
            for _ in 0..4000 {
                let pushes = rng.next_u64() % 4;
                for _ in 0..pushes {
                    let r = rng.next_u64();
                    let f = match r % 8 {
                        // Below the last key popped, and far above it.
                        0 => last * 0.999,
                        1 => last + 1e3 * (r >> 40) as f64 / (1u64 << 24) as f64,
                        // Ties in f.
                        2 => last,
                        _ => last + (r >> 40) as f64 / (1u64 << 24) as f64,
                    };
                    let cell = (rng.next_u64() % 1000) as u32;
                    list.push(f, cell);
                    reference.push(Reverse((f.to_bits(), cell)));
                }
                if !rng.next_u64().is_multiple_of(3) {
                    let want = reference.pop().map(|Reverse((f, cell))| {
                        last = f64::from_bits(f);
                        cell
                    });
                    assert_eq!(list.pop(), want, "round {round}");
                }
            }
            while let Some(Reverse((_, cell))) = reference.pop() {
                assert_eq!(list.pop(), Some(cell));
            }
            assert_eq!(list.pop(), None);
            list.clear();
            list.push(3.0, 1);
            assert_eq!(list.pop(), Some(1));
        }
    }
}
