//! Quantum counting (Brassard, Hoyer, Tapp 1998; the paper's QCA, Alg. 1 line 5).
//!
//! Phase estimation of the Grover iterate `Q` with `t` precision qubits. `Q` acts on the
//! two-dimensional span of the good and bad classes as a rotation by `2 theta`,
//! `sin^2 theta = m / N`, with eigenvalues `e^{+-2 i theta}`; the uniform start is an equal
//! superposition of the two eigenvectors. Phase estimation on an eigenphase `phi` (in turns)
//! yields outcome `y in [0, T)`, `T = 2^t`, with probability
//! `|F(phi - y/T)|^2 = sin^2(pi T d) / (T^2 sin^2(pi d))` (`1` when `d` is an integer), so the
//! outcome distribution is the equal mixture for `phi = theta / pi` and `1 - theta / pi`.
//! The simulation computes that distribution exactly (in `f64`), samples it with one
//! [`Rng::unit_f64`] draw, and returns `m~ = N sin^2(pi y / T)`. Its cost in SPEC 3's
//! accounting is `2^t - 1` oracle calls (controlled `Q^{2^j}` for `j < t`).

use super::QaaError;
use crate::math::f64m;
use crate::rng::Rng;

/// Most precision qubits accepted (`2^MAX_PRECISION` outcomes are summed per call).
pub const MAX_PRECISION: u32 = 20;

const PI: f64 = core::f64::consts::PI;

/// One quantum-counting run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CountEstimate {
    /// Measured phase-register outcome `y`.
    pub outcome: u32,
    /// Estimated number of marked entries, `N sin^2(pi y / 2^t)`.
    pub estimate: f64,
    /// Oracle calls spent: `2^t - 1`.
    pub oracle_calls: u64,
}

/// `|F(d)|^2` for `T` outcomes: probability of landing `d` turns away from the phase.
fn fejer(d: f64, t_outcomes: f64) -> f64 {
    let frac = d - f64m::floor(d + 0.5);
    let den = f64m::sin(PI * frac);
    if den.abs() < 1e-300 {
        return 1.0;
    }
    let num = f64m::sin(PI * t_outcomes * frac);
    (num * num) / (t_outcomes * t_outcomes * den * den)
}

/// A precision of `t` bits outside `1..=MAX_PRECISION` is
/// [`QaaError::PrecisionOutOfRange`] (every planner that counts refuses it this way).
pub fn check_precision(t: u32) -> Result<(), QaaError> {
    if t == 0 || t > MAX_PRECISION {
        return Err(QaaError::PrecisionOutOfRange { bits: t, max: MAX_PRECISION });
    }
    Ok(())
}

/// Controlled iterates one count with `t` bits applies, `2^t - 1` (SPEC 3: its oracle calls
/// at one call an iterate), saturating for a `t` past 63.
pub fn applications(t: u32) -> u64 {
    1u64.checked_shl(t).map_or(u64::MAX, |c| c - 1)
}

fn check(n: u64, m: u64, t: u32) -> Result<(), QaaError> {
    check_precision(t)?;
    if n == 0 || m > n {
        return Err(QaaError::BadCount);
    }
    Ok(())
}

/// Probability of outcome `y` when counting `m` of `n` with `t` precision qubits.
pub fn outcome_probability(n: u64, m: u64, t: u32, y: u32) -> Result<f64, QaaError> {
    check(n, m, t)?;
    let big_t = (1u64 << t) as f64;
    let theta = libm::asin(f64m::sqrt(m as f64 / n as f64));
    let phi = theta / PI;
    let yt = f64::from(y) / big_t;
    Ok(0.5 * fejer(phi - yt, big_t) + 0.5 * fejer(1.0 - phi - yt, big_t))
}

/// Run quantum counting on a database of `n` entries of which `m` are marked (the true `m`
/// is what the simulator knows; the algorithm only sees the sampled outcome).
pub fn count(n: u64, m: u64, t: u32, rng: &mut Rng) -> Result<CountEstimate, QaaError> {
    check(n, m, t)?;
    let outcomes = 1u32 << t;
    let target = rng.unit_f64();
    let mut cum = 0.0f64;
    let mut chosen = None;
    let mut last_positive = 0;
    for y in 0..outcomes {
        let p = outcome_probability(n, m, t, y)?;
        if p > 0.0 {
            last_positive = y;
        }
        cum += p;
        if target < cum {
            chosen = Some(y);
            break;
        }
    }
    // Rounding can leave the cumulative sum a hair below 1: fall back to the last outcome
    // with positive probability.
    let y = chosen.unwrap_or(last_positive);
    let s = f64m::sin(PI * f64::from(y) / f64::from(outcomes));
    Ok(CountEstimate { outcome: y, estimate: n as f64 * s * s, oracle_calls: u64::from(outcomes) - 1 })
}

/// Brassard-Hoyer-Tapp's error bound (Theorem 12, `k = 1`): with probability at least
/// `8 / pi^2`, `|m~ - m| <= 2 pi sqrt(m (N - m)) / T + pi^2 N / T^2`.
pub fn error_bound(n: u64, m: u64, t: u32) -> f64 {
    let big_t = (1u64 << t.min(62)) as f64;
    let (n, m) = (n as f64, m as f64);
    2.0 * PI * f64m::sqrt(m * (n - m)) / big_t + PI * PI * n / (big_t * big_t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distribution_sums_to_one_and_edges_are_exact() {
        for &(n, m, t) in &[(64u64, 5u64, 6u32), (1024, 1, 8), (16, 16, 4), (16, 0, 4)] {
            let total: f64 = (0..1u32 << t).map(|y| outcome_probability(n, m, t, y).unwrap()).sum();
            assert!((total - 1.0).abs() < 1e-9, "{n} {m} {t}: {total}");
        }
        let mut rng = Rng::seed_from_u64(3);
        assert_eq!(count(16, 0, 4, &mut rng).unwrap().estimate, 0.0);
        let all = count(16, 16, 4, &mut rng).unwrap();
        assert!((all.estimate - 16.0).abs() < 1e-9 && all.oracle_calls == 15);
        assert!(count(16, 17, 4, &mut rng).is_err());
    }
}
