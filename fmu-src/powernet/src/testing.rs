//! Helpers for tests and benchmarks.

use std::path::PathBuf;

/// The package's data directory (engine map, cycles, vehicle definitions).
pub fn data_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/data"))
}

/// xorshift64*: reproducible pseudo-random numbers, for randomised tests and
/// benchmarks without an extra crate.
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next number in `[0, 1)` (not an iterator: it never ends).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A number in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}
