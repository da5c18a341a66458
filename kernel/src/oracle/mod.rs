//! The oracle layer: reachability of a target from a parent (SPEC section 2, paper section
//! V-A), and feasibility of a whole path (q-FPS, Algorithm 1).
//!
//! Closed-loop reference tracking in continuous time: from parent `p` toward target `t`,
//! `x(s) = t + exp((A - B K) s) (p - t)`, `s >= 0`. `reachable(p, t)` is true iff every cell
//! the curve enters for `s` in `[0, inf]` (so `t`'s cell too) is inside the grid and free.
//!
//! * [`system`]: the plant and controller, and the stability check of `A - B K`;
//! * [`exact`]: the exact crossing-time walk for a diagonal closed loop (the paper's);
//! * [`conservative`]: the Lyapunov-box method for any other stable closed loop;
//! * [`LtiOracle`]: the counted perfect oracle on one grid;
//! * [`FastLtiOracle`]: the same answers with fast paths (a summed-area table of blocked
//!   cells skips most walks; the host's oracle);
//! * [`ImperfectOracle`]: Proposition 1's oracle with false-positive and false-negative rates;
//! * [`SegmentPaths`]: straight-leg path feasibility for q-FPS;
//! * [`length`]: the length of a closed-loop curve (RRT*'s edge cost, SPEC 6).
//!
//! The traits [`Reachability`] and [`PathOracle`] are the seams to the planner layer: an
//! oracle owns (a reference to) its grid, and the planners see the map only through it.

pub mod conservative;
pub mod exact;
pub mod fast;
mod imperfect;
pub mod length;
mod lti;
pub mod paths;
pub mod system;

pub use fast::{FastLtiOracle, FastPaths};
pub use imperfect::ImperfectOracle;
pub use lti::LtiOracle;
pub use paths::SegmentPaths;
pub use system::{ClosedLoop, LtiSystem, Mat2, Method, SystemError};

use crate::grid::Grid;
use crate::point::Point;
use crate::rng::Rng;
use core::fmt;

/// Why an oracle could not answer.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum OracleError {
    /// A parent, target or waypoint lies outside `[0, W) x [0, H)`, or is not finite.
    PointOutside,
    /// The conservative method reached its step cap ([`conservative::MAX_STEPS`]) before it
    /// could decide: the oracle's own limit, not the caller's budget.
    Undecided,
    /// An imperfect oracle's error rate is outside `[0, 1]` (or NaN).
    RateOutOfRange,
    /// The curve length of this closed loop is not available: only diagonal closed loops
    /// have it ([`length::curve_length`]).
    LengthUnsupported,
}

impl fmt::Display for OracleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            OracleError::PointOutside => "a point of the query lies outside the map (or is not finite)",
            OracleError::Undecided => {
                "the conservative oracle could not decide within its step cap (a stiff or slowly converging closed loop)"
            }
            OracleError::RateOutOfRange => "an oracle error rate must lie in [0, 1]",
            OracleError::LengthUnsupported => {
                "curve lengths need a diagonal closed loop A - B K (the paper's is diagonal)"
            }
        })
    }
}

impl core::error::Error for OracleError {}

