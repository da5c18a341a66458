//! The simulated register (SPEC section 3, paper section II and Algorithms 1 and 2).
//!
//! [`StateVector`] holds `2^n` amplitudes `Complex<f32>` in caller-lent storage (no `2^n x 2^n`
//! matrix anywhere; every operation is `O(2^n)` time). The Grover iterate is
//! `Q = -W S_0 W S_chi`: the phase oracle `S_chi` (`-1` on marked entries) followed by the
//! inversion about the mean `a_i -> 2 <a> - a_i`.
//!
//! Both passes are fused: one read-only pass computes the signed sum `sum_i s_i a_i`
//! (`s_i = -1` on marked entries), then each iterate is one read-modify-write pass that writes
//! `a_i' = 2 mean - s_i a_i` and accumulates the next signed sum on the way, so `k` iterates
//! cost `k + 1` passes over the buffer. Each 128-entry block expands its mask words into a
//! small on-stack buffer of `+-1` signs, then runs a dense loop with eight interleaved sum
//! lanes (it vectorises); block sums combine in a pairwise cascade (error `O(log N)` ulps).
//! The order of every operation is fixed, so results are bit-identical on every target.

use super::{MarkedSet, QaaError};
use crate::math;
use crate::rng::Rng;
use num_complex::Complex;

/// One amplitude.
pub type Amp = Complex<f32>;

/// Largest register the simulator accepts (`2^MAX_QUBITS` amplitudes).
pub const MAX_QUBITS: u32 = 26;

/// Pairwise (cascade) summation of block sums: level `j` holds the sum of `2^j` blocks.
#[derive(Clone, Copy)]
struct Cascade {
    levels: [Amp; 32],
    count: u32,
}

impl Cascade {
    fn new() -> Self {
        Cascade { levels: [Amp::new(0.0, 0.0); 32], count: 0 }
    }

    #[inline]
    fn push(&mut self, v: Amp) {
        let mut carry = v;
        let mut c = self.count;
        for slot in self.levels.iter_mut() {
            if c & 1 == 0 {
                *slot = carry;
                break;
            }
            carry = *slot + carry;
            *slot = Amp::new(0.0, 0.0);
            c >>= 1;
        }
        self.count = self.count.wrapping_add(1);
    }

    fn total(&self) -> Amp {
        let mut s = Amp::new(0.0, 0.0);
        let mut c = self.count;
        for slot in self.levels.iter() {
            if c & 1 == 1 {
                s += *slot;
            }
            c >>= 1;
        }
        s
    }
}

/// Entries summed into the same eight lanes before one pairwise-cascade push (also the
/// length of the on-stack sign buffer: `4 * BLOCK` bytes).
const BLOCK: usize = 128;

/// Combine eight lanes pairwise, in a fixed order.
#[inline(always)]
fn lanes_total(re: &[f32; 8], im: &[f32; 8]) -> Amp {
    let r = ((re[0] + re[4]) + (re[2] + re[6])) + ((re[1] + re[5]) + (re[3] + re[7]));
    let i = ((im[0] + im[4]) + (im[2] + im[6])) + ((im[1] + im[5]) + (im[3] + im[7]));
    Amp::new(r, i)
}

/// `1 << j` for `j < 32` (a constant vector, so the expansion below vectorises without
/// variable shifts). Evaluated at compile time: an out-of-range index here would fail the
/// build, never panic at run time.
#[allow(clippy::indexing_slicing)]
const BITS: [u32; 32] = {
    let mut b = [0u32; 32];
    let mut j = 0;
    while j < 32 {
        b[j] = 1 << j;
        j += 1;
    }
    b
};

/// Expand a block's mask words into signs `s_j = -1` (marked) or `+1`.
#[inline(always)]
fn expand_signs(words: &[u32], signs: &mut [f32; BLOCK]) {
    for (chunk, &w) in signs.chunks_mut(32).zip(words) {
        for (s, bit) in chunk.iter_mut().zip(BITS) {
            *s = if w & bit != 0 { -1.0 } else { 1.0 };
        }
    }
}

