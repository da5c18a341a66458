//! The two-amplitude model of Grover search (paper section II): exact for a phase oracle.

use super::QaaError;
use crate::math;

/// The two-amplitude model: for a phase oracle the state stays
/// `g sum_{marked} |i> + b sum_{unmarked} |i>`, so two numbers (kept in `f64`) describe it
/// exactly. `O(1)` per iterate; used as a fast path and to cross-check [`super::StateVector`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoAmplitude {
    n: f64,
    m: f64,
    /// Amplitude of each marked entry.
    pub good: f64,
    /// Amplitude of each unmarked entry.
    pub bad: f64,
}

impl TwoAmplitude {
    /// Uniform start over `n` entries with `m` marked (`m > n` or `n = 0` is
    /// [`QaaError::BadCount`]).
    pub fn new(n: u64, m: u64) -> Result<Self, QaaError> {
        if n == 0 || m > n {
            return Err(QaaError::BadCount);
        }
        let a = 1.0 / math::f64m::sqrt(n as f64);
        Ok(TwoAmplitude { n: n as f64, m: m as f64, good: a, bad: a })
    }

    /// One Grover iterate: oracle (`good -> -good`), then inversion about the mean.
    pub fn iterate(&mut self) {
        let g = -self.good;
        let mean = (self.m * g + (self.n - self.m) * self.bad) / self.n;
        self.good = 2.0 * mean - g;
        self.bad = 2.0 * mean - self.bad;
    }

    /// `k` iterates.
    pub fn iterate_k(&mut self, k: u32) {
        for _ in 0..k {
            self.iterate();
        }
    }

    /// Probability of measuring a marked entry, `m g^2`.
    pub fn probability(&self) -> f64 {
        self.m * self.good * self.good
    }
}
