//! The length of a closed-loop curve (SPEC 6: RRT*'s edge cost and the simplifier's path
//! length are the real curve lengths, not chords).
//!
//! For a diagonal stable closed loop `diag(-a, -b)` the curve from `p` toward `t` is
//! `t + (e^{-a s} dx, e^{-b s} dy)` with `(dx, dy) = p - t`. Let `a` be the slower rate, so
//! that `g = b / a >= 1`, and substitute `u = e^{-a s}` (then `e^{-b s} = u^g`):
//!
//! `length = ∫_0^1 sqrt(dx^2 + g^2 dy^2 u^(2 (g - 1))) du`,
//!
//! and with `u = v^2`, `length = ∫_0^1 2 v sqrt(dx^2 + g^2 dy^2 v^(4 (g - 1))) dv`, whose
//! integrand is smooth enough for Gauss-Legendre quadrature: [`NODES`] points on each of
//! [`PANELS`] equal panels. The curve is monotone on each axis, so its length lies between the
//! chord `|p - t|` and `|dx| + |dy|`; the result is clamped into that interval. Measured
//! against the harness's `f64` reference (dense curve sampling) by
//! `tests/tests/planners.rs::curve_lengths_match_the_reference`.
//!
//! A non-diagonal closed loop has no such closed form here:
//! [`OracleError::LengthUnsupported`].

use super::system::{mget, ClosedLoop, Method};
use super::OracleError;
use crate::math::exact;
use crate::point::Point;

/// Gauss-Legendre points per panel.
pub const NODES: usize = 8;
/// Equal panels of `[0, 1]`.
pub const PANELS: usize = 2;

/// Abscissae (on `[-1, 1]`, positive half) and weights of 8-point Gauss-Legendre.
const GL8: [(f32, f32); 4] = [
    (0.183_434_64, 0.362_683_78),
    (0.525_532_4, 0.313_706_65),
    (0.796_666_5, 0.222_381_03),
    (0.960_289_86, 0.101_228_54),
];

/// Length of the curve from `p` converging to `t` under `closed` (diagonal loops only).
pub fn curve_length(closed: &ClosedLoop, p: Point, t: Point) -> Result<f32, OracleError> {
    if !(p.x.is_finite() && p.y.is_finite() && t.x.is_finite() && t.y.is_finite()) {
        return Err(OracleError::PointOutside);
    }
    if closed.method() != Method::Exact {
        return Err(OracleError::LengthUnsupported);
    }
    let m = closed.matrix();
    let (ra, rb) = (-mget(&m, 0, 0), -mget(&m, 1, 1));
    let (dx, dy) = (p.x - t.x, p.y - t.y);
    // The slow axis first.
    let (slow, fast, cs, cf) = if ra <= rb { (ra, rb, dx, dy) } else { (rb, ra, dy, dx) };
    let chord = exact::sqrt(dx * dx + dy * dy);
    if cs == 0.0 || cf == 0.0 || slow == fast {
        // A straight curve: one axis does not move, or both converge at the same rate.
        return Ok(chord);
    }
    let g = fast / slow;
    let (cs2, k) = (cs * cs, g * g * cf * cf);
    let power = 4.0 * (g - 1.0);
    let integrand = |v: f32| {
        if v <= 0.0 {
            return 0.0;
        }
        let vp = exact::exp(power * exact::ln(v));
        2.0 * v * exact::sqrt(cs2 + k * vp)
    };
    let upper = crate::math::abs(dx) + crate::math::abs(dy);
    Ok(between(quadrature(integrand), chord, upper))
}

/// `∫_0^1 f`: [`NODES`]-point Gauss-Legendre on each of [`PANELS`] equal panels.
#[inline(always)]
pub(crate) fn quadrature(f: impl Fn(f32) -> f32) -> f32 {
    let h = 1.0 / PANELS as f32;
    let mut sum = 0.0f32;
    for panel in 0..PANELS {
        let mid = (panel as f32 + 0.5) * h;
        for &(x, w) in GL8.iter() {
            sum += w * (f(mid - 0.5 * h * x) + f(mid + 0.5 * h * x));
        }
    }
    0.5 * h * sum
}

/// `length` kept between the chord and the L1 length (a monotone curve's bounds): max then
/// min, not clamp, which asserts its bounds' order (a panic branch).
#[inline(always)]
pub(crate) fn between(length: f32, chord: f32, upper: f32) -> f32 {
    length.max(chord).min(upper)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::LtiSystem;

    #[test]
    fn straight_curves_are_chords_and_bent_ones_lie_between_chord_and_l1() {
        let c = ClosedLoop::new(&LtiSystem::PAPER).unwrap();
        let l = curve_length(&c, Point::new(1.0, 5.0), Point::new(4.0, 5.0)).unwrap();
        assert_eq!(l, 3.0);
        let (p, t) = (Point::new(1.0, 1.0), Point::new(9.0, 4.0));
        let l = curve_length(&c, p, t).unwrap();
        assert!(l > p.dist2(t).sqrt() && l < 11.0, "{l}");
        let sym = ClosedLoop::from_matrix([[-2.0, 0.0], [0.0, -2.0]], Method::Exact).unwrap();
        assert_eq!(curve_length(&sym, Point::new(0.0, 0.0), Point::new(3.0, 4.0)).unwrap(), 5.0);
        let rot = ClosedLoop::from_matrix([[-1.0, -2.0], [2.0, -1.0]], Method::Conservative).unwrap();
        assert_eq!(curve_length(&rot, p, t), Err(OracleError::LengthUnsupported));
    }
}
