//! Candidate points (Algorithm 2 lines 4-5, and section V-D's L1 variants).

use crate::grid::sample::{clamp_half_open, uniform_point};
use crate::planner::tree::{Metric, TreeStore};
use crate::planner::{ConfigError, RunError};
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
    /// clamped into the map. (`--l1-near push`; the authors' code is [`Sampling::L1SphereRedraw`].)
    L1Sphere {
        /// `D`.
        distance: f32,
    },
    /// Section V-D as the authors' code ran it (`--l1-near redraw`): a uniform draw nearer
    /// than `D` (L1) to its nearest node is drawn again; a farther one is pulled in along its
    /// direction to L1 distance `D`. It is never clamped, and needs no clamp: it lies on the
    /// segment between two points of the map. At most [`REDRAW_BUDGET`] draws per candidate,
    /// then [`RunError::SamplingBudgetExhausted`]. The candidates differ from the push-out's:
    /// they point away from the tree, never back into it.
    L1SphereRedraw {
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
            Sampling::L1Sphere { distance }
            | Sampling::L1SphereRedraw { distance }
            | Sampling::L1Ball { distance } => Some(distance),
            Sampling::Uniform => None,
        }
    }

    /// A distance that is not positive and finite is [`ConfigError::SamplingDistanceInvalid`].
    pub fn check(self) -> Result<(), ConfigError> {
        match self.l1_distance() {
            Some(d) if d.is_nan() || d <= 0.0 || d.is_infinite() => Err(ConfigError::SamplingDistanceInvalid),
            _ => Ok(()),
        }
    }
}

/// Draws [`Sampling::L1SphereRedraw`] makes for one candidate before it gives up.
pub const REDRAW_BUDGET: u32 = 1024;

/// Draw one candidate `(t, parent)` in a `width x height` map (Algorithm 2 lines 4-5, or
/// section V-D). Only [`Sampling::L1SphereRedraw`] can fail
/// ([`RunError::SamplingBudgetExhausted`]).
pub fn candidate<T: TreeStore + ?Sized>(
    tree: &T,
    metric: Metric,
    sampling: Sampling,
    width: u32,
    height: u32,
    rng: &mut Rng,
) -> Result<(Point, u16), RunError> {
    candidate_counted(tree, metric, sampling, width, height, rng).map(|(t, parent, _)| (t, parent))
}

/// [`candidate`], and the uniform draws it made (1, or up to [`REDRAW_BUDGET`] for
/// [`Sampling::L1SphereRedraw`]).
pub fn candidate_counted<T: TreeStore + ?Sized>(
    tree: &T,
    metric: Metric,
    sampling: Sampling,
    width: u32,
    height: u32,
    rng: &mut Rng,
) -> Result<(Point, u16, u32), RunError> {
    // Uniform sampling (RRT's and q-RRT's default) draws once, outside the redraw loop.
    if matches!(sampling, Sampling::Uniform) {
        let t = uniform_point(width, height, rng);
        return Ok((t, tree.nearest(t, metric), 1));
    }
    let (w, h) = (width as f32, height as f32);
    // One loop, one nearest-node search in the code: only the redraw goes round more than once.
    for draws in 1..REDRAW_BUDGET + 1 {
        let t = uniform_point(width, height, rng);
        let parent = tree.nearest(t, metric);
        let p = tree.nodes().get(usize::from(parent)).copied().unwrap_or(t);
        let moved = match sampling {
            Sampling::L1SphereRedraw { distance } | Sampling::L1Sphere { distance } => {
                let d = p.dist_l1(t);
                if d < distance && matches!(sampling, Sampling::L1SphereRedraw { .. }) {
                    continue;
                }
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
            Sampling::Uniform => t,
        };
        // The redraw's point lies between p and t, in the map: the clamp leaves it as it is.
        let clamped = Point::new(clamp_half_open(moved.x, 0.0, w), clamp_half_open(moved.y, 0.0, h));
        return Ok((clamped, parent, draws));
    }
    Err(RunError::SamplingBudgetExhausted)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Tree;

    #[test]
    fn redraw_lands_on_the_sphere_far_from_the_tree() {
        let mut tree: Tree<4> = Tree::new(Point::new(1.5, 1.5));
        tree.push(Point::new(8.5, 8.5), 0).unwrap();
        let mut rng = Rng::seed_from_u64(4);
        let d = 3.0f32;
        let mut redrawn = 0;
        for _ in 0..2000 {
            // The same draws by hand: uniform points until one lies D or more from its nearest
            // node, then pulled in to D.
            let mut copy = rng.clone();
            let (want, want_parent) = loop {
                let t = uniform_point(10, 10, &mut copy);
                let parent = tree.nearest(t, Metric::L2);
                let p = tree.nodes()[usize::from(parent)];
                if p.dist_l1(t) >= d {
                    let s = d / p.dist_l1(t);
                    break (Point::new(p.x + (t.x - p.x) * s, p.y + (t.y - p.y) * s), parent);
                }
                redrawn += 1;
            };
            let (t, parent) =
                candidate(&tree, Metric::L2, Sampling::L1SphereRedraw { distance: d }, 10, 10, &mut rng)
                    .unwrap();
            assert_eq!((t, parent), (want, want_parent));
            let p = tree.nodes()[usize::from(parent)];
            assert!((p.dist_l1(t) - d).abs() < 1e-4, "{p:?} {t:?}");
            assert!(t.x >= 0.0 && t.y >= 0.0 && t.x < 10.0 && t.y < 10.0, "{t:?}");
        }
        // About a third of the map lies within L1 distance 3 of a node: many draws were redrawn.
        assert!(redrawn > 400, "{redrawn}");
    }

    #[test]
    fn redraw_reports_an_exhausted_budget() {
        // Every point of a 4 x 4 map is within L1 distance 8 of (2, 2).
        let tree: Tree<2> = Tree::new(Point::new(2.0, 2.0));
        let mut rng = Rng::seed_from_u64(1);
        let got = candidate(&tree, Metric::L1, Sampling::L1SphereRedraw { distance: 8.0 }, 4, 4, &mut rng);
        assert_eq!(got, Err(RunError::SamplingBudgetExhausted));
    }
}
