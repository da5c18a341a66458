//! The conservative oracle for any stable closed loop (SPEC 2: "may reject a reachable target,
//! never accept an unreachable one").
//!
//! With `P` solving the Lyapunov equation `(A-BK)^T P + P (A-BK) = -I`, `V(s) = e^T P e` never
//! grows. At a sample time `s_i` the curve's speed until any later time is at most
//! `|A-BK|_F sqrt(V_i / lambda_min(P))`, so the step `ds = r / speed` keeps the arc inside the
//! box `x(s_i) +- r` (`r` = the smaller of [`STEP_RADIUS`] cells and [`STEP_FRACTION`] of the
//! remaining distance `|x(s_i) - t|`, so boxes shrink as the curve closes in on `t`), and every
//! cell that box touches must be free. The whole remaining curve lies in the ellipse
//! `e^T P e <= V_i`, whose bounding box has half-widths `sqrt(V_i (P^-1)_kk)`; once both are at
//! most [`TAIL_RADIUS`] every cell of that box must be free and the answer is "reachable".
//! The same test runs earlier too: every [`ELLIPSE_EVERY`] steps, once both half-widths are
//! at most [`ELLIPSE_RADIUS`] cells, a free box (plus a margin for `f32` rounding) accepts at
//! once.
//! The check may reject a reachable target (boxes over-cover), never accepts an unreachable
//! one except through `f32` rounding (about `1e-5` cells). The step count is capped at
//! [`MAX_STEPS`]; a curve that needs more is [`OracleError::Undecided`], never a guess.

use super::system::{mat_exp_apply, mget, power_of_two_scale, Mat2, SystemError};
use super::OracleError;
use crate::grid::Grid;
use crate::math;
use crate::point::Point;

/// Box half-width (cells) that bounds one step of the conservative method.
pub const STEP_RADIUS: f32 = 1.0 / 64.0;
/// Tail box half-width (cells) at which the conservative method stops stepping.
pub const TAIL_RADIUS: f32 = 1.0 / 1024.0;
/// Near the target the step box shrinks to this fraction of the remaining distance `|e|`.
pub const STEP_FRACTION: f32 = 1.0 / 8.0;
/// Step cap of the conservative method (reported as [`OracleError::Undecided`]).
pub const MAX_STEPS: u32 = 1 << 20;
/// Early acceptance: every [`ELLIPSE_EVERY`] steps, when the bounding box of the remaining
/// curve's Lyapunov ellipse spans at most this many cells per half-width, check that box.
pub const ELLIPSE_RADIUS: f32 = 8.0;
/// How often (in steps) the early ellipse test runs.
pub const ELLIPSE_EVERY: u32 = 16;
/// Safety margin (cells) added to the ellipse box against `f32` rounding of `V`.
const ELLIPSE_MARGIN: f32 = 1.0 / 1024.0;

/// The Lyapunov certificate of one closed loop. Everything is computed for the closed loop
/// scaled by a power of two, `M / sigma` with `sigma <= max |m_ij| < 2 sigma`: the curve is the
/// same with time stretched by `sigma`, so the decision is unchanged, and the scaling is exact
/// in binary floating point (bit-identical results for entries of moderate size) while huge or
/// tiny entries no longer overflow or underflow the solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Lyapunov {
    /// The closed loop as given.
    original: Mat2,
    /// `original / sigma`.
    m: Mat2,
    /// `P^-1` diagonal.
    pinv: [f32; 2],
    p: [f32; 3],
    lmin: f32,
    norm: f32,
}

