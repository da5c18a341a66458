//! Exact, corner-conservative cell walks along curves that are monotone on each axis.
//!
//! The walk knows grids, not dynamics: a [`Clock`] says when an axis crosses a grid line. The
//! grid layer has the straight segment's clock ([`Linear`], q-FPS's path legs,
//! `x(u) = a + u (b - a)`); the oracle layer has the LTI closed loop's
//! (`crate::oracle::exact`, `x(s) = t + e^{lambda s}(p - t)`). The cells entered are found by
//! merging the grid-line crossing times of the two axes in order; a crossing of both axes at
//! the same time passes through a grid corner and enters both side cells (consistent with
//! 4-connectivity). A crossing exactly at the end point (`s = inf` for the LTI curve, `u = 1`
//! for a segment) still enters the end point's cell, so the end cell is always checked.

use super::{Cell, Grid, GridError};
use crate::math;
use crate::point::Point;

/// When one monotone axis, moving from `from` to `to`, crosses the grid line `k` (a line
/// strictly between them or equal to `to`). Times must increase with each line crossed, so
/// that merging two axes' times gives the order in which the curve enters cells.
pub trait Clock: Copy {
    /// The time of crossing line `k`; `+inf` when the line is only reached in the limit.
    fn time(self, k: f32, from: f32, to: f32) -> f32;
}

/// The straight segment's clock: `u = (k - a) / (b - a)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear;

impl Clock for Linear {
    #[inline]
    fn time(self, k: f32, from: f32, to: f32) -> f32 {
        (k - from) / (to - from)
    }
}

/// Grid-line crossings of one monotone axis, generated lazily in time order (also the
/// `D`-dimensional walk's, [`crate::voxel::walk`]).
pub(crate) struct Axis<C: Clock> {
    /// Next grid line to cross.
    k: i64,
    /// Number of crossings left.
    left: u32,
    /// +1 or -1: column change per crossing.
    pub(crate) dir: i64,
    from: f32,
    to: f32,
    clock: C,
    /// Time of the next crossing, computed at most once per crossing and only when asked
    /// (a walk that stops at a blocked cell never pays for the crossing after it).
    next: f32,
    /// Whether `next` holds the time of crossing `k`.
    cached: bool,
}

impl<C: Clock> Axis<C> {
    /// The crossings of an axis going from `from` to `to`.
    pub(crate) fn new(from: f32, to: f32, clock: C) -> Self {
        let fp = math::floor(from) as i64;
        let ft = math::floor(to) as i64;
        if to > from {
            // Lines k in (from, to]: floor(from)+1 ..= floor(to); crossing k enters column k.
            Axis { k: fp + 1, left: (ft - fp) as u32, dir: 1, from, to, clock, next: 0.0, cached: false }
        } else if to < from {
            // Lines k in (to, from]: floor(from) down to floor(to)+1; crossing k enters k-1.
            Axis { k: fp, left: (fp - ft) as u32, dir: -1, from, to, clock, next: 0.0, cached: false }
        } else {
            Axis { k: 0, left: 0, dir: 0, from, to, clock, next: 0.0, cached: false }
        }
    }

    /// Time of the next crossing (`None` when done), as [`Axis::time`] computed it.
    #[inline(never)]
    pub(crate) fn next_time(&mut self) -> Option<f32> {
        if self.left == 0 {
            return None;
        }
        if !self.cached {
            self.next = self.time();
            self.cached = true;
        }
        Some(self.next)
    }

    /// Time of crossing line `k` (unused when no crossing is left).
    fn time(&self) -> f32 {
        if self.left == 0 {
            return f32::INFINITY;
        }
        self.clock.time(self.k as f32, self.from, self.to)
    }

    /// Consume the next crossing.
    pub(crate) fn advance(&mut self) {
        self.left -= 1;
        self.k += self.dir;
        self.cached = false;
    }
}

/// Whether every cell entered going from `p` to `t` is inside `grid` and free, given that
/// `start` (the cell of `p`) is. Each iteration consumes at least one crossing, and there are
/// at most `W + H` of them, so the loop's budget is never the reason it ends.
#[inline]
pub(crate) fn free_walk<G: Grid + ?Sized, C: Clock>(
    grid: &G,
    clock_x: C,
    clock_y: C,
    p: Point,
    t: Point,
    start: Cell,
) -> bool {
    let mut ax = Axis::new(p.x, t.x, clock_x);
    let mut ay = Axis::new(p.y, t.y, clock_y);
    let (mut cx, mut cy) = (i64::from(start.0), i64::from(start.1));
    let budget = grid.width() + grid.height() + 2;
    for _ in 0..budget {
        match (ax.next_time(), ay.next_time()) {
            (None, None) => return true,
            (Some(_), None) => {
                cx += ax.dir;
                ax.advance();
            }
            (None, Some(_)) => {
                cy += ay.dir;
                ay.advance();
            }
            (Some(sx), Some(sy)) => {
                if sx < sy {
                    cx += ax.dir;
                    ax.advance();
                } else if sy < sx {
                    cy += ay.dir;
                    ay.advance();
                } else {
                    // Through a grid corner: both side cells, then the diagonal one.
                    if !grid.is_free(cx + ax.dir, cy) || !grid.is_free(cx, cy + ay.dir) {
                        return false;
                    }
                    cx += ax.dir;
                    cy += ay.dir;
                    ax.advance();
                    ay.advance();
                }
            }
        }
        if !grid.is_free(cx, cy) {
            return false;
        }
    }
    // Not reached (the budget exceeds the number of crossings); rejecting is conservative.
    false
}

/// Whether the straight segment `a -> b` enters only free cells inside the lattice (exact,
/// corner-conservative). Points outside `[0, W) x [0, H)` are [`GridError::PointOutside`].
pub fn segment_free<G: Grid + ?Sized>(grid: &G, a: Point, b: Point) -> Result<bool, GridError> {
    let start = grid.cell_of(a)?;
    grid.cell_of(b)?;
    if !grid.is_free(i64::from(start.0), i64::from(start.1)) {
        return Ok(false);
    }
    Ok(free_walk(grid, Linear, Linear, a, b, start))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;

    #[test]
    fn segments_respect_corners() {
        let mut l = Lattice32::new(4, 4).unwrap();
        l.set_blocked(1, 0, true).unwrap();
        // Diagonal through the corner (1,1): touches (1,0), which is blocked.
        assert!(!segment_free(&l, Point::new(0.5, 0.5), Point::new(1.5, 1.5)).unwrap());
        assert!(segment_free(&l, Point::new(0.5, 1.5), Point::new(3.5, 3.5)).unwrap());
        assert!(!segment_free(&l, Point::new(0.5, 0.5), Point::new(3.5, 0.5)).unwrap());
        assert_eq!(
            segment_free(&l, Point::new(0.5, 0.5), Point::new(4.5, 0.5)),
            Err(GridError::PointOutside)
        );
    }
}