/// `sum_j s_j a_j` over one block, eight interleaved lanes.
#[inline(always)]
fn block_signed_sum(block: &[Amp], signs: &[f32; BLOCK]) -> Amp {
    let mut re = [0.0f32; 8];
    let mut im = [0.0f32; 8];
    for (group, sg) in block.chunks(8).zip(signs.chunks(8)) {
        for (((a, s), r), i) in group.iter().zip(sg).zip(re.iter_mut()).zip(im.iter_mut()) {
            *r += s * a.re;
            *i += s * a.im;
        }
    }
    lanes_total(&re, &im)
}

/// Plain sum of one block, eight interleaved lanes.
#[inline(always)]
fn block_sum(block: &[Amp]) -> Amp {
    let mut re = [0.0f32; 8];
    let mut im = [0.0f32; 8];
    for group in block.chunks(8) {
        for ((a, r), i) in group.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
            *r += a.re;
            *i += a.im;
        }
    }
    lanes_total(&re, &im)
}

/// `2^n` amplitudes in caller-lent storage.
#[derive(Debug)]
pub struct StateVector<'a> {
    amps: &'a mut [Amp],
    qubits: u32,
    /// Every amplitude is exactly the uniform value `1 / sqrt(N)` (set by
    /// [`StateVector::uniform`]), so the first signed sum is `(N - 2m) / sqrt(N)` without a
    /// pass over the buffer.
    is_uniform: bool,
}

impl<'a> StateVector<'a> {
    /// A register of `qubits` qubits over the first `2^qubits` entries of `buf`, set to the
    /// uniform superposition. `qubits > MAX_QUBITS` is [`QaaError::TooManyQubits`], a short
    /// buffer [`QaaError::BufferTooSmall`].
    pub fn new(buf: &'a mut [Amp], qubits: u32) -> Result<Self, QaaError> {
        if qubits > MAX_QUBITS {
            return Err(QaaError::TooManyQubits { qubits, max: MAX_QUBITS });
        }
        let n = 1usize << qubits;
        let have = buf.len();
        let amps = buf.get_mut(..n).ok_or(QaaError::BufferTooSmall { need: n, have })?;
        let mut s = StateVector { amps, qubits, is_uniform: false };
        s.uniform();
        Ok(s)
    }

    /// Number of qubits `n`.
    pub fn qubits(&self) -> u32 {
        self.qubits
    }

    /// Number of amplitudes `N = 2^n`.
    pub fn len(&self) -> usize {
        self.amps.len()
    }

    /// Always false (a register has at least one amplitude).
    pub fn is_empty(&self) -> bool {
        self.amps.is_empty()
    }

    /// The amplitudes.
    pub fn amplitudes(&self) -> &[Amp] {
        self.amps
    }

    /// The amplitudes, writable (for tests and custom states).
    pub fn amplitudes_mut(&mut self) -> &mut [Amp] {
        self.is_uniform = false;
        self.amps
    }

    /// Walsh-Hadamard transform of `|0...0>`: every amplitude `1 / sqrt(N)` (Alg. 2 line 10).
    pub fn uniform(&mut self) {
        let a = self.uniform_amplitude();
        self.amps.iter_mut().for_each(|x| *x = Amp::new(a, 0.0));
        self.is_uniform = true;
    }

    fn uniform_amplitude(&self) -> f32 {
        1.0 / math::sqrt(self.amps.len() as f32)
    }

    fn check(&self, marked: &MarkedSet<'_>) -> Result<(), QaaError> {
        if marked.len() == self.amps.len() {
            Ok(())
        } else {
            Err(QaaError::SizeMismatch { state: self.amps.len(), marked: marked.len() })
        }
    }

    /// `N - 2m`, the sum of the signs: exact in integers, rounded once to `f32` (so exact for
    /// registers up to `2^24` entries, correctly rounded up to [`MAX_QUBITS`]).
    fn unmarked_minus_marked(&self, marked: &MarkedSet<'_>) -> f32 {
        (self.amps.len() as i64 - 2 * marked.count() as i64) as f32
    }

    /// `sum_i s_i a_i` with `s_i = -1` on marked entries.
    fn signed_sum(&self, marked: &MarkedSet<'_>) -> Amp {
        let mut c = Cascade::new();
        let mut signs = [1.0f32; BLOCK];
        for (block, words) in self.amps.chunks(BLOCK).zip(marked.words().chunks(BLOCK / 32)) {
            expand_signs(words, &mut signs);
            c.push(block_signed_sum(block, &signs));
        }
        c.total()
    }

