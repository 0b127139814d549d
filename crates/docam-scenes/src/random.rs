//! The seeded generator every scene parameter is drawn from (ChaCha8: the same seed gives the same
//! scene on every platform), with the few draws the generator needs. Draws never panic: an empty
//! range gives its lower end.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded source of scene parameters.
#[derive(Debug, Clone)]
pub(crate) struct Draw {
    rng: ChaCha8Rng,
}

impl Draw {
    /// The generator for `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// A uniform value in [lo, hi); `lo` when the range is empty.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        if hi > lo {
            lo + (hi - lo) * self.rng.random::<f64>()
        } else {
            lo
        }
    }

    /// A uniform integer in lo..=hi; `lo` when hi < lo.
    pub(crate) fn int(&mut self, lo: usize, hi: usize) -> usize {
        if hi > lo {
            self.rng.random_range(lo..=hi)
        } else {
            lo
        }
    }

    /// True with probability `p` (clamped to [0, 1]).
    pub(crate) fn chance(&mut self, p: f64) -> bool {
        self.rng.random::<f64>() < p
    }

    /// A uniformly chosen element; `None` for an empty slice.
    pub(crate) fn pick<'a, T>(&mut self, items: &'a [T]) -> Option<&'a T> {
        if items.is_empty() {
            None
        } else {
            items.get(self.rng.random_range(0..items.len()))
        }
    }

    /// A fresh 64-bit seed for a sub-generator (noise, textures).
    pub(crate) fn seed(&mut self) -> u64 {
        self.rng.next_u64()
    }
}
