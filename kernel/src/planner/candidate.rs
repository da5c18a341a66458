//! Candidate points (Algorithm 2 lines 4-5, and section V-D's L1 variants).

use super::tree::{Metric, TreeStore};
use super::PlanError;
use crate::grid::sample::{clamp_half_open, uniform_point};
use crate::point::Point;
use crate::rng::Rng;

/// How candidate points are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Sampling {
    /// Uniform in `[0, W) x [0, H)` (Algorithm 2 line 4), parent = nearest node.
    #[default]
    Uniform,
    /// Section V-D: a uniform draw `t` with nearest node `P` is moved along its direction
    /// from `P` to L1 distance `D` (pulled in when farther, pushed out when nearer), then
    /// clamped into the map. (The authors' code redraws near draws instead of pushing them
    /// out, and does not clamp.)
    L1Sphere {
        /// `D`.
        distance: f32,
    },
    /// Section V-D's cheaper variant: uniform in the L1 ball of radius `D` around the
    /// nearest node of a uniform draw, clamped into the map.
    L1Ball {
        /// `D`.
        distance: f32,
    },
}

impl Sampling {
    /// The L1 distance `D`, for the L1 variants.
    pub fn l1_distance(self) -> Option<f32> {
        match self {
            Sampling::L1Sphere { distance } | Sampling::L1Ball { distance } => Some(distance),
            Sampling::Uniform => None,
        }
    }

    /// A distance that is not positive and finite is [`PlanError::SamplingDistanceInvalid`].
    pub fn check(self) -> Result<(), PlanError> {
        match self.l1_distance() {
            Some(d) if d.is_nan() || d <= 0.0 || d.is_infinite() => Err(PlanError::SamplingDistanceInvalid),
            _ => Ok(()),
        }
    }
}

/// Draw one candidate `(t, parent)` in a `width x height` map (Algorithm 2 lines 4-5, or
/// section V-D).
pub fn candidate<T: TreeStore + ?Sized>(
    tree: &T,
    metric: Metric,
    sampling: Sampling,
    width: u32,
    height: u32,
    rng: &mut Rng,
) -> (Point, u16) {
    let t = uniform_point(width, height, rng);
    let parent = tree.nearest(t, metric);
    let p = tree.nodes().get(usize::from(parent)).copied().unwrap_or(t);
    let (w, h) = (width as f32, height as f32);
    let moved = match sampling {
        Sampling::Uniform => return (t, parent),
        Sampling::L1Sphere { distance } => {
            let d = p.dist_l1(t);
            if d > 0.0 {
                let s = distance / d;
                Point::new(p.x + (t.x - p.x) * s, p.y + (t.y - p.y) * s)
            } else {
                Point::new(p.x + distance, p.y)
            }
        }
        Sampling::L1Ball { distance } => {
            // (a, b) uniform in [-D, D]^2 maps linearly onto the L1 ball |x| + |y| <= D.
            let a = (rng.unit_f32() * 2.0 - 1.0) * distance;
            let b = (rng.unit_f32() * 2.0 - 1.0) * distance;
            Point::new(p.x + 0.5 * (a + b), p.y + 0.5 * (a - b))
        }
    };
    (Point::new(clamp_half_open(moved.x, 0.0, w), clamp_half_open(moved.y, 0.0, h)), parent)
}
