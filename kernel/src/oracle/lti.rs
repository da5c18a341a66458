//! The perfect LTI oracle on one grid, counting every query.

use super::system::{ClosedLoop, LtiSystem, SystemError};
use super::{OracleError, Reachability};
use crate::grid::Grid;
use crate::point::Point;
use crate::rng::Rng;

/// The perfect LTI oracle (SPEC 2) on one grid, counting every call.
#[derive(Debug, Clone)]
pub struct LtiOracle<'a, G: Grid + ?Sized> {
    grid: &'a G,
    closed: ClosedLoop,
    evaluations: u64,
}

impl<'a, G: Grid + ?Sized> LtiOracle<'a, G> {
    /// An oracle for `system` on `grid`; an unusable `A - B K` is a [`SystemError`].
    pub fn new(grid: &'a G, system: &LtiSystem) -> Result<Self, SystemError> {
        Ok(Self::with_closed_loop(grid, ClosedLoop::new(system)?))
    }

    /// An oracle from an already checked closed loop.
    pub fn with_closed_loop(grid: &'a G, closed: ClosedLoop) -> Self {
        LtiOracle { grid, closed, evaluations: 0 }
    }

    /// The grid this oracle checks against.
    pub fn grid(&self) -> &'a G {
        self.grid
    }

    /// The closed loop in use.
    pub fn closed_loop(&self) -> &ClosedLoop {
        &self.closed
    }

    /// One counted query (no RNG needed).
    pub fn query(&mut self, p: Point, t: Point) -> Result<bool, OracleError> {
        self.evaluations += 1;
        self.closed.reachable(self.grid, p, t)
    }
}

impl<G: Grid + ?Sized> Reachability for LtiOracle<'_, G> {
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
    fn curve_length(&self, p: Point, t: Point) -> Result<f32, OracleError> {
        super::length::curve_length(&self.closed, p, t)
    }
}
