//! The one seeded random-number generator of the workspace.
//!
//! Every seeded draw in the crates (random initial states, sampled Dirac-structure elements,
//! seeded test states) uses [`SeededRng`]: ChaCha with 8 rounds from RustCrypto's `chacha20`
//! crate (the block function behind `rand`'s `StdRng`, which uses 12 rounds). The stream is a
//! function of the seed alone (and of the stream number for [`SeededRng::with_stream`]):
//! the same on every platform, every thread count and every build, as the ChaCha keystream is
//! specified bit for bit (RFC 8439) and the conversion to `f64` below is ours, not a
//! distribution of a library whose algorithm might change.
//!
//! ```
//! use phs_core::rng::SeededRng;
//! let mut a = SeededRng::new(7);
//! let mut b = SeededRng::new(7);
//! let x = a.uniform();
//! assert!((0.0..1.0).contains(&x));
//! assert_eq!(x.to_bits(), b.uniform().to_bits()); // same seed, same bits
//! ```

use chacha20::ChaCha8Rng;
use chacha20::rand_core::{Rng, SeedableRng};

/// A seeded, portable generator (ChaCha8; see the [module documentation](self)).
///
/// For parallel sweeps give each case its own generator, `SeededRng::with_stream(seed, case)`
/// (or `SeededRng::new(case_seed)`), never one generator shared across threads: the numbers a
/// case draws are then independent of the schedule.
#[derive(Debug, PartialEq, Eq)]
pub struct SeededRng(ChaCha8Rng);

impl Clone for SeededRng {
    /// The same generator at the same position (its full state copied).
    fn clone(&self) -> Self {
        Self(ChaCha8Rng::deserialize_state(&self.0.serialize_state()))
    }
}

impl SeededRng {
    /// The generator of `seed` (ChaCha8 keyed by `SeedableRng::seed_from_u64`, stream 0).
    pub fn new(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }

    /// The generator of `seed` on stream `stream`: 2⁶⁴ independent streams per seed, e.g. one
    /// per case of a parallel sweep.
    pub fn with_stream(seed: u64, stream: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        r.set_stream(stream);
        Self(r)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[0, 1)`: the top 53 bits of [`Self::next_u64`] times 2⁻⁵³ (every value is a
    /// multiple of 2⁻⁵³; exact, no rounding).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)` (`lo + (hi − lo) u`, `u` from [`Self::uniform`]).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform in `[−1, 1)` (`2u − 1`, exact).
    pub fn symmetric(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }

    /// `n` values uniform in `[−scale, scale)` (`scale ·` [`Self::symmetric`], in order).
    pub fn symmetric_vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.symmetric()).collect()
    }

    /// The underlying ChaCha8 generator, for code that takes a `rand_core` generator
    /// (`chacha20::rand_core` is the version it implements).
    pub fn chacha_mut(&mut self) -> &mut ChaCha8Rng {
        &mut self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stream is pinned: the first outputs of seeds (0, stream 0) and (0, stream 1), as
    /// computed by an independent implementation of ChaCha8 (RFC 8439 block function, 64-bit
    /// counter and stream) with `seed_from_u64`'s PCG32 key expansion
    /// (`ci/chacha8_reference.py`). A change of generator, seeding or backend fails here.
    #[test]
    fn stream_is_pinned_and_conversions_are_exact() {
        let mut a = SeededRng::new(0);
        let first = [a.next_u64(), a.next_u64()];
        assert_eq!(first, [0xb585_f767_a79a_3b6c, 0x7746_a55f_bad8_c037]);
        assert_eq!(
            SeededRng::with_stream(0, 1).next_u64(),
            0xc16a_7b0f_c8d4_8f13
        );
        let mut cloned = SeededRng::new(0);
        cloned.next_u64();
        assert_eq!(cloned.clone().next_u64(), first[1]);
        let mut c = SeededRng::new(0);
        let u = c.uniform();
        assert_eq!(u, (first[0] >> 11) as f64 / 9_007_199_254_740_992.0);
        let mut d = SeededRng::new(0);
        assert_eq!(d.symmetric(), 2.0 * u - 1.0);
    }
}
