//! A monotone bucket queue over `f32` keys quantised to whole units: a ring of stacks.
//!
//! Keys below the current bucket go into the current bucket (the expansion's keys only
//! decrease below the last popped one through interpolation rounding); keys more than the
//! ring's span ahead go into its last bucket and are re-filed when reached. Buffers keep their
//! capacity across [`BucketQueue::clear`], so a warm queue allocates nothing.

const RING: usize = 4096;

/// The queue. Pops come in non-decreasing key order up to the quantum, LIFO among equals.
#[derive(Debug)]
pub struct BucketQueue {
    /// (item, key in whole units) per bucket.
    buckets: Vec<Vec<(u32, u32)>>,
    /// Absolute key (units) of the current bucket.
    cur: u64,
    len: usize,
}

impl Default for BucketQueue {
    fn default() -> Self {
        Self {
            buckets: (0..RING).map(|_| Vec::new()).collect(),
            cur: 0,
            len: 0,
        }
    }
}

impl BucketQueue {
    /// Empties the queue, keeping capacity.
    pub fn clear(&mut self) {
        if self.len > 0 {
            self.buckets.iter_mut().for_each(Vec::clear);
        }
        self.cur = 0;
        self.len = 0;
    }

    /// Adds `item` with `key` (>= 0; saturates at `u32::MAX` units).
    #[inline]
    pub fn push(&mut self, key: f32, item: u32) {
        let units = key as u32;
        let k = (units as u64).max(self.cur).min(self.cur + RING as u64 - 1);
        self.buckets[(k as usize) & (RING - 1)].push((item, units));
        self.len += 1;
    }

    /// Removes an item of the smallest key.
    #[inline]
    pub fn pop(&mut self) -> Option<u32> {
        if self.len == 0 {
            return None;
        }
        loop {
            let b = (self.cur as usize) & (RING - 1);
            if let Some((item, units)) = self.buckets[b].pop() {
                // An item parked in the last bucket because its key was beyond the ring.
                if units as u64 > self.cur {
                    let k = (units as u64).min(self.cur + RING as u64 - 1);
                    if k > self.cur {
                        self.buckets[(k as usize) & (RING - 1)].push((item, units));
                        continue;
                    }
                }
                self.len -= 1;
                return Some(item);
            }
            self.cur += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn pops_in_key_order_including_far_keys() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let mut q = BucketQueue::default();
        let keys: Vec<f32> = (0..5000).map(|_| rng.random_range(0.0..50_000.0f32)).collect();
        for (i, &k) in keys.iter().enumerate() {
            q.push(k, i as u32);
        }
        let mut last = -1.0f32;
        let mut n = 0;
        while let Some(i) = q.pop() {
            let k = keys[i as usize].floor();
            assert!(k >= last, "key {k} after {last}");
            last = k;
            n += 1;
        }
        assert_eq!(n, keys.len());
    }
}