impl Lyapunov {
    /// Solve `(A^T P + P A) = -I` for `A = m`; a singular or indefinite solution means the
    /// loop is not stable ([`SystemError::Unstable`]).
    pub(crate) fn new(original: Mat2) -> Result<Self, SystemError> {
        let sigma = power_of_two_scale(&original);
        let m = original.map(|row| row.map(|v| v / sigma));
        let (a, b, c, d) = (mget(&m, 0, 0), mget(&m, 0, 1), mget(&m, 1, 0), mget(&m, 1, 1));
        // For symmetric P = [[p11, p12], [p12, p22]]:
        //   2a p11 + 2c p12            = -1
        //   b p11 + (a+d) p12 + c p22  =  0
        //   2b p12 + 2d p22            = -1
        let sys = [[2.0 * a, 2.0 * c, 0.0], [b, a + d, c], [0.0, 2.0 * b, 2.0 * d]];
        let rhs = [-1.0, 0.0, -1.0];
        let p = solve3(sys, rhs).ok_or(SystemError::Unstable)?;
        let [p11, p12, p22] = p;
        let pdet = p11 * p22 - p12 * p12;
        if p11.is_nan() || pdet.is_nan() || p11 <= 0.0 || pdet <= 0.0 {
            return Err(SystemError::Unstable);
        }
        let half_tr = 0.5 * (p11 + p22);
        let disc = math::exact::sqrt(0.25 * (p11 - p22) * (p11 - p22) + p12 * p12);
        let lmin = half_tr - disc;
        if lmin.is_nan() || lmin <= 0.0 {
            return Err(SystemError::Unstable);
        }
        let norm = math::exact::sqrt(a * a + b * b + c * c + d * d);
        Ok(Lyapunov { original, m, pinv: [p22 / pdet, p11 / pdet], p, lmin, norm })
    }

    /// The closed-loop matrix as given.
    pub(crate) fn matrix(&self) -> Mat2 {
        self.original
    }
}

/// Solve a 3x3 system by Cramer's rule (`None` if singular).
fn solve3(m: [[f32; 3]; 3], r: [f32; 3]) -> Option<[f32; 3]> {
    let det3 = |m: &[[f32; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det3(&m);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let mut out = [0.0f32; 3];
    for (col, o) in out.iter_mut().enumerate() {
        let mut mc = m;
        for (row, mrow) in mc.iter_mut().enumerate() {
            if let (Some(slot), Some(&v)) = (mrow.get_mut(col), r.get(row)) {
                *slot = v;
            }
        }
        *o = det3(&mc) / d;
    }
    Some(out)
}

/// Every cell touched by the closed box `c +- (hx, hy)` is free and inside the grid.
fn box_free<G: Grid + ?Sized>(grid: &G, cx: f32, cy: f32, hx: f32, hy: f32) -> bool {
    let x0 = math::floor(cx - hx) as i64;
    let x1 = math::floor(cx + hx) as i64;
    let y0 = math::floor(cy - hy) as i64;
    let y1 = math::floor(cy + hy) as i64;
    if x0 < 0 || y0 < 0 || x1 >= i64::from(grid.width()) || y1 >= i64::from(grid.height()) {
        return false;
    }
    (y0..=y1).all(|y| (x0..=x1).all(|x| grid.is_free(x, y)))
}

/// Conservative reachability of `t` from `p` (whose cell the caller has checked free).
pub(crate) fn reachable<G: Grid + ?Sized>(
    grid: &G,
    l: &Lyapunov,
    p: Point,
    t: Point,
) -> Result<bool, OracleError> {
    let e0 = [p.x - t.x, p.y - t.y];
    let [p11, p12, p22] = l.p;
    let mut s = 0.0f32;
    let mut e = e0;
    for step in 0..MAX_STEPS {
        let v = p11 * e[0] * e[0] + 2.0 * p12 * e[0] * e[1] + p22 * e[1] * e[1];
        let v = if v > 0.0 { v } else { 0.0 };
        let hx = math::exact::sqrt(v * l.pinv[0]);
        let hy = math::exact::sqrt(v * l.pinv[1]);
        if hx <= TAIL_RADIUS && hy <= TAIL_RADIUS {
            return Ok(box_free(grid, t.x, t.y, hx, hy));
        }
        // The whole remaining curve lies in the ellipse e^T P e <= V: if every cell its
        // bounding box touches is free, the target is reachable now (a long spiral in open
        // space is decided here, not after millions of steps).
        if step % ELLIPSE_EVERY == 0
            && hx <= ELLIPSE_RADIUS
            && hy <= ELLIPSE_RADIUS
            && box_free(grid, t.x, t.y, hx + ELLIPSE_MARGIN, hy + ELLIPSE_MARGIN)
        {
            return Ok(true);
        }
        let dist = math::exact::sqrt(e[0] * e[0] + e[1] * e[1]);
        let r = if dist * STEP_FRACTION < STEP_RADIUS { dist * STEP_FRACTION } else { STEP_RADIUS };
        if !box_free(grid, t.x + e[0], t.y + e[1], r, r) {
            return Ok(false);
        }
        let speed = l.norm * math::exact::sqrt(v / l.lmin);
        s += r / speed;
        e = mat_exp_apply(&l.m, s, e0);
    }
    Err(OracleError::Undecided)
}
