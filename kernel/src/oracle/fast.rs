//! The LTI oracle with fast paths: [`LtiOracle`](super::LtiOracle)'s answers
//! exactly, with most walks skipped.
//!
//! For the paper's diagonal closed loop each coordinate moves monotonically from `p` to `t`
//! (SPEC 2), so every cell the curve enters lies in the box of cells spanned by `p`'s and
//! `t`'s cells; the exact walk ([`crate::grid::walk`]) only ever steps inside that box. Hence:
//!
//! * `t`'s cell blocked: unreachable (the walk always enters `t`'s cell, last);
//! * the whole box free ([`BlockedSums`], four reads): reachable, without a walk;
//! * otherwise: the exact walk.
//!
//! Any other closed loop gets no fast path (its curve may leave the box): every query is the
//! conservative method, as in [`LtiOracle`](super::LtiOracle). The oracle also screens
//! targets for q-RRT ([`Reachability::unreachable_target`]).

use super::length;
use super::system::{ClosedLoop, Method};
use super::{OracleError, Reachability};
use crate::grid::sums::BlockedSums;
use crate::grid::{Cell, Grid, GridError};
use crate::point::Point;
use crate::rng::Rng;

/// How the oracle's queries were answered.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FastPaths {
    /// `p`'s cell was blocked (no walk).
    pub start_blocked: u64,
    /// `t`'s cell was blocked (no walk).
    pub target_blocked: u64,
    /// The box of cells between `p` and `t` was free: reachable, no walk.
    pub free_box: u64,
    /// The exact walk (or, for a non-diagonal loop, the conservative method) answered.
    pub walks: u64,
}

impl FastPaths {
    /// Queries answered without a walk.
    pub fn skipped(&self) -> u64 {
        self.start_blocked + self.target_blocked + self.free_box
    }
}

/// The perfect LTI oracle (SPEC 2) with the fast paths of this module, counting every call.
#[derive(Debug, Clone)]
pub struct FastLtiOracle<'a, G: Grid + ?Sized> {
    grid: &'a G,
    sums: BlockedSums<'a>,
    closed: ClosedLoop,
    evaluations: u64,
    paths: FastPaths,
}

impl<'a, G: Grid + ?Sized> FastLtiOracle<'a, G> {
    /// An oracle for `closed` on `grid`, its summed-area table written into `storage`
    /// ([`BlockedSums::len_for`] entries, else [`GridError::BufferTooSmall`]).
    pub fn new(grid: &'a G, closed: ClosedLoop, storage: &'a mut [u32]) -> Result<Self, GridError> {
        let sums = BlockedSums::build(grid, storage)?;
        Ok(FastLtiOracle { grid, sums, closed, evaluations: 0, paths: FastPaths::default() })
    }

    /// An oracle over a table already built for `grid` ([`BlockedSums::from_table`]); a table
    /// of another size is [`GridError::TooLarge`].
    pub fn with_sums(grid: &'a G, closed: ClosedLoop, sums: BlockedSums<'a>) -> Result<Self, GridError> {
        if sums.size() != (grid.width(), grid.height()) {
            return Err(GridError::TooLarge {
                need: grid.cells(),
                have: sums.size().0 as usize * sums.size().1 as usize,
            });
        }
        Ok(FastLtiOracle { grid, sums, closed, evaluations: 0, paths: FastPaths::default() })
    }

    /// The closed loop in use.
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.closed
    }

    /// How the queries so far were answered.
    pub fn fast_paths(&self) -> FastPaths {
        self.paths
    }

    /// One counted query (no RNG needed).
    pub fn query(&mut self, p: Point, t: Point) -> Result<bool, OracleError> {
        self.evaluations += 1;
        if self.closed.method() != Method::Exact {
            self.paths.walks += 1;
            return self.closed.reachable(self.grid, p, t);
        }
        let outside = |_| OracleError::PointOutside;
        let pc = self.grid.cell_of(p).map_err(outside)?;
        let tc = self.grid.cell_of(t).map_err(outside)?;
        // Either blocked cell is a `false` from the walk too.
        if !self.free(tc) {
            self.paths.target_blocked += 1;
            return Ok(false);
        }
        if !self.free(pc) {
            self.paths.start_blocked += 1;
            return Ok(false);
        }
        let (x0, x1) = (pc.0.min(tc.0), pc.0.max(tc.0));
        let (y0, y1) = (pc.1.min(tc.1), pc.1.max(tc.1));
        if self.sums.blocked_in(x0, y0, x1, y1) == 0 {
            self.paths.free_box += 1;
            return Ok(true);
        }
        self.paths.walks += 1;
        self.closed.reachable(self.grid, p, t)
    }

    fn free(&self, c: Cell) -> bool {
        self.grid.is_free(i64::from(c.0), i64::from(c.1))
    }
}

impl<G: Grid + ?Sized> Reachability for FastLtiOracle<'_, G> {
    type Grid = G;
    fn grid(&self) -> &G {
        self.grid
    }
    fn reachable(&mut self, p: Point, t: Point, _rng: &mut Rng) -> Result<bool, OracleError> {
        self.query(p, t)
    }
    fn evaluations(&self) -> u64 {
        self.evaluations
    }
    fn screens_targets(&self) -> bool {
        self.closed.method() == Method::Exact
    }
    fn unreachable_target(&self, t: Point) -> bool {
        self.screens_targets() && self.grid.cell_of(t).is_ok_and(|c| !self.free(c))
    }
    fn curve_length(&self, p: Point, t: Point) -> Result<f32, OracleError> {
        length::curve_length(&self.closed, p, t)
    }
}
