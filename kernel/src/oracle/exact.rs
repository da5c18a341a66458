//! The exact oracle for a diagonal closed loop (SPEC 2; the paper's `A - B K = diag(-2.7, -4)`).
//!
//! Each axis is monotone, `x_k(s) = t_k + e^{lambda_k s} (p_k - t_k)`, so the cell sequence is
//! the merge of the grid-line crossing times `s = ln((k - t) / (p - t)) / lambda` of both axes
//! ([`crate::grid::walk`], with this module's `LtiClock`). A crossing at exactly the same time
//! on both axes passes through a grid corner and enters both side cells (conservative,
//! consistent with 4-connectivity).
//! When `t` lies exactly on a grid line the curve only reaches it at `s = inf`; that crossing is
//! given time `+inf`, so `t`'s cell is entered last, and a target exactly on a grid corner
//! enters both side cells too.

use crate::grid::walk::{free_walk, Clock};
use crate::grid::{Cell, Grid};
use crate::math;
use crate::point::Point;

/// The LTI closed loop's clock on one axis with rate `lambda < 0`:
/// `s = ln((k - t) / (p - t)) / lambda`, the time at which `x(s) = t + e^{lambda s}(p - t)`
/// crosses line `k` (SPEC 2). The target's own line is reached only at `s = inf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LtiClock(pub(crate) f32);

impl Clock for LtiClock {
    #[inline]
    fn time(self, k: f32, from: f32, to: f32) -> f32 {
        let ratio = (k - to) / (from - to);
        if ratio <= 0.0 {
            // The line is the target itself: reached only at s = inf.
            return f32::INFINITY;
        }
        math::exact::ln(ratio) / self.0
    }
}

/// Whether the curve from `p` (in free cell `start`) to `t` enters only free cells, with
/// closed-loop rates `l1` (x axis) and `l2` (y axis).
#[inline]
pub(crate) fn reachable<G: Grid + ?Sized>(
    grid: &G,
    l1: f32,
    l2: f32,
    p: Point,
    t: Point,
    start: Cell,
) -> bool {
    free_walk(grid, LtiClock(l1), LtiClock(l2), p, t, start)
}