/// Anything that answers "is `t` reachable from `p`" on its grid, and counts the answers.
pub trait Reachability {
    /// The map the oracle checks against.
    type Grid: Grid + ?Sized;
    /// The oracle's map (the planners take the width, height and free cells from here).
    fn grid(&self) -> &Self::Grid;
    /// Whether `t` is reachable from `p`. `rng` is the run's generator (used by
    /// [`ImperfectOracle`] to draw its errors; a perfect oracle ignores it).
    fn reachable(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError>;
    /// How many times [`Reachability::reachable`] has been called.
    fn evaluations(&self) -> u64;
    /// The final classical check of a measured entry (Algorithm 2 line 16): in the paper a
    /// deterministic check with the true oracle. The default asks [`Reachability::reachable`];
    /// [`ImperfectOracle`] asks its inner oracle and draws no error.
    fn check(&mut self, p: Point, t: Point, rng: &mut Rng) -> Result<bool, OracleError> {
        self.reachable(p, t, rng)
    }
    /// Whether [`Reachability::unreachable_target`] can ever answer `true`. The default
    /// `false` lets a planner skip the screen (and its code) entirely.
    #[inline]
    fn screens_targets(&self) -> bool {
        false
    }
    /// A sound early reject, not counted as a call: `true` only when no parent can reach `t`
    /// (SPEC 2: `t`'s own cell is blocked); q-RRT then skips the nearest-parent search of
    /// such a draw and asks [`Reachability::reachable`] from the root instead, which must
    /// answer `false` (cheaply: an oracle that screens should reject such a target before
    /// any walk). The default never claims it.
    #[inline]
    fn unreachable_target(&self, t: Point) -> bool {
        let _ = t;
        false
    }
    /// The length of the curve from `p` toward `t` (SPEC 6's edge cost), not counted as a
    /// call. The default is [`OracleError::LengthUnsupported`]; [`LtiOracle`] answers for a
    /// diagonal closed loop ([`length::curve_length`]).
    fn curve_length(&self, p: Point, t: Point) -> Result<f32, OracleError> {
        let _ = (p, t);
        Err(OracleError::LengthUnsupported)
    }
}

/// Anything that answers "is the polyline `start, waypoints..., goal` feasible" (q-FPS,
/// Algorithm 1 lines 4 and 13), and counts the answers.
pub trait PathOracle {
    /// The map the oracle checks against.
    type Grid: Grid + ?Sized;
    /// The oracle's map.
    fn grid(&self) -> &Self::Grid;
    /// Whether every leg of the polyline is feasible.
    fn path_free(
        &mut self,
        start: Point,
        waypoints: &[Point],
        goal: Point,
        rng: &mut Rng,
    ) -> Result<bool, OracleError>;
    /// How many paths have been checked.
    fn evaluations(&self) -> u64;
    /// The final classical check of the measured path (Algorithm 1 line 13), with the true
    /// oracle: the default asks [`PathOracle::path_free`]; [`ImperfectOracle`] asks its inner
    /// oracle and draws no error.
    fn check_path(
        &mut self,
        start: Point,
        waypoints: &[Point],
        goal: Point,
        rng: &mut Rng,
    ) -> Result<bool, OracleError> {
        self.path_free(start, waypoints, goal, rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;

    fn lat(rows: &[&str]) -> Lattice32 {
        let mut l = Lattice32::new(rows[0].len() as u32, rows.len() as u32).unwrap();
        for (y, r) in rows.iter().enumerate() {
            for (x, c) in r.bytes().enumerate() {
                if c == b'@' {
                    l.set_blocked(x as u32, y as u32, true).unwrap();
                }
            }
        }
        l
    }

    #[test]
    fn paper_system_is_diagonal() {
        let c = ClosedLoop::new(&LtiSystem::PAPER).unwrap();
        assert_eq!(c.method(), Method::Exact);
        let m = c.matrix();
        assert!((m[0][0] + 2.7).abs() < 1e-6 && m[1][1] == -4.0 && m[0][1] == 0.0 && m[1][0] == 0.0);
        let unstable = LtiSystem { a: [[1.0, 0.0], [0.0, 1.0]], b: [[0.0; 2]; 2], k: [[0.0; 2]; 2] };
        assert_eq!(ClosedLoop::new(&unstable), Err(SystemError::Unstable));
        // Stable but huge: the determinant overflows to +inf, which still reads as positive.
        let stiff = ClosedLoop::from_matrix([[-1e30, 0.0], [0.0, -1e30]], Method::Exact).unwrap();
        assert_eq!(stiff.method(), Method::Exact);
        assert_eq!(
            ClosedLoop::from_matrix([[-1.0, 1.0], [0.0, -1.0]], Method::Exact),
            Err(SystemError::NotDiagonal)
        );
        assert_eq!(
            ClosedLoop::from_matrix([[f32::NAN, 0.0], [0.0, -1.0]], Method::Exact),
            Err(SystemError::NotFinite)
        );
    }

    #[test]
    fn corridor_and_wall() {
        let l = lat(&["....", ".@..", "...."]);
        let mut o = LtiOracle::new(&l, &LtiSystem::PAPER).unwrap();
        assert!(o.query(Point::new(0.5, 0.5), Point::new(3.5, 0.5)).unwrap());
        assert!(!o.query(Point::new(0.5, 1.5), Point::new(3.5, 1.5)).unwrap());
        // Target in a blocked cell.
        assert!(!o.query(Point::new(0.5, 0.5), Point::new(1.5, 1.5)).unwrap());
        // Exactly through the corner (1,1): x and y rates differ, so use a symmetric loop.
        let c = ClosedLoop::from_matrix([[-3.0, 0.0], [0.0, -3.0]], Method::Exact).unwrap();
        assert!(!c.reachable(&l, Point::new(0.5, 0.5), Point::new(2.5, 2.5)).unwrap());
        assert!(c.reachable(&l, Point::new(2.5, 0.5), Point::new(3.5, 2.5)).unwrap());
        assert_eq!(o.query(Point::new(0.5, 0.5), Point::new(4.0, 0.5)), Err(OracleError::PointOutside));
        assert_eq!(o.evaluations(), 4);
    }

    #[test]
    fn conservative_agrees_on_easy_cases() {
        let l = lat(&["........", "...@@...", "........", "........"]);
        let c = ClosedLoop::from_matrix([[-2.7, 0.0], [0.0, -4.0]], Method::Conservative).unwrap();
        assert!(c.reachable(&l, Point::new(0.5, 0.5), Point::new(7.5, 0.5)).unwrap());
        assert!(!c.reachable(&l, Point::new(0.5, 1.5), Point::new(7.5, 1.5)).unwrap());
        let rot = ClosedLoop::from_matrix([[-1.0, -2.0], [2.0, -1.0]], Method::Conservative).unwrap();
        assert!(rot.reachable(&l, Point::new(6.5, 3.5), Point::new(6.6, 3.4)).unwrap());
        assert!(!rot.reachable(&l, Point::new(0.5, 3.5), Point::new(4.5, 1.5)).unwrap());
    }

    #[test]
    fn a_stiff_loop_is_decided_in_open_space_and_undecided_near_walls() {
        // Eigenvalues -1e-4 +- 100 i: the curve circles its target for ~1e4 time units.
        let stiff = ClosedLoop::from_matrix([[-1e-4, 100.0], [-100.0, -1e-4]], Method::Conservative).unwrap();
        let mut l = Lattice32::new(32, 32).unwrap();
        // In open space the Lyapunov ellipse's box is free at once: reachable.
        assert_eq!(stiff.reachable(&l, Point::new(16.5, 16.5), Point::new(16.6, 16.5)), Ok(true));
        // A circle of radius 0.6 around a cell centre never enters the four diagonal cells,
        // but the ellipse's box touches them: the stepping must follow the spiral, and the
        // step cap ends it. That is the oracle's own limit, not a guess.
        for (x, y) in [(15, 15), (17, 15), (15, 17), (17, 17)] {
            l.set_blocked(x, y, true).unwrap();
        }
        let (p, t) = (Point::new(17.1, 16.5), Point::new(16.5, 16.5));
        assert_eq!(stiff.reachable(&l, p, t), Err(OracleError::Undecided));
    }

    #[test]
    fn huge_stable_loops_are_not_called_unstable() {
        let l = Lattice32::new(8, 8).unwrap();
        // A - B K with entries near 1e30: the unscaled Lyapunov solve overflows f32.
        let big = ClosedLoop::from_matrix([[-1e30, 2.0], [-1.0, -1e30]], Method::Conservative).unwrap();
        assert!(big.reachable(&l, Point::new(1.5, 1.5), Point::new(6.5, 5.5)).unwrap());
        let small = ClosedLoop::from_matrix([[-1e-30, 1e-31], [0.0, -2e-30]], Method::Conservative).unwrap();
        assert!(small.reachable(&l, Point::new(1.5, 1.5), Point::new(1.6, 1.5)).is_ok());
    }

    #[test]
    fn imperfect_rates() {
        let l = lat(&["....", "....", "...."]);
        let o = LtiOracle::new(&l, &LtiSystem::PAPER).unwrap();
        let mut io = ImperfectOracle::new(o, 0.0, 0.25).unwrap();
        let mut rng = Rng::seed_from_u64(11);
        let mut neg = 0;
        for _ in 0..4000 {
            if !io.reachable(Point::new(0.5, 0.5), Point::new(3.5, 2.5), &mut rng).unwrap() {
                neg += 1;
            }
        }
        assert!((850..1150).contains(&neg), "{neg}");
        assert_eq!(io.evaluations(), 4000);
        // The final check is truthful and draws nothing from the generator.
        let before = rng.clone().next_u64();
        assert!(io.check(Point::new(0.5, 0.5), Point::new(3.5, 2.5), &mut rng).unwrap());
        assert_eq!(rng.next_u64(), before);
        assert_eq!(
            ImperfectOracle::new(LtiOracle::new(&l, &LtiSystem::PAPER).unwrap(), 1.5, 0.0).unwrap_err(),
            OracleError::RateOutOfRange
        );
    }

    #[test]
    fn segment_paths_respect_corners() {
        let l = lat(&["....", "@...", "...."]);
        let mut paths = SegmentPaths::new(&l);
        let mut rng = Rng::seed_from_u64(1);
        let wp = [Point::new(2.5, 0.5)];
        assert!(paths.path_free(Point::new(0.5, 0.5), &wp, Point::new(3.5, 2.5), &mut rng).unwrap());
        assert!(!paths.path_free(Point::new(0.5, 0.5), &[], Point::new(0.5, 2.5), &mut rng).unwrap());
        assert_eq!(paths.evaluations(), 2);
    }
}