    /// The phase oracle alone: negate every marked amplitude.
    pub fn phase_oracle(&mut self, marked: &MarkedSet<'_>) -> Result<(), QaaError> {
        self.check(marked)?;
        self.is_uniform = false;
        for (i, a) in self.amps.iter_mut().enumerate() {
            if marked.contains(i) {
                *a = -*a;
            }
        }
        Ok(())
    }

    /// The inversion about the mean alone: `a_i -> 2 <a> - a_i`.
    pub fn invert_about_mean(&mut self) {
        let mut c = Cascade::new();
        for block in self.amps.chunks(BLOCK) {
            c.push(block_sum(block));
        }
        let two_mean = c.total() * (2.0 / self.amps.len() as f32);
        self.amps.iter_mut().for_each(|a| *a = two_mean - *a);
        self.is_uniform = false;
    }

    /// One fused pass: `a_i <- two_mean - s_i a_i`, returning the new signed sum.
    ///
    /// The new signed sum needs no second signed accumulation:
    /// `sum_i s_i a_i' = two_mean sum_i s_i - sum_i a_i = two_mean (N - 2m) - sum_i a_i`,
    /// with the plain sum of the old amplitudes taken on the way through the block.
    fn fused_pass(&mut self, marked: &MarkedSet<'_>, two_mean: Amp) -> Amp {
        let mut c = Cascade::new();
        let mut signs = [1.0f32; BLOCK];
        for (block, words) in self.amps.chunks_mut(BLOCK).zip(marked.words().chunks(BLOCK / 32)) {
            expand_signs(words, &mut signs);
            let mut re = [0.0f32; 8];
            let mut im = [0.0f32; 8];
            for (group, sg) in block.chunks_mut(8).zip(signs.chunks(8)) {
                for (((a, s), r), i) in group.iter_mut().zip(sg).zip(re.iter_mut()).zip(im.iter_mut()) {
                    *r += a.re;
                    *i += a.im;
                    // s = +-1, so s * x is exact: the same bits as a sign flip.
                    *a = Amp::new(two_mean.re - s * a.re, two_mean.im - s * a.im);
                }
            }
            c.push(lanes_total(&re, &im));
        }
        two_mean * self.unmarked_minus_marked(marked) - c.total()
    }

    /// Apply the Grover iterate `Q` `k` times (Alg. 2 lines 12-14; Alg. 1 lines 9-11).
    /// `k` iterates are `k` oracle calls in SPEC 3's accounting; the caller counts them.
    pub fn grover(&mut self, marked: &MarkedSet<'_>, k: u32) -> Result<(), QaaError> {
        self.grover_observed(marked, k, |_| ())
    }

    /// [`StateVector::grover`], calling `after(j)` once iterate `j` (1-based) is done, for
    /// progress reports on long runs. The arithmetic is the same as `grover`'s, bit for bit.
    pub fn grover_observed<F: FnMut(u32)>(
        &mut self,
        marked: &MarkedSet<'_>,
        k: u32,
        mut after: F,
    ) -> Result<(), QaaError> {
        self.check(marked)?;
        if k == 0 {
            return Ok(());
        }
        let scale = 2.0 / self.amps.len() as f32;
        let mut sum = if self.is_uniform {
            // N - 2m copies of 1/sqrt(N).
            Amp::new(self.unmarked_minus_marked(marked) * self.uniform_amplitude(), 0.0)
        } else {
            self.signed_sum(marked)
        };
        self.is_uniform = false;
        for j in 0..k {
            sum = self.fused_pass(marked, sum * scale);
            after(j + 1);
        }
        Ok(())
    }

    /// Probability of measuring a marked entry under the Born rule:
    /// `sum_{i marked} |a_i|^2 / sum_i |a_i|^2`, the distribution [`StateVector::measure`]
    /// samples. Dividing by the norm removes the `f32` iterate's drift of the norm (1.0000517
    /// after the optimal 3216 iterates at n = 24), and the result is never above 1: the
    /// marked and unmarked sums are both non-negative and the division rounds monotonically.
    /// A zero state is [`QaaError::ZeroState`].
    pub fn probability(&self, marked: &MarkedSet<'_>) -> Result<f32, QaaError> {
        self.check(marked)?;
        let (mut hit, mut miss) = (Cascade::new(), Cascade::new());
        for (block, words) in self.amps.chunks(BLOCK).zip(marked.words().chunks(BLOCK / 32)) {
            let (mut h, mut m) = (0.0f32, 0.0f32);
            for (chunk, &w) in block.chunks(32).zip(words) {
                for (j, a) in chunk.iter().enumerate() {
                    if (w >> j) & 1 == 1 {
                        h += a.norm_sqr();
                    } else {
                        m += a.norm_sqr();
                    }
                }
            }
            hit.push(Amp::new(h, 0.0));
            miss.push(Amp::new(m, 0.0));
        }
        let (h, m) = (hit.total().re, miss.total().re);
        let total = h + m;
        if total.is_nan() || total <= 0.0 {
            return Err(QaaError::ZeroState);
        }
        Ok(h / total)
    }

