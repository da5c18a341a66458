//! The paper's closed-form quantities, one function per equation (`f32`, libm): Eqs.
//! (imax), (Ec), Theorem 1 (ThmPE, ThmPEupper, ThmAtLeastOnce), Proposition 1 (probEbar, limG,
//! Fstar), Eq. (pstar) with Theorem 2, and section V-D's Eqs. (L1) and (L1inverse).
//!
//! `n_total` is the database size `2^n`, `m` the number of marked entries, `r` the
//! concentration of blocked cells and `L` the characteristic length.
//!
//! [`workers`] holds the follow-up paper's quantities (Pq-RRT): what `P` workers
//! that measure one amplified database find.

use crate::math;
use core::fmt;

pub mod workers;

const PI: f32 = core::f32::consts::PI;

/// An argument outside the domain of an equation.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TheoryError {
    /// A probability, share or concentration outside `[0, 1]` (or NaN).
    ProbabilityOutOfRange,
    /// A database size below 1, or a marked count not in `(0, N]`.
    CountOutOfRange,
    /// A length `L` that is not positive and finite.
    LengthNotPositive,
    /// An L1 distance that is negative or NaN.
    DistanceNegative,
    /// A tree of zero nodes.
    NoNodes,
    /// The equation has no value here (Eq. ThmPEupper at `r = 0`; Eq. L1inverse where
    /// `b r + c = 0` or where no positive distance reaches the budget).
    Undefined,
    /// A worker count of 0 or over [`workers::MAX_WORKERS`] (Pq-RRT's formulas).
    WorkersOutOfRange,
}

impl fmt::Display for TheoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TheoryError::ProbabilityOutOfRange => "a probability or concentration must lie in [0, 1]",
            TheoryError::CountOutOfRange => "needs a database of at least 1 entry and 0 < m <= N marked",
            TheoryError::LengthNotPositive => "the length L must be positive and finite",
            TheoryError::DistanceNegative => "an L1 distance must be non-negative",
            TheoryError::NoNodes => "a tree has at least one node",
            TheoryError::Undefined => "the equation has no value at these arguments",
            TheoryError::WorkersOutOfRange => "the workers must number 1 to 64",
        })
    }
}

impl core::error::Error for TheoryError {}

fn check_unit(x: f32) -> Result<(), TheoryError> {
    if (0.0..=1.0).contains(&x) {
        Ok(())
    } else {
        Err(TheoryError::ProbabilityOutOfRange)
    }
}

fn check_counts(n_total: f32, m: f32) -> Result<(), TheoryError> {
    if n_total >= 1.0 && m > 0.0 && m <= n_total {
        Ok(())
    } else {
        Err(TheoryError::CountOutOfRange)
    }
}

/// Eq. (imax) for a share `p = m / N`: `floor(pi/4 sqrt(1/p))`; 0 for a non-positive or NaN
/// `p` (nothing to amplify). Used by every `p`-estimating iteration rule.
pub fn iterations_for_share(p: f32) -> u32 {
    if p.is_nan() || p <= 0.0 {
        return 0;
    }
    math::to_u32_sat(math::floor(PI / 4.0 * math::sqrt(1.0 / p)))
}

/// `theta` with `sin^2 theta = m / N`.
pub fn theta(n_total: f32, m: f32) -> Result<f32, TheoryError> {
    check_counts(n_total, m)?;
    Ok(math::asin(math::sqrt(m / n_total)))
}

/// Eq. (imaxexact): `i_max = pi/4 sqrt(N / m)`.
pub fn i_max_exact(n_total: f32, m: f32) -> Result<f32, TheoryError> {
    check_counts(n_total, m)?;
    Ok(PI / 4.0 * math::sqrt(n_total / m))
}

/// Eq. (imax): `floor(pi/4 sqrt(N / m))`.
pub fn i_max(n_total: f32, m: f32) -> Result<u32, TheoryError> {
    Ok(math::to_u32_sat(math::floor(i_max_exact(n_total, m)?)))
}

/// Eq. (Ec): probability of measuring a marked entry after `k` iterates,
/// `sin^2((2k + 1) theta)`.
pub fn success_probability(n_total: f32, m: f32, k: u32) -> Result<f32, TheoryError> {
    let th = theta(n_total, m)?;
    let s = math::sin((2.0 * k as f32 + 1.0) * th);
    Ok(s * s)
}

