//! Why a plan was refused, with the message that names the option the user gave.

use super::*;

use crate::io::maps::{self, HostLattice};
use qrrt_kernel::planner::{ConfigError, PlanError, RunError};
use qrrt_kernel::Point;

/// Why a plan request was refused or failed; each message names the flag to change.
#[derive(Debug, thiserror::Error)]
pub enum PlanningError {
    /// A rate flag outside [0, 1].
    #[error("{flag} must be in [0, 1], got {value}")]
    Rate {
        /// `--false-positive`, `--false-negative` or `--concentration`.
        flag: &'static str,
        /// Its value.
        value: f32,
    },
    /// A database larger than the host's.
    #[error("--qubits must be at most {MAX_PLAN_QUBITS}, got {0}")]
    TooManyQubits(u32),
    /// Caller coefficients that give no probability here.
    #[error("--coefficients: Eq. pstar with these coefficients gives p* = {p} at r = {concentration}, L = {length}, outside (0, 1]: no iteration count follows from it")]
    Coefficients {
        /// The p* they give.
        p: f32,
        /// The concentration.
        concentration: f32,
        /// The characteristic length.
        length: f32,
    },
    /// A start-to-goal planner asked without a goal.
    #[error("--algo {0} needs --goal x,y")]
    GoalNeeded(&'static str),
    /// A one-node tree with a goal elsewhere.
    #[error("--nodes 1 leaves no room for the goal: the tree holds only the start; with --goal {},{}, give --nodes 2 or more", .0.x, .0.y)]
    NoRoomForGoal(Point),
    /// `--a/--b/--k` with q-FPS.
    #[error("q-FPS checks straight path legs, not LTI curves: --a/--b/--k apply to rrt and qrrt only")]
    QfpsSystem,
    /// An oracle budget that gives no L1 distance.
    #[error("--oracle-budget {budget} gives no positive L1 distance at r = {concentration}")]
    OracleBudget {
        /// `N_X`.
        budget: f32,
        /// The concentration.
        concentration: f32,
    },
    /// L1 sampling with a planner that has none.
    #[error("L1 sampling applies to rrt and qrrt only, not {0}")]
    L1Planner(&'static str),
    /// A map without free cells.
    #[error("the map has no free cell to start from (every cell is blocked; --start cannot help)")]
    NoFreeCell,
    /// A [`MapPrep`] of another map (a caller's mistake, not the user's).
    #[error("internal: a map preparation of another size")]
    OtherPrep,
    /// A report whose parent index lies outside its tree (a planner's mistake).
    #[error("a parent index outside the {0}")]
    ParentOutside(&'static str),
    /// The random lattice could not be made.
    #[error("cannot make a {size} x {size} lattice: {source}")]
    Lattice {
        /// Its side.
        size: u32,
        /// Why.
        source: qrrt_kernel::grid::GridError,
    },
    /// A planner's typed error, with the message that names the flag ([`explain`]).
    #[error("{message}")]
    Plan {
        /// The kernel's error.
        error: PlanError,
        /// What to change.
        message: String,
    },
    /// A limit on the run's size.
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// A map that could not be made or read.
    #[error(transparent)]
    Map(#[from] maps::MapFileError),
    /// Another kernel error, with its own message.
    #[error(transparent)]
    Kernel(#[from] qrrt_kernel::Error),
}

crate::from_kernel!(PlanningError);

/// A kernel plan error with the message that names the option the user gave
/// ([`PlanningError::Plan`]).
pub fn explain(error: PlanError, lattice: &HostLattice, start: Point, goal: Option<Point>) -> PlanningError {
    PlanningError::Plan { error, message: explain_message(error, lattice, start, goal) }
}

/// The message of [`explain`]: a plain mapping from the typed error; nothing is inferred.
pub fn explain_message(e: PlanError, lattice: &HostLattice, start: Point, goal: Option<Point>) -> String {
    let (w, h) = (lattice.width(), lattice.height());
    let at = |p: Point| format!("{},{}", p.x, p.y);
    let g = goal.map(at).unwrap_or_default();
    match e {
        PlanError::Config(ConfigError::StartOutside) => format!("--start {} lies outside the map [0, {w}) x [0, {h})", at(start)),
        PlanError::Config(ConfigError::StartBlocked) => format!("--start {} lies in a blocked cell", at(start)),
        PlanError::Config(ConfigError::GoalOutside) => format!("--goal {g} lies outside the map [0, {w}) x [0, {h})"),
        PlanError::Config(ConfigError::GoalBlocked) => format!("--goal {g} lies in a blocked cell"),
        PlanError::Config(ConfigError::GoalRadiusInvalid) => "--goal-radius must be positive and finite".into(),
        // The host sizes its trees to the request, so a zero is the only way under.
        PlanError::Config(ConfigError::NodesOutOfRange { nodes: 0, .. }) => "--nodes must be at least 1, got 0".into(),
        PlanError::Config(ConfigError::NodesOutOfRange { nodes, capacity }) => {
            format!("--nodes must be in [1, {capacity}], got {nodes}")
        }
        PlanError::Config(ConfigError::SamplingDistanceInvalid) => "--l1-distance must be positive and finite".into(),
        PlanError::Run(RunError::SamplingBudgetExhausted) => format!(
            "--l1-near redraw: {} draws in a row fell nearer than D to the tree; D is too large for this map",
            qrrt_kernel::planner::candidate::REDRAW_BUDGET
        ),
        PlanError::Config(ConfigError::RuleNeedsL1Sampling) => "--rule l1 needs --l1-distance D or --oracle-budget NX".into(),
        PlanError::Config(ConfigError::DeviationInvalid) => "--deviation must be non-negative and finite".into(),
        PlanError::Config(ConfigError::StrategyNeedsFinalCheck) => {
            "--rule adaptive learns from the final checks: drop --no-final-check".into()
        }
        PlanError::Config(ConfigError::Rule(t)) | PlanError::Run(RunError::Theory(t)) => {
            format!("--concentration / map size outside the rule's equation: {t}")
        }
        PlanError::Config(ConfigError::Oracle(qrrt_kernel::oracle::OracleError::LengthUnsupported))
        | PlanError::Run(RunError::Oracle(qrrt_kernel::oracle::OracleError::LengthUnsupported)) => {
            "--a/--b/--k: rrt-star's edge costs and --simplify need curve lengths, which only a diagonal closed loop A - B K has"
                .into()
        }
        other => other.to_string(),
    }
}
