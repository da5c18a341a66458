//! Proposition 1's imperfect oracle: a perfect one with random errors drawn from the run's
//! generator (SPEC 2, so the run stays deterministic).

use super::{OracleError, PathOracle, Reachability};
use crate::point::Point;
use crate::rng::Rng;

/// An oracle with false-positive rate `q` and false-negative rate `v` (paper Proposition 1):
/// each call asks the inner oracle, then draws one [`Rng::chance`] from the run's generator;
/// a true answer turns false with probability `v`, a false one true with probability `q`.
/// It wraps a point-to-point [`Reachability`] oracle or a q-FPS [`PathOracle`] alike. The
/// final check ([`Reachability::check`], [`PathOracle::check_path`]) is the paper's
/// deterministic classical check: it asks the inner oracle and draws no error.
#[derive(Debug, Clone)]
pub struct ImperfectOracle<O> {
    inner: O,
    q: f32,
    v: f32,
}

impl<O> ImperfectOracle<O> {
    /// Wrap `inner`; `q` or `v` outside `[0, 1]` (or NaN) is [`OracleError::RateOutOfRange`].
    pub fn new(inner: O, q: f32, v: f32) -> Result<Self, OracleError> {
        if !(0.0..=1.0).contains(&q) || !(0.0..=1.0).contains(&v) {
            return Err(OracleError::RateOutOfRange);
        }
        Ok(ImperfectOracle { inner, q, v })
    }

    /// The wrapped oracle.
    pub fn inner(&self) -> &O {
        &self.inner
    }

    /// Flip the true answer with the rate that applies to it.
    fn distort(&self, truth: bool, rng: &mut Rng) -> bool {
        let flip = rng.chance(if truth { self.v } else { self.q });
        truth != flip
    }
}

impl<O: Reachability> Reachability for ImperfectOracle<O> {
    type Grid = O::Grid;
    fn grid(&self) -> &O::Grid {
        self.inner.grid()
    }
    fn reachable(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        let truth = self.inner.reachable(p, t, rng)?;
        Ok(self.distort(truth, rng))
    }
    fn evaluations(&self) -> u64 {
        self.inner.evaluations()
    }
    fn check(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.inner.check(p, t, rng)
    }
    // A screened target is unreachable in truth; its (distorted) evaluation still asks
    // `reachable`, so the errors and their draws are the same.
    fn screens_targets(&self) -> bool {
        self.inner.screens_targets()
    }
    fn unreachable_target(&self, t: Point) -> bool {
        self.inner.unreachable_target(t)
    }
    fn curve_length(&self, p: Point, t: Point) -> Result<f32, OracleError> {
        self.inner.curve_length(p, t)
    }
}

impl<O: PathOracle> PathOracle for ImperfectOracle<O> {
    type Grid = O::Grid;
    fn grid(&self) -> &O::Grid {
        self.inner.grid()
    }
    fn path_free(
        &mut self,
        start: Point,
        waypoints: &[Point],
        goal: Point,
        rng: &mut Rng,
    ) -> Result<bool, OracleError> {
        let truth = self.inner.path_free(start, waypoints, goal, rng)?;
        Ok(self.distort(truth, rng))
    }
    fn evaluations(&self) -> u64 {
        self.inner.evaluations()
    }
    fn check_path(
        &mut self,
        start: Point,
        waypoints: &[Point],
        goal: Point,
        rng: &mut Rng,
    ) -> Result<bool, OracleError> {
        self.inner.check_path(start, waypoints, goal, rng)
    }
}
