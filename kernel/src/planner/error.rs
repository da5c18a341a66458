//! The planners' errors, one per operation (as smoltcp's sockets have them):
//! building a planner refuses its inputs with a [`ConfigError`] or its lent buffers with a
//! [`WorkspaceError`] (together a [`BuildError`]), each checked once, in `new`, before any
//! work and before the generator is touched; a running planner fails only with a
//! [`RunError`]. The blocking `plan` functions, which build and run, return a [`PlanError`],
//! which says which of the three it was.
//!
//! No variant stands for an internal invariant: the planners' loops run over their buffers
//! with iterators and total lookups ([`super::TreeStore::node_or_root`], the masks built over
//! the entries themselves), so the errors left are the caller's, or the layers' below.

use super::tree::TreeError;
use crate::oracle::OracleError;
use crate::quantum::QaaError;
use crate::rng::RngError;
use crate::theory::TheoryError;
use core::fmt;

/// Inputs a planner refuses at construction.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ConfigError {
    /// The start (the tree's root) lies outside the map or is not finite.
    StartOutside,
    /// The start lies in a blocked cell.
    StartBlocked,
    /// The goal lies outside the map or is not finite.
    GoalOutside,
    /// The goal lies in a blocked cell: no tree can reach it.
    GoalBlocked,
    /// The goal radius is not positive and finite.
    GoalRadiusInvalid,
    /// The target tree size is zero or over the tree's capacity.
    NodesOutOfRange {
        /// Nodes asked for.
        nodes: usize,
        /// The tree's capacity `M`.
        capacity: usize,
    },
    /// The tree given to the planner holds more than its root.
    TreeNotFresh,
    /// The `l1` iteration rule needs L1-sphere or L1-ball sampling (section V-D).
    RuleNeedsL1Sampling,
    /// The adaptive strategy learns from the final check's outcomes: it needs the check on.
    StrategyNeedsFinalCheck,
    /// An L1 sampling distance that is not positive and finite.
    SamplingDistanceInvalid,
    /// A q-FPS waypoint deviation that is negative or not finite.
    DeviationInvalid,
    /// A goal bias outside `[0, 1]` (SPEC 6).
    GoalBiasInvalid,
    /// A range (or RRT*'s rewire factor) that is NaN or not above 0 (SPEC 6).
    RangeInvalid,
    /// RRT with goal bias or range, asked of a kernel built without the feature `steering`.
    SteeringNotBuilt,
    /// A rule's parameters (`r`, `L`, `D`) are outside its equation's domain.
    Rule(TheoryError),
    /// A quantum-counting precision outside `1..=MAX_PRECISION` (q-FPS).
    Counting(QaaError),
    /// The oracle cannot give what the planner needs (RRT* and q-RRT*: curve lengths).
    Oracle(OracleError),
    /// A parallel planner's workers number 0 or more than its build holds (Pq-RRT, parallel
    /// RRT).
    WorkersOutOfRange {
        /// Workers asked for.
        workers: usize,
        /// Most workers, [`crate::theory::workers::MAX_WORKERS`].
        max: usize,
    },
    /// Pq-RRT's workers share one `k` per database: a fixed rule or the adaptive posterior,
    /// not BBHT (whose `k` grows per attempt within one search).
    StrategyNotParallel,
    /// q-FPS over a space that cannot perturb a waypoint ([`crate::space::Space::sample_near`]).
    NearSamplingMissing,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::StartOutside => f.write_str("the start lies outside the map"),
            ConfigError::StartBlocked => f.write_str("the start lies in a blocked cell"),
            ConfigError::GoalOutside => f.write_str("the goal lies outside the map"),
            ConfigError::GoalBlocked => f.write_str("the goal lies in a blocked cell"),
            ConfigError::GoalRadiusInvalid => f.write_str("the goal radius must be positive and finite"),
            ConfigError::NodesOutOfRange { nodes, capacity } => {
                write!(f, "a tree of {nodes} nodes: must be between 1 and the capacity {capacity}")
            }
            ConfigError::TreeNotFresh => f.write_str("the tree must hold only its root when planning starts"),
            ConfigError::RuleNeedsL1Sampling => {
                f.write_str("the l1 iteration rule needs an L1 sampling distance (section V-D)")
            }
            ConfigError::StrategyNeedsFinalCheck => {
                f.write_str("the adaptive rule learns from the final checks: it cannot run without them")
            }
            ConfigError::SamplingDistanceInvalid => {
                f.write_str("the L1 sampling distance must be positive and finite")
            }
            ConfigError::DeviationInvalid => {
                f.write_str("the waypoint deviation must be non-negative and finite")
            }
            ConfigError::GoalBiasInvalid => f.write_str("the goal bias must lie in [0, 1]"),
            ConfigError::RangeInvalid => f.write_str("the range must be above 0"),
            ConfigError::SteeringNotBuilt => {
                f.write_str("goal bias and range need the kernel feature `steering`")
            }
            ConfigError::Rule(e) => write!(f, "iteration rule: {e}"),
            ConfigError::Counting(e) => write!(f, "quantum simulation: {e}"),
            ConfigError::Oracle(e) => write!(f, "oracle: {e}"),
            ConfigError::WorkersOutOfRange { workers, max } => {
                write!(f, "{workers} workers: must be between 1 and {max}")
            }
            ConfigError::StrategyNotParallel => f.write_str(
                "parallel workers share one k per database: use a fixed rule or adaptive, not bbht",
            ),
            ConfigError::NearSamplingMissing => {
                f.write_str("q-FPS needs a space that samples near a state (its waypoints' perturbation)")
            }
        }
    }
}