    /// Total probability `sum_i |a_i|^2` (1 up to rounding).
    pub fn norm_sqr(&self) -> f32 {
        let mut c = Cascade::new();
        for block in self.amps.chunks(32) {
            let s = block.iter().fold(0.0f32, |s, a| s + a.norm_sqr());
            c.push(Amp::new(s, 0.0));
        }
        c.total().re
    }

    /// Born-rule measurement: one basis state drawn with probability `|a_i|^2 / sum |a|^2`
    /// from one [`Rng::unit_f64`] draw (cumulative sums in `f64`, so no `f32` drift for large
    /// `N`). Does not collapse the stored state, so repeated calls are repeated shots of the
    /// same preparation. A zero state is [`QaaError::ZeroState`].
    pub fn measure(&self, rng: &mut Rng) -> Result<usize, QaaError> {
        let total: f64 = self.amps.iter().map(|a| f64::from(a.norm_sqr())).sum();
        if total.is_nan() || total <= 0.0 {
            return Err(QaaError::ZeroState);
        }
        let target = rng.unit_f64() * total;
        let mut cum = 0.0f64;
        let mut last_nonzero = 0;
        for (i, a) in self.amps.iter().enumerate() {
            let p = f64::from(a.norm_sqr());
            if p > 0.0 {
                cum += p;
                last_nonzero = i;
                if target < cum {
                    return Ok(i);
                }
            }
        }
        Ok(last_nonzero)
    }
}

/// Born-rule sampling in `O(log N)` per shot after one `O(N)` preparation (many shots of one
/// prepared state). The cumulative probabilities live in caller-lent `f64` storage; for the
/// same draw of [`Rng::unit_f64`] a shot returns exactly the index [`StateVector::measure`]
/// returns (the same sums in the same order, then a binary search for the first cumulative
/// sum above the target), so the two are interchangeable shot for shot.
#[derive(Debug)]
pub struct BornSampler<'a> {
    cum: &'a [f64],
    total: f64,
    last_nonzero: usize,
}

impl<'a> BornSampler<'a> {
    /// Prepare sampling from `state` into `cum` (at least `N` entries,
    /// [`QaaError::BufferTooSmall`] otherwise). A zero state is [`QaaError::ZeroState`].
    pub fn new(state: &StateVector<'_>, cum: &'a mut [f64]) -> Result<Self, QaaError> {
        let n = state.len();
        let have = cum.len();
        let cum = cum.get_mut(..n).ok_or(QaaError::BufferTooSmall { need: n, have })?;
        let mut acc = 0.0f64;
        let mut last_nonzero = 0;
        for (i, (c, a)) in cum.iter_mut().zip(state.amplitudes()).enumerate() {
            let p = f64::from(a.norm_sqr());
            if p > 0.0 {
                acc += p;
                last_nonzero = i;
            }
            *c = acc;
        }
        if acc.is_nan() || acc <= 0.0 {
            return Err(QaaError::ZeroState);
        }
        Ok(BornSampler { cum, total: acc, last_nonzero })
    }

