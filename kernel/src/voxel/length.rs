//! The length of the closed-loop curve in `D` dimensions (SPEC 7's diagonal closed loop):
//! RRT*'s edge cost on voxel lattices, as the plane's [`crate::oracle::length`] is on maps.
//!
//! Axis `k` moves as `x_k(s) = t_k + e^{-r_k s} c_k`, `c_k = p_k - t_k`, `r_k = -lambda_k > 0`.
//! Let `a` be the slowest rate among the axes that move, `g_k = r_k / a >= 1` and
//! `u = e^{-a s}`; then `x_k = t_k + c_k u^{g_k}` and, with `u = v^2`,
//!
//! `length = ∫_0^1 2 v sqrt(sum_k g_k^2 c_k^2 v^(4 (g_k - 1))) dv`,
//!
//! integrated by the plane's Gauss-Legendre rule and kept between the chord and the L1
//! length (the curve is monotone on every axis). For `D = 2` the sum is the plane's
//! `c_slow^2 + g^2 c_fast^2 v^(4 (g - 1))`, operation for operation, so the lengths are the
//! plane's bit for bit (`tests/tests/voxel_star.rs` checks that, and measures 3-D lengths
//! against an `f64` polyline).

use super::{Rates, VoxelPoint};
use crate::math::{self, exact};
use crate::oracle::length::{between, quadrature};
use crate::oracle::OracleError;

/// Length of the curve from `p` converging to `t` under the closed loop `diag(rates)`. A
/// coordinate that is not finite is [`OracleError::PointOutside`].
pub fn curve_length<const D: usize>(
    rates: &Rates<D>,
    p: &VoxelPoint<D>,
    t: &VoxelPoint<D>,
) -> Result<f32, OracleError> {
    if p.iter().chain(t.iter()).any(|x| !x.is_finite()) {
        return Err(OracleError::PointOutside);
    }
    let r = rates.get().map(|l| -l);
    let mut c = [0.0f32; D];
    for ((ck, &pk), &tk) in c.iter_mut().zip(p.iter()).zip(t.iter()) {
        *ck = pk - tk;
    }
    let chord = exact::sqrt(c.iter().fold(0.0, |s, &x| s + x * x));
    let upper = c.iter().fold(0.0, |s, &x| s + math::abs(x));
    // The slowest and fastest rates among the axes that move.
    let moving = || r.iter().zip(c.iter()).filter(|(_, &ck)| ck != 0.0).map(|(&rk, _)| rk);
    let slow = moving().fold(f32::INFINITY, f32::min);
    let fast = moving().fold(0.0, f32::max);
    if slow >= fast {
        // No axis moves, or all that move converge at one rate: a straight curve.
        return Ok(chord);
    }
    // The axes at the slowest rate give constant terms; the others `g^2 c^2 v^power`.
    let base = r
        .iter()
        .zip(c.iter())
        .filter(|(&rk, &ck)| ck != 0.0 && rk == slow)
        .fold(0.0, |s, (_, &ck)| s + ck * ck);
    let integrand = |v: f32| {
        if v <= 0.0 {
            return 0.0;
        }
        let lnv = exact::ln(v);
        let mut sum = base;
        for (&rk, &ck) in r.iter().zip(c.iter()) {
            if ck != 0.0 && rk != slow {
                let g = rk / slow;
                let power = 4.0 * (g - 1.0);
                sum += g * g * ck * ck * exact::exp(power * lnv);
            }
        }
        2.0 * v * exact::sqrt(sum)
    };
    Ok(between(quadrature(integrand), chord, upper))
}