/// Theorem 1, Eq. (ThmPE): `P(E) = 1 - sin^2((pi/2 sqrt(N/m) + 1) asin(sqrt(m/N)))`.
pub fn p_e(n_total: f32, m: f32) -> Result<f32, TheoryError> {
    check_counts(n_total, m)?;
    let s = math::sin((PI / 2.0 * math::sqrt(n_total / m) + 1.0) * math::asin(math::sqrt(m / n_total)));
    Ok(1.0 - s * s)
}

/// The paper's linear fit of Eq. (ThmPE) over `m/N` in `(0.04, 0.75)`:
/// `P^(E) = 1.251 m/N - 0.0159`.
pub fn p_e_linear(fraction: f32) -> Result<f32, TheoryError> {
    check_unit(fraction)?;
    Ok(1.251 * fraction - 0.0159)
}

/// Theorem 1, Eq. (ThmPEupper): `P(E_lim) = 1 - sin^2((pi/2 sqrt(1/r) + 1) asin(sqrt r))`.
pub fn p_e_lim(r: f32) -> Result<f32, TheoryError> {
    check_unit(r)?;
    if r == 0.0 {
        return Err(TheoryError::Undefined);
    }
    let s = math::sin((PI / 2.0 * math::sqrt(1.0 / r) + 1.0) * math::asin(math::sqrt(r)));
    let value = 1.0 - s * s;
    // A subnormal r overflows 1/r: the angle is infinite and the sine NaN. No value in f32.
    if value.is_nan() {
        return Err(TheoryError::Undefined);
    }
    Ok(value)
}

/// Theorem 1, Eq. (ThmAtLeastOnce): `P(F) <= 1 - (1 - P(E_lim))^M` for a tree of `M` nodes;
/// with `M = |gamma|` it is Eq. (ThmAtLeastOnceGamma), the bound on a path.
pub fn p_f_bound(r: f32, nodes: u32) -> Result<f32, TheoryError> {
    let pe = p_e_lim(r)?;
    Ok(1.0 - libm::powf(1.0 - pe, nodes as f32))
}

/// Proposition 1, Eq. (probEbar): `P(G) = (-1 + q + v) P(E) + 1 - q`.
pub fn p_g(p_e: f32, q: f32, v: f32) -> Result<f32, TheoryError> {
    check_unit(p_e)?;
    check_unit(q)?;
    check_unit(v)?;
    Ok((-1.0 + q + v) * p_e + 1.0 - q)
}

/// Proposition 1, Eq. (limG): `P(G_lim) = (-1 + q + v) P(E_lim) + 1 - q`.
pub fn p_g_lim(r: f32, q: f32, v: f32) -> Result<f32, TheoryError> {
    p_g(p_e_lim(r)?, q, v)
}

/// Proposition 1, Eqs. (Fstar1) and (Fstar2): `P(F*) <= 1 - P(G_lim)^M` (`M` nodes, or the
/// `|gamma|` nodes of one path).
pub fn p_fstar_bound(r: f32, q: f32, v: f32, nodes: u32) -> Result<f32, TheoryError> {
    Ok(1.0 - libm::powf(p_g_lim(r, q, v)?, nodes as f32))
}

/// Coefficients of the logistic model Eq. (pstar).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PStarCoefficients {
    /// `a`.
    pub a: f32,
    /// `b`.
    pub b: f32,
    /// `c`.
    pub c: f32,
    /// `d`.
    pub d: f32,
    /// `f`.
    pub f: f32,
}

impl PStarCoefficients {
    /// The paper's printed fit (SPEC 3 rule `paper`).
    pub const PAPER: PStarCoefficients =
        PStarCoefficients { a: -0.1597, b: -54.59, c: 0.3212, d: 1.195, f: 0.9542 };
    /// The authors' code (SPEC 3 rule `reference`).
    pub const REFERENCE: PStarCoefficients =
        PStarCoefficients { a: -0.156, b: -64.9, c: 0.3407, d: 1.808, f: 0.931 };
    /// Eq. (pstar) fitted to the share the LTI oracle reaches (not connectivity), 209 (r, L)
    /// points x 25 lattices x 1,000 pairs, by `qrrt report` (Fig. infillsigmoid, full scale,
    /// seed 2023; R² = 0.9923): the rule `fitted`.
    pub const LTI_FIT: PStarCoefficients =
        PStarCoefficients { a: -0.671_904_3, b: -4.575_661, c: 0.002_389_965, d: 3.608_228, f: 1.871_649 };
}

