//! Path feasibility for q-FPS (Algorithm 1): a polyline is feasible iff every straight leg
//! enters only free cells (exact, corner-conservative walk of [`crate::grid::walk`]).

use super::{OracleError, PathOracle};
use crate::grid::walk::segment_free;
use crate::grid::Grid;
use crate::point::Point;
use crate::rng::Rng;

/// Straight-leg path feasibility on one grid, counting every path checked.
#[derive(Debug, Clone)]
pub struct SegmentPaths<'a, G: Grid + ?Sized> {
    grid: &'a G,
    evaluations: u64,
}

impl<'a, G: Grid + ?Sized> SegmentPaths<'a, G> {
    /// Path checks on `grid`.
    pub fn new(grid: &'a G) -> Self {
        SegmentPaths { grid, evaluations: 0 }
    }
}

/// Whether the polyline `start, waypoints..., goal` is collision-free on `grid`.
pub fn polyline_free<G: Grid + ?Sized>(
    grid: &G,
    start: Point,
    waypoints: &[Point],
    goal: Point,
) -> Result<bool, OracleError> {
    let mut from = start;
    for &w in waypoints.iter().chain(core::iter::once(&goal)) {
        if !segment_free(grid, from, w).map_err(|_| OracleError::PointOutside)? {
            return Ok(false);
        }
        from = w;
    }
    Ok(true)
}

impl<G: Grid + ?Sized> PathOracle for SegmentPaths<'_, G> {
    type Grid = G;
    fn grid(&self) -> &G {
        self.grid
    }
    fn path_free(
        &mut self,
        start: Point,
        waypoints: &[Point],
        goal: Point,
        _rng: &mut Rng,
    ) -> Result<bool, OracleError> {
        self.evaluations += 1;
        polyline_free(self.grid, start, waypoints, goal)
    }
    fn evaluations(&self) -> u64 {
        self.evaluations
    }
}
