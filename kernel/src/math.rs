//! The kernel's only door to floating-point functions.
//!
//! SPEC section 4: kernel math goes through `libm` by explicit calls, never method syntax
//! (`x.sqrt()` silently becomes std's in host builds and may differ from the firmware's).
//! With the optional `micromath` feature the `f32` functions below use micromath's fast,
//! low-accuracy approximations instead; that backend is clearly labelled and is not what the
//! golden fixtures pin. The reachability decision never uses them: it calls [`exact`].

#[cfg(not(feature = "micromath"))]
mod backend {
    pub use super::exact::{asin, cos, exp, ln, sin, sqrt};
}

#[cfg(feature = "micromath")]
mod backend {
    use micromath::F32Ext;
    /// Square root (`f32`).
    #[inline]
    pub fn sqrt(x: f32) -> f32 {
        F32Ext::sqrt(x)
    }
    /// Natural logarithm (`f32`).
    #[inline]
    pub fn ln(x: f32) -> f32 {
        F32Ext::ln(x)
    }
    /// Exponential (`f32`).
    #[inline]
    pub fn exp(x: f32) -> f32 {
        F32Ext::exp(x)
    }
    /// Sine (`f32`).
    #[inline]
    pub fn sin(x: f32) -> f32 {
        F32Ext::sin(x)
    }
    /// Cosine (`f32`).
    #[inline]
    pub fn cos(x: f32) -> f32 {
        F32Ext::cos(x)
    }
    /// Arcsine (`f32`).
    #[inline]
    pub fn asin(x: f32) -> f32 {
        F32Ext::asin(x)
    }
}

pub use backend::{asin, cos, exp, ln, sin, sqrt};

/// The functions that decide reachability (the oracle layer and the grid's cell walks): always
/// libm, whatever the backend. An approximate `ln` in a crossing time or `exp` in the curve
/// can put a crossing on the wrong side of a grid corner and accept an unreachable target,
/// which for a robot is a collision. With `micromath`, only the uses where an error costs
/// efficiency (iteration counts, `p*` rules, the adaptive posterior, the uniform amplitude)
/// take the fast approximations.
pub mod exact {
    /// Square root (`f32`, libm).
    #[inline]
    pub fn sqrt(x: f32) -> f32 {
        libm::sqrtf(x)
    }
    /// Natural logarithm (`f32`, libm).
    #[inline]
    pub fn ln(x: f32) -> f32 {
        libm::logf(x)
    }
    /// Exponential (`f32`, libm).
    #[inline]
    pub fn exp(x: f32) -> f32 {
        libm::expf(x)
    }
    /// Sine (`f32`, libm).
    #[inline]
    pub fn sin(x: f32) -> f32 {
        libm::sinf(x)
    }
    /// Cosine (`f32`, libm).
    #[inline]
    pub fn cos(x: f32) -> f32 {
        libm::cosf(x)
    }
    /// Arcsine (`f32`, libm).
    #[inline]
    pub fn asin(x: f32) -> f32 {
        libm::asinf(x)
    }
}

/// `floor`, exact in every backend: bit for bit libm's `floorf` on every non-NaN `f32`
/// (checked over all 2^32 bit patterns when it was written), without its call. Below `2^23`
/// in magnitude truncation toward zero is exact, and one step down fixes a negative
/// fraction; `t == x` keeps an integral `x` (and `-0.0`) as it is. Larger values, infinities
/// and NaN are returned unchanged (they are integral, or not numbers). On bare-metal
/// targets (`target_os = "none"`) it stays libm's own, which is smaller there.
#[cfg(not(target_os = "none"))]
#[inline]
pub fn floor(x: f32) -> f32 {
    if abs(x) < 8_388_608.0 {
        let t = (x as i32) as f32;
        if t == x {
            x
        } else if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x
    }
}

