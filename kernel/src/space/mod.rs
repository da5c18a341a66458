//! Configuration spaces beyond lattices (SPEC 8): the seam that makes planners
//! generic over the space they search, and two spaces behind it.
//!
//! The seam follows OMPL's split: a state space (sampling within bounds, a distance,
//! interpolation and steering), a validity checker ([`Space::check_state`]) and a motion
//! validator ([`Space::check_motion`]); the planners in [`planners`] see the space only
//! through the [`Space`] trait. One motion check is one oracle call, whatever its internal
//! resolution (SPEC 8); so is one standalone state check.
//!
//! * [`chain`]: the planar kinematic chain of OMPL's `demos/KinematicChain.h`, and
//!   [`ChainSpace`], its [`Space`] with counted checks;
//! * [`lattice`]: a lattice with its LTI oracle ([`LatticeSpace`]), so that the generic
//!   planners run on the paper's maps too;
//! * [`tree`]: a tree of any space's states in lent slices;
//! * [`order`]: nodes sorted by a key, for exact pruned nearest-node searches;
//! * [`planners`]: RRT, RRT-Connect, q-RRT (with or without goal bias) and q-RRT-Connect
//!   over any [`Space`].
//!
//! The lattice planners of [`crate::planner`] stay as they are (their code paths, goldens and
//! firmware footprint are unchanged); `tests/tests/space.rs` checks that the generic RRT and
//! RRT-Connect on a [`LatticeSpace`] build the lattice planners' trees bit for bit.

pub mod chain;
mod chain_space;
pub mod lattice;
pub mod order;
pub mod planners;
pub mod tree;

pub use chain_space::{ChainPose, ChainSpace};
pub use lattice::LatticeSpace;
pub use tree::SpaceTree;

use crate::oracle::OracleError;
use crate::rng::Rng;

/// A configuration space, its validity checker and its motion validator (SPEC 8).
pub trait Space {
    /// One configuration.
    type State: Copy;
    /// A uniform state within the space's bounds.
    fn sample(&self, rng: &mut Rng) -> Self::State;
    /// The distance between two states (OMPL's `StateSpace::distance`).
    fn distance(&self, a: &Self::State, b: &Self::State) -> f32;
    /// A monotone stand-in for [`Space::distance`] for nearest-node comparisons (the lattice's
    /// squared distance); the default is the distance itself.
    #[inline]
    fn nearness(&self, a: &Self::State, b: &Self::State) -> f32 {
        self.distance(a, b)
    }
    /// A coordinate `c` whose squared difference never exceeds [`Space::nearness`]:
    /// `(c(a) - c(b))^2 <= nearness(a, b)`, both computed in `f32`. A tree with an order buffer
    /// ([`SpaceTree::with_order`]) keeps its nodes sorted by it and prunes its nearest-node
    /// search exactly (the same node as the linear scan). The default, `None`, keeps the
    /// linear scan.
    #[inline]
    fn sort_key(&self, _s: &Self::State) -> Option<f32> {
        None
    }
    /// The state a fraction `t` of the way from `a` to `b` (an `SO(2)` angle the short way).
    fn interpolate(&self, a: &Self::State, b: &Self::State, t: f32) -> Self::State;
    /// The space's maximum extent (OMPL's `getMaximumExtent`; the default range is 0.2 x it).
    fn max_extent(&self) -> f32;
    /// The space's dimension (OMPL's `getDimension`): RRT*'s `d` in
    /// `k_rrt = rewire_factor (e + e / d)`.
    fn dimension(&self) -> usize;
    /// The cost of the motion from `a` to `b` (RRT*'s edge cost; OMPL's path-length
    /// objective's `motionCost`). The default is [`Space::distance`]; a lattice's is its
    /// closed-loop curve's length.
    #[inline]
    fn motion_cost(&self, a: &Self::State, b: &Self::State) -> Result<f32, OracleError> {
        Ok(self.distance(a, b))
    }
    /// Whether two states are one (OMPL's `equalStates`).
    fn same(&self, a: &Self::State, b: &Self::State) -> bool;
    /// OMPL's steering: `to` when it lies within `range` of `from`, else the state at
    /// distance `range` on the interpolation from `from` toward it.
    fn steer(&self, from: &Self::State, to: &Self::State, range: f32) -> Self::State {
        let d = self.distance(from, to);
        if d > range {
            self.interpolate(from, to, range / d)
        } else {
            *to
        }
    }
    /// A state near `near`: each coordinate moved uniformly by up to `deviation` and kept
    /// within the bounds (OMPL's `sampleUniformNear`), for q-FPS's perturbed waypoints. The
    /// default, `None`, is a space without it (q-FPS refuses it).
    #[inline]
    fn sample_near(&self, _near: &Self::State, _deviation: f32, _rng: &mut Rng) -> Option<Self::State> {
        None
    }
    /// One standalone state check (one oracle call): whether `s` is valid.
    fn check_state(&mut self, s: &Self::State, rng: &mut Rng) -> Result<bool, OracleError>;
    /// One motion check (one oracle call): whether the motion from `a` (known valid) to `b` is
    /// valid, `b` included. `rng` is the run's generator (an imperfect oracle draws from it).
    fn check_motion(&mut self, a: &Self::State, b: &Self::State, rng: &mut Rng) -> Result<bool, OracleError>;
    /// Whether [`Space::check_motion`] also decides its first state's validity. When it does
    /// not (OMPL's discrete motion validator assumes the first state valid), a goal tree's
    /// edge, checked from the new child toward its parent, asks [`Space::check_state`] of
    /// the child first, as OMPL's RRTConnect does.
    fn motion_checks_start(&self) -> bool;
}
