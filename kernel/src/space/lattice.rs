//! A lattice and its LTI oracle as a [`Space`] (SPEC 1, 2 and 6): points of `[0, W) x [0, H)`,
//! the Euclidean distance, straight-line interpolation clamped into the map, and one
//! reachability query per motion check.

use crate::grid::sample::{clamp_half_open, uniform_point};
use crate::grid::Grid;
use crate::math;
use crate::oracle::{OracleError, Reachability};
use crate::planner::Steering;
use crate::point::Point;
use crate::rng::Rng;
use crate::space::Space;

/// A lattice [`Space`] over a reachability oracle (which it borrows and whose counter it
/// advances).
#[derive(Debug)]
pub struct LatticeSpace<'a, O: ?Sized> {
    oracle: &'a mut O,
    width: u32,
    height: u32,
}

impl<'a, O: Reachability + ?Sized> LatticeSpace<'a, O> {
    /// The oracle's map as a space.
    pub fn new(oracle: &'a mut O) -> Self {
        let (width, height) = (oracle.grid().width(), oracle.grid().height());
        LatticeSpace { oracle, width, height }
    }

    /// The oracle.
    pub fn oracle(&self) -> &O {
        self.oracle
    }
}

impl<O: Reachability + ?Sized> Space for LatticeSpace<'_, O> {
    type State = Point;

    /// Algorithm 2 line 4's uniform point.
    fn sample(&self, rng: &mut Rng) -> Point {
        uniform_point(self.width, self.height, rng)
    }

    fn distance(&self, a: &Point, b: &Point) -> f32 {
        math::exact::sqrt(a.dist2(*b))
    }

    /// The squared distance, as the lattice planners' nearest-node search compares it.
    fn nearness(&self, a: &Point, b: &Point) -> f32 {
        a.dist2(*b)
    }

    fn interpolate(&self, a: &Point, b: &Point, t: f32) -> Point {
        let (w, h) = (self.width as f32, self.height as f32);
        Point::new(
            clamp_half_open(a.x + (b.x - a.x) * t, 0.0, w),
            clamp_half_open(a.y + (b.y - a.y) * t, 0.0, h),
        )
    }

    /// The map's diagonal.
    fn max_extent(&self) -> f32 {
        let (w, h) = (self.width as f32, self.height as f32);
        math::exact::sqrt(w * w + h * h)
    }

    fn dimension(&self) -> usize {
        2
    }

    /// The closed-loop curve's length ([`Reachability::curve_length`]), RRT*'s edge cost.
    fn motion_cost(&self, a: &Point, b: &Point) -> Result<f32, OracleError> {
        self.oracle.curve_length(*a, *b)
    }

    fn same(&self, a: &Point, b: &Point) -> bool {
        a == b
    }

    /// SPEC 6's range, as the lattice planners steer ([`Steering::steer`]).
    fn steer(&self, from: &Point, to: &Point, range: f32) -> Point {
        Steering { goal_bias: 0.0, range }.steer(*from, *to, self.width, self.height)
    }

    /// Whether the point's cell is inside the map and free.
    fn check_state(&mut self, s: &Point, _rng: &mut Rng) -> Result<bool, OracleError> {
        let grid = self.oracle.grid();
        Ok(grid.cell_of(*s).is_ok_and(|c| grid.is_free(i64::from(c.0), i64::from(c.1))))
    }

    /// `reach(a, b)` (SPEC 2).
    fn check_motion(&mut self, a: &Point, b: &Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.oracle.reachable(*a, *b, rng)
    }

    /// `reach(a, b)` enters `a`'s cell: the query decides it.
    fn motion_checks_start(&self) -> bool {
        true
    }
}