/// `floor` (libm's `floorf`, exact) on bare-metal targets: see the hosted version.
#[cfg(target_os = "none")]
#[inline]
pub fn floor(x: f32) -> f32 {
    libm::floorf(x)
}

/// Absolute value (exact).
#[inline]
pub fn abs(x: f32) -> f32 {
    libm::fabsf(x)
}

/// `f64` helpers for the few places where the kernel needs double precision (quantum
/// counting's outcome distribution and rounding of cell counts). Always libm, which is a pure
/// software implementation and so bit-identical on every target.
pub mod f64m {
    /// `sin` in `f64`.
    #[inline]
    pub fn sin(x: f64) -> f64 {
        libm::sin(x)
    }
    /// `round` half away from zero in `f64`.
    #[inline]
    pub fn round(x: f64) -> f64 {
        libm::round(x)
    }
    /// `sqrt` in `f64`.
    #[inline]
    pub fn sqrt(x: f64) -> f64 {
        libm::sqrt(x)
    }
    /// `floor` in `f64`.
    #[inline]
    pub fn floor(x: f64) -> f64 {
        libm::floor(x)
    }
}

/// Convert a non-negative finite `f32` to `u32` by truncation, saturating (no UB, no panic).
#[inline]
pub fn to_u32_sat(x: f32) -> u32 {
    // `as` saturates and maps NaN to 0 on every Rust target.
    x as u32
}

#[cfg(test)]
mod tests {
    #[test]
    fn floor_is_libms_bit_for_bit() {
        // Every 4,099th bit pattern (about a million of them, both signs, every exponent),
        // plus the edges; the full 2^32 sweep is too slow for a unit test.
        let edges = [
            0.0f32,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            8_388_607.5,
            -8_388_607.5,
            8_388_608.0,
            f32::MAX,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        let sweep = (0..=u32::MAX / 4099).map(|i| f32::from_bits(i * 4099));
        for x in edges.into_iter().chain(sweep).filter(|x| !x.is_nan()) {
            assert_eq!(super::floor(x).to_bits(), libm::floorf(x).to_bits(), "{x:e}");
        }
        assert!(super::floor(f32::NAN).is_nan());
    }

    /// Worst error of the active backend against libm over a grid of arguments, relative
    /// where `|libm| > 1` and absolute below (0 for the libm backend itself).
    fn worst(f: fn(f32) -> f32, g: fn(f32) -> f32, lo: f32, hi: f32) -> f32 {
        let mut w = 0.0f32;
        for i in 0..=10_000 {
            let x = lo + (hi - lo) * i as f32 / 10_000.0;
            let (a, b) = (f(x), g(x));
            let err = super::abs(a - b) / super::abs(b).max(1.0);
            w = w.max(err);
        }
        w
    }

    #[test]
    fn backend_accuracy() {
        let sqrt = worst(super::sqrt, libm::sqrtf, 1e-3, 1e4);
        let ln = worst(super::ln, libm::logf, 1e-3, 1.0);
        let exp = worst(super::exp, libm::expf, -20.0, 2.0);
        let sin = worst(super::sin, libm::sinf, -7.0, 7.0);
        let asin = worst(super::asin, libm::asinf, 0.0, 1.0);
        extern crate std;
        std::eprintln!(
            "backend vs libm, worst error: sqrt {sqrt:.2e} ln {ln:.2e} exp {exp:.2e} sin {sin:.2e} asin {asin:.2e}"
        );
        // The libm backend is libm. micromath's documented-as-approximate functions, measured
        // on this grid: sqrt 6.1e-2, ln 1.2e-1, exp 1.2e-3, sin 1.1e-3, asin 1.8e-2.
        let bounds = if cfg!(feature = "micromath") { [0.07, 0.15, 0.01, 0.01, 0.03] } else { [0.0; 5] };
        for (e, b) in [sqrt, ln, exp, sin, asin].into_iter().zip(bounds) {
            assert!(e <= b, "{e} > {b}");
        }
    }
}