/// Eq. (pstar): `p*(r, L) = f / (1 + e^{-a (L - b)(r - c)}) + d L^{-2}`.
pub fn p_star(r: f32, l: f32, k: PStarCoefficients) -> Result<f32, TheoryError> {
    check_unit(r)?;
    if l.is_nan() || l <= 0.0 || l.is_infinite() {
        return Err(TheoryError::LengthNotPositive);
    }
    Ok(k.f / (1.0 + math::exp(-k.a * (l - k.b) * (r - k.c))) + k.d / (l * l))
}

/// Theorem 2: `p2*(r, L, M) = p*(r, 3 L / sqrt(M))`, the upper bound for a tree of `M` nodes.
pub fn p2_star(r: f32, l: f32, nodes: u32, k: PStarCoefficients) -> Result<f32, TheoryError> {
    if nodes == 0 {
        return Err(TheoryError::NoNodes);
    }
    p_star(r, 3.0 * l / math::sqrt(nodes as f32), k)
}

/// Coefficients of Eq. (L1), fitted at `L = 72`: `a = 0.479`, `b = -1.72`, `c = 0.674`.
pub const L1_A: f32 = 0.479;
/// See [`L1_A`].
pub const L1_B: f32 = -1.72;
/// See [`L1_A`].
pub const L1_C: f32 = 0.674;

/// Eq. (L1): connectivity at L1 distance `D`, `p = a exp((b r + c) D)`.
pub fn l1_connectivity(r: f32, d: f32) -> Result<f32, TheoryError> {
    check_unit(r)?;
    if d.is_nan() || d < 0.0 {
        return Err(TheoryError::DistanceNegative);
    }
    Ok(L1_A * math::exp((L1_B * r + L1_C) * d))
}

/// Eq. (L1inverse): the L1 distance whose optimal iterate count is `N_X`,
/// `D = ln(pi^2 / (16 N_X^2 a)) / (b r + c)`. Not defined where `b r + c = 0`
/// (`r = 0.392`); a non-positive result means no distance reaches `N_X`; both are
/// [`TheoryError::Undefined`].
pub fn l1_distance(r: f32, n_x: f32) -> Result<f32, TheoryError> {
    check_unit(r)?;
    if n_x.is_nan() || n_x <= 0.0 {
        return Err(TheoryError::Undefined);
    }
    let rate = L1_B * r + L1_C;
    if rate == 0.0 {
        return Err(TheoryError::Undefined);
    }
    let d = math::ln(PI * PI / (16.0 * n_x * n_x * L1_A)) / rate;
    if d.is_nan() || d <= 0.0 || d.is_infinite() {
        return Err(TheoryError::Undefined);
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The micromath backend is approximate (see `math::tests::backend_accuracy`).
    const TOL: f32 = if cfg!(feature = "micromath") { 0.1 } else { 5e-5 };

    #[test]
    fn paper_numbers() {
        assert_eq!(i_max(1024.0, 5.0).unwrap(), 11);
        assert!((i_max_exact(1024.0, 5.0).unwrap() - 11.24).abs() < 0.005 + TOL);
        let p = success_probability(1024.0, 5.0, 11).unwrap();
        assert!((p - 0.9986).abs() < TOL, "{p}");
        assert!(p_e_lim(0.5).unwrap() > 0.0);
        assert!(p_star(2.0, 72.0, PStarCoefficients::PAPER).is_err());
        assert!(p_star(0.5, f32::NAN, PStarCoefficients::PAPER).is_err());
        let d = l1_distance(0.5, 4.0).unwrap();
        let p = l1_connectivity(0.5, d).unwrap();
        // Round trip through Eq. (imax): pi/4 sqrt(1/p) = N_X.
        assert!((PI / 4.0 * math::sqrt(1.0 / p) - 4.0).abs() < 1e-3 + 10.0 * TOL);
    }
}
