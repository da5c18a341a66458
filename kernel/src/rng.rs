//! The run's random number generator (SPEC section 4).
//!
//! One seeded `rand_xoshiro::Xoshiro256PlusPlus` per run; every random choice in the kernel
//! (lattice generation, sampling, measurement, imperfect-oracle errors) draws from it, so a
//! seed fixes the whole run on every target. The conversions below use only integer
//! arithmetic and exact float scaling, so they are bit-identical on hard- and soft-float
//! targets.

use core::fmt;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// How many rejections [`Rng::below`] tolerates before reporting
/// [`RngError::RetriesExhausted`]. One rejection has probability below `2^-32` per draw, so the
/// budget is never reached in practice; it exists so that no loop is unbounded.
pub const BELOW_RETRY_BUDGET: u32 = 64;

/// What can go wrong drawing a random number.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RngError {
    /// [`Rng::below`] was asked for a number in the empty range `[0, 0)`.
    EmptyRange,
    /// [`Rng::below`] rejected [`BELOW_RETRY_BUDGET`] draws in a row (probability below
    /// `2^-2048`; it exists so that no loop is unbounded).
    RetriesExhausted,
}

impl fmt::Display for RngError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RngError::EmptyRange => "a random index was drawn from an empty range",
            RngError::RetriesExhausted => "the random generator's rejection budget ran out",
        })
    }
}

impl core::error::Error for RngError {}

/// The run's seeded generator.
#[derive(Clone, Debug)]
pub struct Rng {
    inner: Xoshiro256PlusPlus,
}

impl Rng {
    /// A generator seeded from a `u64` (xoshiro's SplitMix64 seed expansion).
    pub fn seed_from_u64(seed: u64) -> Self {
        Rng { inner: Xoshiro256PlusPlus::seed_from_u64(seed) }
    }

    /// The next 32 random bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        (self.inner.next_u64() >> 32) as u32
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// A uniform `f32` in `[0, 1)`: 24 random bits scaled by `2^-24` (exact).
    #[inline]
    pub fn unit_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// A uniform `f64` in `[0, 1)`: 53 random bits scaled by `2^-53` (exact).
    #[inline]
    pub fn unit_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// A uniform integer in `[0, n)`, exactly unbiased (Lemire's multiply-and-reject on 64
    /// bits). `n = 0` is [`RngError::EmptyRange`].
    pub fn below(&mut self, n: u64) -> Result<u64, RngError> {
        if n == 0 {
            return Err(RngError::EmptyRange);
        }
        // Threshold 2^64 mod n: products whose low half falls below it are rejected.
        let threshold = n.wrapping_neg() % n;
        for _ in 0..BELOW_RETRY_BUDGET {
            let m = u128::from(self.next_u64()) * u128::from(n);
            if (m as u64) >= threshold {
                return Ok((m >> 64) as u64);
            }
        }
        Err(RngError::RetriesExhausted)
    }

    /// A Bernoulli draw that is true with probability `p` (quantised to `2^-24`).
    /// `p <= 0` is always false, `p >= 1` always true.
    #[inline]
    pub fn chance(&mut self, p: f32) -> bool {
        self.unit_f32() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::seed_from_u64(7);
        let mut b = Rng::seed_from_u64(7);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut c = Rng::seed_from_u64(8);
        assert_ne!(a.next_u64(), c.next_u64());
    }

    #[test]
    fn below_stays_in_range_and_hits_everything() {
        let mut r = Rng::seed_from_u64(1);
        let mut seen = [0u32; 7];
        for _ in 0..7000 {
            let v = r.below(7).unwrap_or(99) as usize;
            assert!(v < 7);
            if let Some(s) = seen.get_mut(v) {
                *s += 1;
            }
        }
        assert!(seen.iter().all(|&c| c > 800 && c < 1200), "{seen:?}");
        assert_eq!(r.below(0), Err(RngError::EmptyRange));
    }

    #[test]
    fn unit_is_half_open() {
        let mut r = Rng::seed_from_u64(3);
        for _ in 0..10_000 {
            let u = r.unit_f32();
            assert!((0.0..1.0).contains(&u));
        }
    }
}
