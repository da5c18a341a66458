//! The kinematic chain as a [`Space`] (SPEC 8): OMPL's `KinematicChainSpace` with its
//! validity checker and `DiscreteMotionValidator`, counting every check it answers.

use crate::oracle::OracleError;
use crate::rng::Rng;
use crate::space::chain::{ChainState, KinematicChain, MAX_LINKS};
use crate::space::Space;
use core::f32::consts::PI;

/// A chain configuration with its joints: the angles, and the link end points they put the
/// chain at (computed once when the pose is made, so that the nearest-node search compares
/// joints with no trigonometry: OMPL's chain distance is the sum of the joints' distances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainPose {
    /// The joint angles (the first `d` are used).
    pub angles: ChainState,
    joints: [(f32, f32); MAX_LINKS + 1],
}

impl Default for ChainPose {
    fn default() -> Self {
        ChainPose { angles: [0.0; MAX_LINKS], joints: [(0.0, 0.0); MAX_LINKS + 1] }
    }
}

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

    /// The pose of `angles`.
    pub fn pose(&self, angles: &ChainState) -> ChainPose {
        ChainPose { angles: *angles, joints: self.chain.joints(angles) }
    }

    /// The benchmark's start pose.
    pub fn start(&self) -> ChainPose {
        self.pose(&self.chain.start())
    }

    /// The benchmark's goal pose.
    pub fn goal(&self) -> ChainPose {
        self.pose(&self.chain.goal())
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
    type State = ChainPose;

    /// Each of the `d` angles uniform in `[-pi, pi)` (the unused tail stays 0).
    fn sample(&self, rng: &mut Rng) -> ChainPose {
        let mut s = [0.0; MAX_LINKS];
        for a in s.iter_mut().take(self.chain.links()) {
            *a = -PI + 2.0 * PI * rng.unit_f32();
        }
        self.pose(&s)
    }

    fn distance(&self, a: &ChainPose, b: &ChainPose) -> f32 {
        if self.linear {
            self.chain.euclidean_distance(&a.angles, &b.angles)
        } else {
            self.chain.distance(&a.angles, &b.angles)
        }
    }

    /// The chain distance from the cached joints (the sum of the joints' distances, which
    /// is OMPL's formula rearranged), or the Euclidean distance over the angles.
    fn nearness(&self, a: &ChainPose, b: &ChainPose) -> f32 {
        if self.linear {
            return self.chain.euclidean_distance(&a.angles, &b.angles);
        }
        let links = self.chain.links();
        a.joints
            .iter()
            .zip(b.joints.iter())
            .skip(1)
            .take(links)
            .map(|(p, q)| crate::math::sqrt((p.0 - q.0) * (p.0 - q.0) + (p.1 - q.1) * (p.1 - q.1)))
            .sum()
    }

    fn interpolate(&self, a: &ChainPose, b: &ChainPose, t: f32) -> ChainPose {
        let s = if self.linear {
            self.chain.lerp(&a.angles, &b.angles, t)
        } else {
            self.chain.interpolate(&a.angles, &b.angles, t)
        };
        self.pose(&s)
    }

    /// OMPL's `sampleUniformNear`: each of the `d` angles moved by `(2 u - 1) deviation`, `u`
    /// one [`Rng::unit_f32`], then wrapped into `[-pi, pi)` (`SO2StateSpace::enforceBounds`),
    /// or clamped into `[-pi, pi]` in the [`ChainSpace::linear`] space; for q-FPS's waypoints.
    fn sample_near(&self, near: &ChainPose, deviation: f32, rng: &mut Rng) -> Option<ChainPose> {
        let mut s = [0.0; MAX_LINKS];
        for (a, &c) in s.iter_mut().zip(near.angles.iter()).take(self.chain.links()) {
            let v = c + (rng.unit_f32() * 2.0 - 1.0) * deviation;
            *a = if self.linear {
                v.clamp(-PI, PI)
            } else {
                let w = v - 2.0 * PI * crate::math::floor((v + PI) / (2.0 * PI));
                // Rounding can leave `pi` itself; it is `-pi` on the circle.
                if w >= PI {
                    w - 2.0 * PI
                } else {
                    w
                }
            };
        }
        Some(self.pose(&s))
    }

    /// The bounds' diagonal, `2 pi sqrt(d)` (OMPL's `RealVectorStateSpace` extent).
    fn max_extent(&self) -> f32 {
        2.0 * PI * crate::math::sqrt(self.chain.links() as f32)
    }

    /// One angle per link.
    fn dimension(&self) -> usize {
        self.chain.links()
    }

    /// OMPL's `equalStates`: every angle within twice the machine epsilon.
    fn same(&self, a: &ChainPose, b: &ChainPose) -> bool {
        a.angles
            .iter()
            .zip(b.angles.iter())
            .take(self.chain.links())
            .all(|(x, y)| crate::math::abs(x - y) < 2.0 * f32::EPSILON)
    }

    fn check_state(&mut self, s: &ChainPose, _rng: &mut Rng) -> Result<bool, OracleError> {
        self.state_checks += 1;
        Ok(self.chain.is_valid(&s.angles))
    }

    fn check_motion(&mut self, a: &ChainPose, b: &ChainPose, _rng: &mut Rng) -> Result<bool, OracleError> {
        self.motion_checks += 1;
        Ok(if self.linear {
            self.chain.check_motion_linear(&a.angles, &b.angles)
        } else {
            self.chain.check_motion(&a.angles, &b.angles)
        })
    }

    /// OMPL's discrete motion validator assumes its first state valid.
    fn motion_checks_start(&self) -> bool {
        false
    }
}
