//! Goal bias and range (SPEC 6), as OMPL's RRT, RRTConnect and RRTstar use them: with
//! probability `goal_bias` the candidate is the goal itself, and a candidate farther than
//! `range` from its nearest node is moved to distance `range` on the segment from that node
//! toward it.

use crate::grid::sample::{clamp_half_open, uniform_point};
use crate::math;
use crate::planner::candidate::{candidate, Sampling};
use crate::planner::tree::{Metric, TreeStore};
use crate::planner::{ConfigError, RunError};
use crate::point::Point;
use crate::rng::Rng;

/// OMPL's default goal bias (`goal_bias = 0.05`).
pub const OMPL_GOAL_BIAS: f32 = 0.05;
/// OMPL's default range as a share of the map's diagonal
/// (`magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION = 0.2` of the space's maximum extent).
pub const OMPL_RANGE_SHARE: f32 = 0.2;

/// How a goal-directed planner turns a draw into a candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Steering {
    /// Probability that a candidate is the goal point (in `[0, 1]`).
    pub goal_bias: f32,
    /// Longest step from the nearest node (positive; `f32::INFINITY` for none).
    pub range: f32,
}

impl Steering {
    /// No goal bias and no range: the paper's RRT (section V-B).
    pub const NONE: Steering = Steering { goal_bias: 0.0, range: f32::INFINITY };

    /// OMPL's defaults on a `width x height` map: bias 0.05, range 0.2 x the diagonal.
    pub fn ompl(width: u32, height: u32) -> Steering {
        let (w, h) = (width as f32, height as f32);
        Steering { goal_bias: OMPL_GOAL_BIAS, range: OMPL_RANGE_SHARE * math::exact::sqrt(w * w + h * h) }
    }

    /// A bias outside `[0, 1]` is [`ConfigError::GoalBiasInvalid`]; a range that is NaN or not
    /// above 0 is [`ConfigError::RangeInvalid`].
    pub fn check(self) -> Result<(), ConfigError> {
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(ConfigError::GoalBiasInvalid);
        }
        if self.range.is_nan() || self.range <= 0.0 {
            return Err(ConfigError::RangeInvalid);
        }
        Ok(())
    }

    /// One draw of OMPL's sampler: the goal with probability `goal_bias` (no generator draw
    /// when the bias is 0 or there is no goal), else a uniform point of the map.
    pub fn draw(self, goal: Option<Point>, width: u32, height: u32, rng: &mut Rng) -> Point {
        match goal {
            Some(g) if self.goal_bias > 0.0 && rng.chance(self.goal_bias) => g,
            _ => uniform_point(width, height, rng),
        }
    }

    /// `to`, or the point at distance `range` from `from` toward it when it is farther
    /// (OMPL's `interpolate(from, to, range / d)`), kept inside `[0, W) x [0, H)`.
    pub fn steer(self, from: Point, to: Point, width: u32, height: u32) -> Point {
        let d2 = from.dist2(to);
        if d2.partial_cmp(&(self.range * self.range)) != Some(core::cmp::Ordering::Greater) {
            return to;
        }
        let s = self.range / math::exact::sqrt(d2);
        let (w, h) = (width as f32, height as f32);
        Point::new(
            clamp_half_open(from.x + (to.x - from.x) * s, 0.0, w),
            clamp_half_open(from.y + (to.y - from.y) * s, 0.0, h),
        )
    }

    /// A goal-biased candidate: the goal with probability `goal_bias`, else `sampling`'s
    /// candidate (Algorithm 2 lines 4-5, section V-D), then steered to at most `range` from
    /// its nearest node: `(candidate, parent)`. With [`Steering::NONE`] this is exactly
    /// [`candidate`], draw for draw. Without the kernel feature `steering` (the shipped
    /// firmware leaves it out to keep the M0's flash budget) it is always [`candidate`], and
    /// RRT refuses any other steering with [`ConfigError::SteeringNotBuilt`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn candidate<T: TreeStore + ?Sized>(
        self,
        tree: &T,
        metric: Metric,
        sampling: Sampling,
        goal: Option<Point>,
        width: u32,
        height: u32,
        rng: &mut Rng,
    ) -> Result<(Point, u16), RunError> {
        #[cfg(not(feature = "steering"))]
        {
            let _ = goal;
            candidate(tree, metric, sampling, width, height, rng)
        }
        #[cfg(feature = "steering")]
        let (r, parent) = match goal {
            Some(g) if self.goal_bias > 0.0 && rng.chance(self.goal_bias) => (g, tree.nearest(g, metric)),
            _ => candidate(tree, metric, sampling, width, height, rng)?,
        };
        #[cfg(feature = "steering")]
        {
            if self.range == f32::INFINITY {
                return Ok((r, parent));
            }
            let from = tree.node(parent)?;
            Ok((self.steer(from, r, width, height), parent))
        }
    }
}

impl Default for Steering {
    /// [`Steering::NONE`].
    fn default() -> Self {
        Steering::NONE
    }
}

#[cfg(all(test, feature = "steering"))]
mod tests {
    use crate::planner::*;

    #[test]
    fn steer_stops_at_range_and_checks_its_inputs() {
        let s = Steering { goal_bias: 0.0, range: 2.0 };
        let p = s.steer(Point::new(1.0, 1.0), Point::new(9.0, 1.0), 10, 10);
        assert_eq!(p, Point::new(3.0, 1.0));
        assert_eq!(s.steer(Point::new(1.0, 1.0), Point::new(2.0, 2.0), 10, 10), Point::new(2.0, 2.0));
        assert_eq!(Steering { goal_bias: 1.5, range: 1.0 }.check(), Err(ConfigError::GoalBiasInvalid));
        assert_eq!(Steering { goal_bias: 0.1, range: 0.0 }.check(), Err(ConfigError::RangeInvalid));
        assert_eq!(Steering { goal_bias: 0.1, range: f32::NAN }.check(), Err(ConfigError::RangeInvalid));
        assert!(Steering::NONE.check().is_ok());
        let o = Steering::ompl(30, 40);
        assert_eq!((o.goal_bias, o.range), (0.05, 10.0));
        // A bias of 1 always draws the goal; no goal, a uniform draw.
        let mut rng = Rng::seed_from_u64(3);
        let g = Point::new(4.5, 4.5);
        assert_eq!(Steering { goal_bias: 1.0, range: 1.0 }.draw(Some(g), 10, 10, &mut rng), g);
        assert_ne!(Steering { goal_bias: 1.0, range: 1.0 }.draw(None, 10, 10, &mut rng), g);
    }
}