    /// One shot: one [`Rng::unit_f64`] draw, one binary search.
    pub fn sample(&self, rng: &mut Rng) -> usize {
        let target = rng.unit_f64() * self.total;
        let i = self.cum.partition_point(|&c| c <= target);
        if i < self.cum.len() {
            i
        } else {
            self.last_nonzero
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quantum::{words_for, TwoAmplitude};

    #[test]
    fn paper_example_n10_m5_k11() {
        let mut buf = [Amp::new(0.0, 0.0); 1024];
        let mut words = [0u32; words_for(1024)];
        let mut s = StateVector::new(&mut buf, 10).unwrap();
        let mut m = MarkedSet::new(&mut words, 1024).unwrap();
        for i in [3, 100, 511, 700, 1023] {
            m.insert(i).unwrap();
        }
        s.grover(&m, 11).unwrap();
        let p = s.probability(&m).unwrap();
        assert!((p - 0.9986).abs() < 5e-5, "{p}");
        let mut two = TwoAmplitude::new(1024, 5).unwrap();
        two.iterate_k(11);
        assert!((two.probability() - f64::from(p)).abs() < 1e-5);
    }

    #[test]
    fn separate_steps_equal_fused() {
        let mut b1 = [Amp::new(0.0, 0.0); 64];
        let mut b2 = [Amp::new(0.0, 0.0); 64];
        let mut words = [0u32; 2];
        let mut m = MarkedSet::new(&mut words, 64).unwrap();
        m.insert(7).unwrap();
        m.insert(40).unwrap();
        let mut a = StateVector::new(&mut b1, 6).unwrap();
        let mut b = StateVector::new(&mut b2, 6).unwrap();
        a.grover(&m, 3).unwrap();
        for _ in 0..3 {
            b.phase_oracle(&m).unwrap();
            b.invert_about_mean();
        }
        for (x, y) in a.amplitudes().iter().zip(b.amplitudes()) {
            assert!((x - y).norm() < 1e-6);
        }
    }

    #[test]
    fn capacity_and_mismatch_are_errors() {
        let mut buf = [Amp::new(0.0, 0.0); 8];
        assert_eq!(
            StateVector::new(&mut buf, 4).unwrap_err(),
            QaaError::BufferTooSmall { need: 16, have: 8 }
        );
        assert_eq!(
            StateVector::new(&mut buf, 27).unwrap_err(),
            QaaError::TooManyQubits { qubits: 27, max: 26 }
        );
        let mut words = [0u32; 1];
        let m = MarkedSet::new(&mut words, 4).unwrap();
        let mut s = StateVector::new(&mut buf, 3).unwrap();
        assert_eq!(s.grover(&m, 1), Err(QaaError::SizeMismatch { state: 8, marked: 4 }));
        assert_eq!(TwoAmplitude::new(4, 5), Err(QaaError::BadCount));
    }

    #[test]
    fn born_sampler_gives_the_same_shots_as_measure() {
        let mut buf = [Amp::new(0.0, 0.0); 64];
        let mut words = [0u32; 2];
        let mut m = MarkedSet::new(&mut words, 64).unwrap();
        for i in [3, 9, 40] {
            m.insert(i).unwrap();
        }
        let mut s = StateVector::new(&mut buf, 6).unwrap();
        s.grover(&m, 2).unwrap();
        s.amplitudes_mut()[5] = Amp::new(0.0, 0.0);
        let mut cum = [0.0f64; 64];
        let sampler = BornSampler::new(&s, &mut cum).unwrap();
        let (mut a, mut b) = (Rng::seed_from_u64(8), Rng::seed_from_u64(8));
        for _ in 0..20_000 {
            let i = sampler.sample(&mut a);
            assert_eq!(i, s.measure(&mut b).unwrap());
            assert_ne!(i, 5, "an amplitude of zero is never measured");
        }
        let mut short = [0.0f64; 8];
        assert_eq!(
            BornSampler::new(&s, &mut short).unwrap_err(),
            QaaError::BufferTooSmall { need: 64, have: 8 }
        );
    }

    #[test]
    fn measure_follows_probabilities() {
        let mut buf = [Amp::new(0.0, 0.0); 4];
        let mut s = StateVector::new(&mut buf, 2).unwrap();
        let a = s.amplitudes_mut();
        a[0] = Amp::new(0.0, 0.0);
        a[1] = Amp::new(0.6, 0.0);
        a[2] = Amp::new(0.0, 0.8);
        a[3] = Amp::new(0.0, 0.0);
        let mut rng = Rng::seed_from_u64(1);
        let mut hits = [0u32; 4];
        for _ in 0..10_000 {
            hits[s.measure(&mut rng).unwrap()] += 1;
        }
        assert_eq!(hits[0] + hits[3], 0);
        assert!((3300..3900).contains(&hits[1]), "{hits:?}");
    }
}
