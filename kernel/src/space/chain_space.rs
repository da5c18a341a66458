//! The kinematic chain as a [`Space`] (SPEC 8): OMPL's `KinematicChainSpace` with its
//! validity checker and `DiscreteMotionValidator`, counting every check it answers.

use crate::oracle::OracleError;
use crate::rng::Rng;
use crate::space::chain::{ChainState, KinematicChain, MAX_LINKS};
use crate::space::Space;
use core::f32::consts::PI;

/// A [`KinematicChain`] as a [`Space`], with counters of the checks it answered (the
/// planners' simulated evaluations included: the counters are the simulator's work, the
/// planners' `oracle_calls` their accounting).
#[derive(Debug, Clone)]
pub struct ChainSpace {
    chain: KinematicChain,
    linear: bool,
    motion_checks: u64,
    state_checks: u64,
}

impl ChainSpace {
    /// The chain as OMPL's demo defines its space (`KinematicChainSpace`): the chain
    /// distance, short-way interpolation.
    pub fn new(chain: KinematicChain) -> Self {
        ChainSpace { chain, linear: false, motion_checks: 0, state_checks: 0 }
    }

    /// The chain in `RealVectorStateSpace`'s terms: Euclidean distance over the angles and
    /// straight interpolation, no wrap (what OMPL's Python bindings run, since they cannot
    /// override a state space's distance; `bench/chain`'s like-for-like comparison).
    pub fn linear(chain: KinematicChain) -> Self {
        ChainSpace { chain, linear: true, motion_checks: 0, state_checks: 0 }
    }

    /// Whether this is the [`ChainSpace::linear`] space.
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// The chain.
    pub fn chain(&self) -> &KinematicChain {
        &self.chain
    }

    /// Motion checks answered so far.
    pub fn motion_checks(&self) -> u64 {
        self.motion_checks
    }

    /// Standalone state checks answered so far.
    pub fn state_checks(&self) -> u64 {
        self.state_checks
    }
}

impl Space for ChainSpace {
    type State = ChainState;

    /// Each of the `d` angles uniform in `[-pi, pi)` (the unused tail stays 0).
    fn sample(&self, rng: &mut Rng) -> ChainState {
        let mut s = [0.0; MAX_LINKS];
        for a in s.iter_mut().take(self.chain.links()) {
            *a = -PI + 2.0 * PI * rng.unit_f32();
        }
        s
    }

    fn distance(&self, a: &ChainState, b: &ChainState) -> f32 {
        if self.linear {
            self.chain.euclidean_distance(a, b)
        } else {
            self.chain.distance(a, b)
        }
    }

    fn interpolate(&self, a: &ChainState, b: &ChainState, t: f32) -> ChainState {
        if self.linear {
            self.chain.lerp(a, b, t)
        } else {
            self.chain.interpolate(a, b, t)
        }
    }

    /// The bounds' diagonal, `2 pi sqrt(d)` (OMPL's `RealVectorStateSpace` extent).
    fn max_extent(&self) -> f32 {
        2.0 * PI * crate::math::sqrt(self.chain.links() as f32)
    }

    /// OMPL's `equalStates`: every angle within twice the machine epsilon.
    fn same(&self, a: &ChainState, b: &ChainState) -> bool {
        a.iter()
            .zip(b.iter())
            .take(self.chain.links())
            .all(|(x, y)| crate::math::abs(x - y) < 2.0 * f32::EPSILON)
    }

    fn check_state(&mut self, s: &ChainState, _rng: &mut Rng) -> Result<bool, OracleError> {
        self.state_checks += 1;
        Ok(self.chain.is_valid(s))
    }

    fn check_motion(&mut self, a: &ChainState, b: &ChainState, _rng: &mut Rng) -> Result<bool, OracleError> {
        self.motion_checks += 1;
        Ok(if self.linear { self.chain.check_motion_linear(a, b) } else { self.chain.check_motion(a, b) })
    }

    /// OMPL's discrete motion validator assumes its first state valid.
    fn motion_checks_start(&self) -> bool {
        false
    }
}