impl core::error::Error for ConfigError {}

/// Lent buffers a planner refuses at construction.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum WorkspaceError {
    /// A buffer is shorter than the database (or the path, or the index) needs.
    TooSmall {
        /// Entries (or words) needed.
        need: usize,
        /// Entries (or words) lent.
        have: usize,
    },
    /// The amplitude buffer's length (the database size) is not a power of two.
    NotPowerOfTwo {
        /// Amplitudes lent.
        len: usize,
    },
    /// The adaptive strategy keeps a posterior in its workspace: lend one
    /// (`AdaptiveBuffers`, or `QrrtWorkspace::with_posterior`).
    PosteriorMissing,
    /// The register refused the buffers (more qubits than the simulator's limit).
    Register(QaaError),
    /// A lent tree or spatial index refused its buffers (a capacity of 0 or over 65,536, an
    /// index too small for the tree), or an output path buffer is too short.
    Tree(TreeError),
}

impl fmt::Display for WorkspaceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WorkspaceError::TooSmall { need, have } => {
                write!(f, "workspace too small: {need} entries needed, {have} lent")
            }
            WorkspaceError::NotPowerOfTwo { len } => {
                write!(f, "a database of {len} amplitudes: the size must be a power of two")
            }
            WorkspaceError::PosteriorMissing => f.write_str(
                "the adaptive strategy needs a posterior in its workspace (AdaptiveBuffers, or QrrtWorkspace::with_posterior)",
            ),
            WorkspaceError::Register(e) => write!(f, "quantum simulation: {e}"),
            WorkspaceError::Tree(e) => write!(f, "tree: {e}"),
        }
    }
}

impl core::error::Error for WorkspaceError {}

/// Why a planner could not be built: its inputs or its buffers.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum BuildError {
    /// The inputs.
    Config(ConfigError),
    /// The lent buffers.
    Workspace(WorkspaceError),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Config(e) => fmt::Display::fmt(e, f),
            BuildError::Workspace(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for BuildError {}

/// What can stop a running planner: the layers below it failing, or L1 sampling's redraw
/// budget. RRT, RRT-Connect and RRT* return only `Oracle`, `Tree`, `Rng` and
/// `SamplingBudgetExhausted`; the quantum planners also `Quantum` and `Theory`.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RunError {
    /// The oracle could not answer.
    Oracle(OracleError),
    /// The quantum simulation failed.
    Quantum(QaaError),
    /// A rule's equation had no answer for the round's numbers.
    Theory(TheoryError),
    /// The tree refused a node (a lent tree's index could not grow).
    Tree(TreeError),
    /// The random generator failed.
    Rng(RngError),
    /// The authors' L1 sphere (`Sampling::L1SphereRedraw`) drew `candidate::REDRAW_BUDGET`
    /// points in a row nearer than `D` to the tree.
    SamplingBudgetExhausted,
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Oracle(e) => write!(f, "oracle: {e}"),
            RunError::Quantum(e) => write!(f, "quantum simulation: {e}"),
            RunError::Theory(e) => write!(f, "iteration rule: {e}"),
            RunError::Tree(e) => write!(f, "tree: {e}"),
            RunError::Rng(e) => fmt::Display::fmt(e, f),
            RunError::SamplingBudgetExhausted => f.write_str("L1 redraw budget exhausted (D too large?)"),
        }
    }
}

impl core::error::Error for RunError {}

/// `From<source>` for each error that one of these wraps whole, as the named variant.
macro_rules! wraps {
    ($($t:ident: $($s:ty => $v:ident),*;)*) => {$($(
        impl From<$s> for $t {
            fn from(e: $s) -> Self {
                $t::$v(e)
            }
        }
    )*)*};
}
wraps! {
    ConfigError: TheoryError => Rule;
    WorkspaceError: QaaError => Register;
    BuildError: ConfigError => Config, WorkspaceError => Workspace;
    RunError: OracleError => Oracle, QaaError => Quantum, TheoryError => Theory, TreeError => Tree, RngError => Rng;
    PlanError: ConfigError => Config, WorkspaceError => Workspace, RunError => Run;
}

/// Every way a blocking plan (build, then run) can fail.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PlanError {
    /// The inputs were refused, before any work.
    Config(ConfigError),
    /// The lent buffers were refused, before any work.
    Workspace(WorkspaceError),
    /// The run failed.
    Run(RunError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Config(e) => fmt::Display::fmt(e, f),
            PlanError::Workspace(e) => fmt::Display::fmt(e, f),
            PlanError::Run(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for PlanError {}

impl From<BuildError> for PlanError {
    fn from(e: BuildError) -> Self {
        match e {
            BuildError::Config(e) => PlanError::Config(e),
            BuildError::Workspace(e) => PlanError::Workspace(e),
        }
    }
}

impl From<TreeError> for PlanError {
    /// A tree's own refusal outside a run: its lent buffers, or a path's output buffer.
    fn from(e: TreeError) -> Self {
        PlanError::Workspace(WorkspaceError::Tree(e))
    }
}
