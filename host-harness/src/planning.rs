//! Host driver for the planners: one `qrrt plan` run from a request to a SPEC 5 report.

use crate::io::maps::{self, HostLattice};
use qrrt_kernel::grid::components::{label_components, max_components};
use qrrt_kernel::grid::sums::BlockedSums;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::oracle::{
    ClosedLoop, FastLtiOracle, ImperfectOracle, LtiOracle, LtiSystem, PathOracle, Reachability, SegmentPaths,
};
use qrrt_kernel::planner::adaptive::{AdaptiveConfig, Posterior};
use qrrt_kernel::planner::connect::{self, ConnectConfig};
use qrrt_kernel::planner::qconnect::{self, Interleave, QconnectConfig};
use qrrt_kernel::planner::qfps::{self, PathCount, QfpsConfig, QfpsWorkspace};
use qrrt_kernel::planner::qgoal::{self, GoalBiasDesign, QgoalConfig};
use qrrt_kernel::planner::qround::{BridgeEntry, GoalWorkspace, KindStats, Posteriors, Search};
use qrrt_kernel::planner::qrrt::{self as kq, Entry, QrrtConfig, QrrtWorkspace};
use qrrt_kernel::planner::qstar::{self, QstarConfig};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::rules::{Environment, IterationRule, Strategy};
use qrrt_kernel::planner::simplify;
use qrrt_kernel::planner::star::{self, StarBuffers, StarConfig, StarTree};
use qrrt_kernel::planner::BucketIndex;
use qrrt_kernel::planner::{
    Budget, ConfigError, Goal, Metric, PlanError, PlanStats, RunError, Sampling, Status, Steering, TreeStore,
};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::theory;
use qrrt_kernel::theory::PStarCoefficients;
use qrrt_kernel::{Point, Rng};
use serde::{Deserialize, Serialize, Serializer};
use std::collections::BTreeMap;

/// Tree capacity of the host build (`--nodes` may not exceed it).
pub const TREE_CAPACITY: usize = crate::trees::MAX_NODES;
/// Oracle calls the simplification of one path may spend by default.
pub const DEFAULT_SIMPLIFY_BUDGET: u64 = 10_000;
/// Points a path may grow to while it is simplified (shortcuts add points on their lines).
pub const SIMPLIFY_ROOM: usize = 4096;
/// Largest database of the host build.
pub const MAX_PLAN_QUBITS: u32 = 20;

/// The planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Algo {
    /// q-RRT (Algorithm 2).
    Qrrt,
    /// Classical RRT (with a goal: OMPL's goal bias and range, SPEC 6).
    Rrt,
    /// q-FPS (Algorithm 1).
    Qfps,
    /// RRT-Connect as OMPL's RRTConnect runs it (SPEC 6).
    #[serde(rename = "rrt-connect")]
    RrtConnect,
    /// RRT* as OMPL's RRTstar runs it (SPEC 6).
    #[serde(rename = "rrt-star")]
    RrtStar,
    /// Goal-biased q-RRT: q-RRT's rounds with OMPL's range and a goal bias.
    #[serde(rename = "qrrt-goal")]
    QrrtGoal,
    /// q-RRT-Connect: two trees grown by q-RRT rounds, joined by amplified bridge rounds.
    #[serde(rename = "qrrt-connect")]
    QrrtConnect,
    /// q-RRT*: goal-biased q-RRT's amplified extension, then RRT*'s choose-parent and rewiring.
    #[serde(rename = "qrrt-star")]
    QrrtStar,
}

impl Algo {
    /// SPEC 5 name.
    pub fn name(self) -> &'static str {
        match self {
            Algo::Qrrt => "qrrt",
            Algo::Rrt => "rrt",
            Algo::Qfps => "qfps",
            Algo::RrtConnect => "rrt-connect",
            Algo::RrtStar => "rrt-star",
            Algo::QrrtGoal => "qrrt-goal",
            Algo::QrrtConnect => "qrrt-connect",
            Algo::QrrtStar => "qrrt-star",
        }
    }

    /// Whether it is one of the goal-directed quantum planners (issue 21).
    pub fn is_quantum_goal(self) -> bool {
        matches!(self, Algo::QrrtGoal | Algo::QrrtConnect | Algo::QrrtStar)
    }

    /// Whether it is anytime (RRT*, q-RRT*): it spends its budget improving the path.
    pub fn is_anytime(self) -> bool {
        matches!(self, Algo::RrtStar | Algo::QrrtStar)
    }

    /// Whether it plans with two trees (its report has `goal_nodes`).
    pub fn is_bidirectional(self) -> bool {
        matches!(self, Algo::RrtConnect | Algo::QrrtConnect)
    }

    /// Whether it grows trees toward a goal with goal bias and range (SPEC 6).
    pub fn is_classical_tree(self) -> bool {
        matches!(self, Algo::Rrt | Algo::RrtConnect | Algo::RrtStar)
    }
}

/// A q-RRT iteration rule or search strategy, as the user names it (SPEC 3). The rules that
/// model the environment get `r` and `L` from the request, and only they do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QrrtRule {
    /// Eq. pstar as printed.
    Paper,
    /// The authors' code.
    Reference,
    /// Algorithm 2 line 10 as printed (size(T) where the code has the databases built).
    PrintedLine10,
    /// Theorem 2.
    P2,
    /// The code's averaging with Eq. pstar refitted to LTI reachability: the built-in fit
    /// (`None`) or the caller's coefficients.
    Fitted(Option<PStarCoefficients>),
    /// The true `m` (simulator only).
    Exact,
    /// Quantum counting with `bits` precision bits.
    Counting {
        /// Precision bits `t`.
        bits: u32,
    },
    /// BBHT search.
    Bbht,
    /// Section V-D's Eq. L1 (needs an L1 distance).
    L1,
    /// The adaptive rule: learns k from the final checks, needs no r, L or m.
    Adaptive,
}

impl QrrtRule {
    /// The name the CLI and the reports use.
    pub fn name(self) -> &'static str {
        match self {
            QrrtRule::Paper => "paper",
            QrrtRule::Reference => "reference",
            QrrtRule::PrintedLine10 => "line10",
            QrrtRule::P2 => "p2",
            QrrtRule::Fitted(_) => "fitted",
            QrrtRule::Exact => "exact",
            QrrtRule::Counting { .. } => "counting",
            QrrtRule::Bbht => "bbht",
            QrrtRule::L1 => "l1",
            QrrtRule::Adaptive => "adaptive",
        }
    }

    /// The kernel strategy, given the environment the `p*` and L1 rules assume and the
    /// adaptive rule's constants.
    pub fn strategy(self, env: Environment, adaptive: AdaptiveConfig) -> Strategy {
        match self {
            QrrtRule::Paper => Strategy::Fixed(IterationRule::Paper(env)),
            QrrtRule::Reference => Strategy::Fixed(IterationRule::Reference(env)),
            QrrtRule::PrintedLine10 => Strategy::Fixed(IterationRule::PrintedLine10(env)),
            QrrtRule::P2 => Strategy::Fixed(IterationRule::P2(env)),
            QrrtRule::Fitted(c) => {
                Strategy::Fixed(IterationRule::Fitted(env, c.unwrap_or(PStarCoefficients::LTI_FIT)))
            }
            QrrtRule::Exact => Strategy::Fixed(IterationRule::Exact),
            QrrtRule::Counting { bits } => Strategy::Fixed(IterationRule::Counting { bits }),
            QrrtRule::Bbht => Strategy::Bbht,
            QrrtRule::L1 => Strategy::Fixed(IterationRule::L1 { concentration: env.concentration }),
            QrrtRule::Adaptive => Strategy::Adaptive(adaptive),
        }
    }
}

/// Where candidates come from, as the user gave it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum L1Request {
    /// Plain uniform sampling.
    None,
    /// A fixed L1 distance `D`.
    Distance(f32),
    /// `D` from an oracle-call budget `N_X` and `r` (Eq. L1inverse).
    OracleBudget(f32),
}

/// What RRT and q-RRT share: the tree they grow.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeRequest {
    /// Target tree size `M`.
    pub nodes: usize,
    /// Nearest-parent metric.
    pub metric: Metric,
    /// Goal and radius.
    pub goal: Option<(Point, f32)>,
    /// L1-distance sampling (section V-D).
    pub l1: L1Request,
    /// Where an L1 candidate goes: on the sphere (pushing near draws out, or redrawing them
    /// as the authors' code did) or in the ball.
    pub l1_shape: L1Shape,
    /// Goal bias (SPEC 6) of RRT and RRT*; `None`: OMPL's 0.05 with a goal, 0 without.
    pub goal_bias: Option<f32>,
    /// Range (SPEC 6) of the classical planners, `f32::INFINITY` for none; `None`: OMPL's
    /// 0.2 x the diagonal with a goal (always for RRT-Connect and RRT*), none for RRT without
    /// a goal (the paper's RRT).
    pub range: Option<f32>,
}

/// Where section V-D's L1 candidates go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum L1Shape {
    /// On the sphere; near draws pushed out, then clamped into the map (`--l1-near push`).
    #[default]
    Push,
    /// On the sphere; near draws redrawn, never clamped: the authors' code (`--l1-near redraw`).
    Redraw,
    /// Uniform in the ball (`--l1-ball`).
    Ball,
}

impl Default for TreeRequest {
    /// The paper's 11-node tree, Euclidean parent, uniform sampling, no goal.
    fn default() -> Self {
        TreeRequest {
            nodes: 11,
            metric: Metric::L2,
            goal: None,
            l1: L1Request::None,
            l1_shape: L1Shape::Push,
            goal_bias: None,
            range: None,
        }
    }
}

/// q-RRT's own settings.
#[derive(Debug, Clone, PartialEq)]
pub struct QrrtRequest {
    /// The tree.
    pub tree: TreeRequest,
    /// Database qubits `n`.
    pub qubits: u32,
    /// Iteration rule or strategy.
    pub rule: QrrtRule,
    /// Final check on.
    pub final_check: bool,
    /// The adaptive rule's constants (used by `QrrtRule::Adaptive` only).
    pub adaptive: AdaptiveConfig,
}

impl Default for QrrtRequest {
    /// The paper's configuration: `n = 9`, the `reference` rule, the final check.
    fn default() -> Self {
        QrrtRequest {
            tree: TreeRequest::default(),
            qubits: 9,
            rule: QrrtRule::Reference,
            final_check: true,
            adaptive: AdaptiveConfig::default(),
        }
    }
}

/// q-FPS's own settings.
#[derive(Debug, Clone, PartialEq)]
pub struct QfpsRequest {
    /// Goal and radius (q-FPS plans to it).
    pub goal: (Point, f32),
    /// Database qubits `n`.
    pub qubits: u32,
    /// Waypoints `K` per path.
    pub waypoints: usize,
    /// Waypoint deviation (cells).
    pub deviation: f32,
    /// How feasible paths are counted.
    pub count: PathCount,
    /// Final check on.
    pub final_check: bool,
}

impl QfpsRequest {
    /// The defaults (`n = 9`, 3 waypoints, deviation 8, counting with 7 bits) toward `goal`.
    pub fn to(goal: Point) -> Self {
        let k = QfpsConfig::default();
        QfpsRequest {
            goal: (goal, 1.0),
            qubits: 9,
            waypoints: k.waypoints,
            deviation: k.deviation,
            count: k.count,
            final_check: k.final_check,
        }
    }
}

/// The goal-directed quantum planners' own settings (goal-biased q-RRT, q-RRT-Connect).
#[derive(Debug, Clone, PartialEq)]
pub struct QuantumGoalRequest {
    /// The tree (`nodes` caps each tree; `goal_bias` and `range` as for RRT; no L1 sampling).
    pub tree: TreeRequest,
    /// Database qubits `n`.
    pub qubits: u32,
    /// `k` from the true `m` (a bound) instead of the prior-free posterior.
    pub exact: bool,
    /// Where goal-biased q-RRT's bias acts.
    pub design: GoalBiasDesign,
    /// When q-RRT-Connect's bridge rounds run.
    pub interleave: Interleave,
    /// q-RRT-Connect's direct classical connection attempts (issue 34; `--no-direct` turns
    /// them off).
    pub direct: bool,
}

impl QuantumGoalRequest {
    /// The defaults (`n = 9`, the posterior, the default design and interleaving) for `tree`.
    pub fn new(tree: TreeRequest) -> Self {
        QuantumGoalRequest {
            tree,
            qubits: 9,
            exact: false,
            design: GoalBiasDesign::default(),
            interleave: Interleave::default(),
            direct: true,
        }
    }

    /// The rule's name in reports: `exact` or `adaptive`.
    pub fn rule_name(&self) -> &'static str {
        if self.exact {
            "exact"
        } else {
            "adaptive"
        }
    }

    /// The planner `algo` (qrrt-goal, qrrt-connect or qrrt-star) with these settings; `None`
    /// for any other algorithm.
    pub fn planner(self, algo: Algo) -> Option<Planner> {
        match algo {
            Algo::QrrtGoal => Some(Planner::QrrtGoal(self)),
            Algo::QrrtConnect => Some(Planner::QrrtConnect(self)),
            Algo::QrrtStar => Some(Planner::QrrtStar(self)),
            _ => None,
        }
    }

    /// The kernel's search.
    pub fn search(&self) -> Search {
        if self.exact {
            Search::Exact
        } else {
            Search::default()
        }
    }
}

/// The planner and its own settings.
#[derive(Debug, Clone, PartialEq)]
pub enum Planner {
    /// q-RRT.
    Qrrt(QrrtRequest),
    /// Classical RRT.
    Rrt(TreeRequest),
    /// q-FPS.
    Qfps(QfpsRequest),
    /// RRT-Connect (`nodes` caps each tree; no L1 sampling).
    RrtConnect(TreeRequest),
    /// RRT* (`nodes` caps the tree; no L1 sampling).
    RrtStar(TreeRequest),
    /// Goal-biased q-RRT.
    QrrtGoal(QuantumGoalRequest),
    /// q-RRT-Connect.
    QrrtConnect(QuantumGoalRequest),
    /// q-RRT* (`nodes` caps the tree, at most 65,535).
    QrrtStar(QuantumGoalRequest),
}

impl Planner {
    /// Which algorithm this is.
    pub fn algo(&self) -> Algo {
        match self {
            Planner::Qrrt(_) => Algo::Qrrt,
            Planner::Rrt(_) => Algo::Rrt,
            Planner::Qfps(_) => Algo::Qfps,
            Planner::RrtConnect(_) => Algo::RrtConnect,
            Planner::RrtStar(_) => Algo::RrtStar,
            Planner::QrrtGoal(_) => Algo::QrrtGoal,
            Planner::QrrtConnect(_) => Algo::QrrtConnect,
            Planner::QrrtStar(_) => Algo::QrrtStar,
        }
    }
}

/// Everything one plan needs besides the lattice and the RNG.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    /// The planner.
    pub planner: Planner,
    /// Start (default: centre of a random cell of the largest component).
    pub start: Option<Point>,
    /// Concentration `r` for the rules that model the map (default: the blocked share).
    pub concentration: Option<f32>,
    /// Budgets.
    pub budget: Budget,
    /// Seed (reported).
    pub seed: u64,
    /// The plant and controller of the oracle (default: the paper's).
    pub system: LtiSystem,
    /// Imperfect-oracle false-positive rate `q` (Proposition 1; 0 = perfect).
    pub false_positive: f32,
    /// Imperfect-oracle false-negative rate `v`.
    pub false_negative: f32,
    /// Simplify a found path (SPEC 6, OMPL's `PathSimplifier`), its checks counted in
    /// `oracle_calls`.
    pub simplify: bool,
    /// Oracle calls the simplification may spend, beyond the planning's budget (as OMPL gives
    /// its simplifier a time of its own).
    pub simplify_budget: u64,
    /// Wall-clock limit of the planning (not of the simplification); `None`: none.
    pub time_limit: Option<std::time::Duration>,
}

impl PlanRequest {
    /// A request for `planner` with every other setting at its default.
    pub fn new(planner: Planner) -> Self {
        PlanRequest {
            planner,
            start: None,
            concentration: None,
            budget: Budget::default(),
            seed: 1,
            system: LtiSystem::PAPER,
            false_positive: 0.0,
            false_negative: 0.0,
            simplify: false,
            simplify_budget: DEFAULT_SIMPLIFY_BUDGET,
            time_limit: None,
        }
    }

    /// q-RRT at the paper's configuration with `nodes` nodes and `qubits` qubits.
    pub fn qrrt(nodes: usize, qubits: u32, rule: QrrtRule) -> Self {
        let tree = TreeRequest { nodes, ..TreeRequest::default() };
        PlanRequest::new(Planner::Qrrt(QrrtRequest { tree, qubits, rule, ..QrrtRequest::default() }))
    }

    /// Classical RRT with `nodes` nodes.
    pub fn rrt(nodes: usize) -> Self {
        PlanRequest::new(Planner::Rrt(TreeRequest { nodes, ..TreeRequest::default() }))
    }

    /// The tree settings of a tree planner's request (`None` for q-FPS).
    pub fn tree(&self) -> Option<&TreeRequest> {
        match &self.planner {
            Planner::Qrrt(q) => Some(&q.tree),
            Planner::Rrt(t) | Planner::RrtConnect(t) | Planner::RrtStar(t) => Some(t),
            Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(&q.tree),
            Planner::Qfps(_) => None,
        }
    }

    /// The tree settings, mutably (see [`PlanRequest::tree`]).
    pub fn tree_mut(&mut self) -> Option<&mut TreeRequest> {
        match &mut self.planner {
            Planner::Qrrt(q) => Some(&mut q.tree),
            Planner::Rrt(t) | Planner::RrtConnect(t) | Planner::RrtStar(t) => Some(t),
            Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(&mut q.tree),
            Planner::Qfps(_) => None,
        }
    }

    /// The q-RRT settings of a q-RRT request.
    pub fn qrrt_mut(&mut self) -> Option<&mut QrrtRequest> {
        match &mut self.planner {
            Planner::Qrrt(q) => Some(q),
            _ => None,
        }
    }

    /// This request with its tree settings changed by `f` (no effect for q-FPS).
    pub fn with_tree(mut self, f: impl FnOnce(&mut TreeRequest)) -> Self {
        if let Some(t) = self.tree_mut() {
            f(t);
        }
        self
    }

    /// This request with its q-RRT settings changed by `f` (no effect for other planners).
    pub fn with_qrrt(mut self, f: impl FnOnce(&mut QrrtRequest)) -> Self {
        if let Some(q) = self.qrrt_mut() {
            f(q);
        }
        self
    }
}

/// `{"width", "height"}` of SPEC 5.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MapSize {
    /// `W`.
    pub width: u32,
    /// `H`.
    pub height: u32,
}

fn is_zero(v: &u64) -> bool {
    *v == 0
}

/// Serialize a kernel [`Status`] as its SPEC 5 spelling (serde `serialize_with`).
pub fn status_name<S: Serializer>(s: &Status, ser: S) -> Result<S::Ok, S::Error> {
    ser.serialize_str(s.as_str())
}

/// Read a status back from its SPEC 5 spelling.
pub fn status_from_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Status, D::Error> {
    let name = <String as serde::Deserialize>::deserialize(d)?;
    [Status::Complete, Status::TreeFull, Status::BudgetExhausted, Status::GoalUnreachable]
        .into_iter()
        .find(|s| s.as_str() == name)
        .ok_or_else(|| serde::de::Error::custom(format!("unknown status {name:?}")))
}

/// SPEC 5's object plus extras.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanReport {
    /// `qrrt`, `rrt` or `qfps`.
    pub algorithm: Algo,
    /// Map size.
    pub map: MapSize,
    /// Seed of the run.
    pub seed: u64,
    /// Tree nodes (root first); for q-FPS the measured path's waypoints.
    pub nodes: Vec<[f32; 2]>,
    /// Parent of each node (`parents[0] = 0`, `parents[i] < i`).
    pub parents: Vec<u16>,
    /// Oracle calls (SPEC 3).
    pub oracle_calls: u64,
    /// Classical evaluations for phase masks.
    pub oracle_evaluations: u64,
    /// Databases built.
    pub databases: u64,
    /// Final checks that failed.
    pub failed_final_checks: u64,
    /// `complete`, `tree_full` or `budget_exhausted`.
    #[serde(serialize_with = "status_name")]
    pub status: Status,
    /// Path root -> goal node (SPEC 6: start to the exact goal, every leg
    /// `reach(x_i, x_i+1)`): present whenever a goal was given, empty when it was not reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path: Option<Vec<[f32; 2]>>,
    /// The sum of the path legs' curve lengths (SPEC 6; q-FPS's legs are straight). Absent
    /// without a path, and when the closed loop has no curve length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_length: Option<f64>,
    /// The path after simplification, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplified_path: Option<Vec<[f32; 2]>>,
    /// Its length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplified_path_length: Option<f64>,
    /// Oracle calls the simplification spent (included in `oracle_calls`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simplify_oracle_calls: Option<u64>,
    /// Planning calls beyond `--max-oracle-calls`: at most one unit that cannot be priced
    /// before it starts (RRT's last goal attempt, a `counting` rule's count; see
    /// `qrrt_kernel::planner::Budget`). Absent when 0.
    #[serde(skip_serializing_if = "is_zero")]
    pub budget_overrun: u64,
    /// Wall time the simplification took, in seconds (not serialised: outputs depend on the
    /// inputs and seed alone).
    #[serde(skip)]
    pub simplify_seconds: f64,
    /// The goal tree of a bidirectional planner (`goal_nodes[0]` = the goal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_nodes: Option<Vec<[f32; 2]>>,
    /// Its parents (`goal_parents[i] < i`; the edge is `reach(child, parent)`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_parents: Option<Vec<u16>>,
    /// The goal-directed quantum planners' rounds by kind (`grow_start`, `grow_goal`,
    /// `bridge`), each with its realised reachable share.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rounds: Option<BTreeMap<&'static str, RoundKind>>,
    /// q-RRT-Connect's direct classical connection attempts (one oracle call each, included
    /// in `oracle_calls`); absent when they are off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direct_attempts: Option<u64>,
    /// Goal bias in use (classical planners with a goal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal_bias: Option<f32>,
    /// Range in use (classical planners; absent when unlimited).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f32>,
    /// Iteration rule (q-RRT).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rule: Option<&'static str>,
    /// Database qubits (q-RRT, q-FPS).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qubits: Option<u32>,
    /// Candidate points drawn.
    pub samples: u64,
    /// Grover iterates applied.
    pub grover_iterations: u64,
    /// Admissions the oracle had tagged unreachable (only without the final check).
    pub unmarked_admissions: u64,
    /// Attempts to join the goal point to a node within the goal radius (one oracle call
    /// each, included in `oracle_calls`).
    pub goal_attempts: u64,
    /// Sum of marked entries over databases.
    pub marked_total: u64,
    /// Concentration given to the rules that model the map (the blocked share unless given).
    pub concentration: f32,
    /// The paper's characteristic length `sqrt(W H)` of the map (the `L` of Eq. pstar), not a
    /// path length: that is `path_length`.
    pub characteristic_length: f32,
    /// L1 distance `D` in use (section V-D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub l1_distance: Option<f32>,
    /// Goal point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f32; 2]>,
    /// The realised reachable share: marked entries over all database entries, over all
    /// databases (q-RRT and q-FPS; absent without a database).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reachable_share: Option<f64>,
    /// Oracle calls per admitted node (`oracle_calls / (nodes - 1)`; absent with no node
    /// admitted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calls_per_node: Option<f64>,
    /// Tree edges (both trees', each in its direction) and simplified-path legs (path legs
    /// for q-FPS) that the exact oracle rejects, checked after planning (outside
    /// `oracle_calls`). Always 0 with a perfect oracle; with an imperfect one, edges
    /// admitted without a final check can be infeasible.
    pub infeasible_edges: u64,
}

/// One kind of round of a goal-directed quantum planner.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct RoundKind {
    /// Databases built.
    pub rounds: u64,
    /// Marked entries over all their entries.
    pub marked: u64,
    /// Entries (`rounds x 2^n`).
    pub entries: u64,
    /// The realised reachable share `marked / entries`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub share: Option<f64>,
    /// Oracle calls spent: `2j - 1` per iterate of a `j`-query oracle (a bridge's 3) and the
    /// queries each final check asked (a bridge's 1 or 2), SPEC 6.
    pub oracle_calls: u64,
    /// Grover iterates applied in these rounds.
    pub iterates: u64,
    /// Queries the final checks asked.
    pub check_queries: u64,
    /// Rounds whose measured entry passed its check.
    pub found: u64,
}

impl From<KindStats> for RoundKind {
    fn from(k: KindStats) -> Self {
        RoundKind {
            rounds: k.rounds,
            marked: k.marked,
            entries: k.entries,
            share: (k.entries > 0).then(|| k.marked as f64 / k.entries as f64),
            oracle_calls: k.calls,
            iterates: k.iterates,
            check_queries: k.check_queries,
            found: k.found,
        }
    }
}

impl PlanReport {
    /// Whether the plan completed.
    pub fn is_complete(&self) -> bool {
        self.status == Status::Complete
    }
}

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

/// The default start: the centre of a uniformly random cell of the largest component.
pub fn default_start<G: Grid + ?Sized>(lattice: &G, rng: &mut Rng) -> Result<Point, PlanningError> {
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; max_components(lattice.cells())];
    let comps = label_components(lattice, &mut labels, &mut sizes)?;
    let (id, _) = comps.largest().ok_or(PlanningError::NoFreeCell)?;
    let (cx, cy) = comps.random_cell(id, rng)?;
    Ok(Point::new(cx as f32 + 0.5, cy as f32 + 0.5))
}

/// End a plan before any oracle call with the start as the whole tree: `complete` (the start
/// is the goal; the path is the start, of length 0) or with an empty path.
fn end_at_start(report: &mut PlanReport, start: Point, goal: Point, status: Status) {
    let complete = status == Status::Complete;
    report.goal = Some(pt(goal));
    report.nodes = vec![pt(start)];
    report.parents = vec![0];
    report.path = Some(if complete { vec![pt(start)] } else { Vec::new() });
    report.path_length = complete.then_some(0.0);
    report.status = status;
}

fn pt(p: Point) -> [f32; 2] {
    [p.x, p.y]
}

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
            "--l1-near redraw: the draws ran out ({} in a row for one entry, or {} per entry for a database) nearer than D to the tree; D is too large for this map",
            qrrt_kernel::planner::candidate::REDRAW_BUDGET,
            qrrt_kernel::planner::candidate::DATABASE_DRAWS_PER_ENTRY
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

/// Run one plan on `lattice` with the run's generator.
pub fn run(lattice: &HostLattice, req: &PlanRequest, rng: &mut Rng) -> Result<PlanReport, PlanningError> {
    run_prepared(lattice, &MapPrep::new(lattice)?, req, rng)
}

/// What every plan on one map computes from the map alone: its 4-connected components (for
/// [`Status::GoalUnreachable`]) and the summed-area table of its blocked cells (for
/// [`FastLtiOracle`]). Jobs that plan many times on one map make it once ([`run_prepared`]).
#[derive(Debug, Clone)]
pub struct MapPrep {
    size: (u32, u32),
    labels: Vec<u32>,
    sums: Vec<u32>,
}

impl MapPrep {
    /// The components and the table of `lattice`.
    pub fn new<G: Grid + ?Sized>(lattice: &G) -> Result<Self, PlanningError> {
        let mut labels = vec![0u32; lattice.cells()];
        let mut sizes = vec![0u32; max_components(lattice.cells())];
        label_components(lattice, &mut labels, &mut sizes)?;
        let mut sums = vec![0u32; BlockedSums::len_for(lattice.width(), lattice.height())];
        BlockedSums::build(lattice, &mut sums)?;
        Ok(MapPrep { size: (lattice.width(), lattice.height()), labels, sums })
    }

    /// Whether `start` and `goal` lie in free cells of two different 4-connected components
    /// (then no curve joins them). Points off the map or in blocked cells are `false` here:
    /// the planners refuse them with their own messages.
    pub fn separated(&self, start: Point, goal: Point) -> bool {
        let label = |p: Point| -> Option<u32> {
            let (w, h) = self.size;
            let inside = p.x >= 0.0 && p.y >= 0.0 && p.x < w as f32 && p.y < h as f32;
            let i = (p.y as usize).checked_mul(w as usize)?.checked_add(p.x as usize)?;
            self.labels
                .get(i)
                .copied()
                .filter(|&l| inside && l != qrrt_kernel::grid::components::NO_COMPONENT)
        };
        matches!((label(start), label(goal)), (Some(a), Some(b)) if a != b)
    }
}

/// [`run`] with the map's [`MapPrep`] made beforehand (it must be `lattice`'s).
pub fn run_prepared(
    lattice: &HostLattice,
    prep: &MapPrep,
    req: &PlanRequest,
    rng: &mut Rng,
) -> Result<PlanReport, PlanningError> {
    if prep.size != (lattice.width(), lattice.height()) {
        return Err(PlanningError::OtherPrep);
    }
    for (flag, value) in [("--false-positive", req.false_positive), ("--false-negative", req.false_negative)]
    {
        if !(0.0..=1.0).contains(&value) {
            return Err(PlanningError::Rate { flag, value });
        }
    }
    let qubits = match &req.planner {
        Planner::Qrrt(q) => Some(q.qubits),
        Planner::Qfps(q) => Some(q.qubits),
        Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(q.qubits),
        _ => None,
    };
    if let Some(q) = qubits.filter(|&q| q > MAX_PLAN_QUBITS) {
        return Err(PlanningError::TooManyQubits(q));
    }
    let (w, h) = (lattice.width(), lattice.height());
    let start = match req.start {
        Some(s) => s,
        None => default_start(lattice, rng)?,
    };
    let concentration = req.concentration.unwrap_or(lattice.blocked_count() as f32 / lattice.cells() as f32);
    if !(0.0..=1.0).contains(&concentration) {
        return Err(PlanningError::Rate { flag: "--concentration", value: concentration });
    }
    let length = ((w as f64) * (h as f64)).sqrt() as f32;
    // Caller's Eq. pstar coefficients must give a probability here, or no k follows from them
    // (issue 27: all zeros gave p* = 0 and an unbounded iteration count).
    if let Planner::Qrrt(QrrtRequest { rule: QrrtRule::Fitted(Some(c)), .. }) = &req.planner {
        let p = theory::p_star(concentration, length, *c).unwrap_or(f32::NAN);
        if !(p > 0.0 && p <= 1.0) {
            return Err(PlanningError::Coefficients { p, concentration, length });
        }
    }
    let mut report = PlanReport {
        algorithm: req.planner.algo(),
        map: MapSize { width: w, height: h },
        seed: req.seed,
        nodes: Vec::new(),
        parents: Vec::new(),
        oracle_calls: 0,
        oracle_evaluations: 0,
        databases: 0,
        failed_final_checks: 0,
        status: Status::BudgetExhausted,
        path: None,
        path_length: None,
        simplified_path: None,
        simplified_path_length: None,
        simplify_oracle_calls: None,
        budget_overrun: 0,
        simplify_seconds: 0.0,
        goal_nodes: None,
        goal_parents: None,
        rounds: None,
        direct_attempts: None,
        goal_bias: None,
        range: None,
        rule: None,
        qubits,
        samples: 0,
        grover_iterations: 0,
        unmarked_admissions: 0,
        goal_attempts: 0,
        marked_total: 0,
        concentration,
        characteristic_length: length,
        l1_distance: None,
        goal: None,
        infeasible_edges: 0,
        reachable_share: None,
        calls_per_node: None,
    };
    // A goal outside the start's 4-connected component: no planner can reach it, so every
    // planner stops at once, before any oracle call (issue 27).
    let goal_point = match &req.planner {
        Planner::Qfps(q) => Some(q.goal.0),
        _ => req.tree().and_then(|t| t.goal.map(|(g, _)| g)),
    };
    if let Some(goal) = goal_point {
        if prep.separated(start, goal) {
            end_at_start(&mut report, start, goal, Status::GoalUnreachable);
            return Ok(report);
        }
    }
    // RRT and q-RRT with a one-node tree and a goal (issue 22: they failed with "the tree is
    // full"): the start is the whole result when it is the goal, else there is no room for it.
    if let (Some(goal), Planner::Rrt(tree) | Planner::Qrrt(QrrtRequest { tree, .. })) =
        (goal_point, &req.planner)
    {
        if tree.nodes == 1 && lattice.point_is_free(start) {
            if goal != start {
                return Err(PlanningError::NoRoomForGoal(goal));
            }
            end_at_start(&mut report, start, goal, Status::Complete);
            return Ok(report);
        }
    }
    let imperfect = req.false_positive > 0.0 || req.false_negative > 0.0;
    let stats = match &req.planner {
        Planner::Qfps(q) => {
            crate::limits::waypoints(q.waypoints, q.qubits)?;
            if req.system != LtiSystem::PAPER {
                return Err(PlanningError::QfpsSystem);
            }
            let goal = Goal { point: q.goal.0, radius: q.goal.1 };
            report.goal = Some(pt(goal.point));
            let mut exact = SegmentPaths::new(lattice);
            if imperfect {
                let mut noisy = ImperfectOracle::new(exact, req.false_positive, req.false_negative)?;
                find_path(&mut noisy, q, start, goal, req.budget, &mut report, rng)
            } else {
                find_path(&mut exact, q, start, goal, req.budget, &mut report, rng)
            }
            .map_err(|e| explain(e, lattice, start, Some(goal.point)))?
        }
        Planner::Qrrt(QrrtRequest { tree, .. })
        | Planner::Rrt(tree)
        | Planner::RrtConnect(tree)
        | Planner::RrtStar(tree)
        | Planner::QrrtGoal(QuantumGoalRequest { tree, .. })
        | Planner::QrrtConnect(QuantumGoalRequest { tree, .. })
        | Planner::QrrtStar(QuantumGoalRequest { tree, .. }) => {
            let l1_distance = match tree.l1 {
                L1Request::None => None,
                L1Request::Distance(d) => Some(d),
                L1Request::OracleBudget(nx) => Some(
                    theory::l1_distance(concentration, nx)
                        .map_err(|_| PlanningError::OracleBudget { budget: nx, concentration })?,
                ),
            };
            let goal_directed =
                req.planner.algo().is_classical_tree() || req.planner.algo().is_quantum_goal();
            if l1_distance.is_some() && goal_directed && req.planner.algo() != Algo::Rrt {
                return Err(PlanningError::L1Planner(req.planner.algo().name()));
            }
            report.l1_distance = l1_distance;
            if let Planner::Qrrt(q) = &req.planner {
                // Issue 39: a model rule's k can be huge (r near 1); refuse what cannot finish.
                if let Strategy::Fixed(rule) =
                    q.rule.strategy(Environment { concentration, length }, q.adaptive)
                {
                    crate::limits::plan_work(
                        &rule,
                        q.rule.name(),
                        q.qubits,
                        tree.nodes,
                        l1_distance,
                        &req.budget,
                    )?;
                }
            }
            let sampling = match (l1_distance, tree.l1_shape) {
                (None, _) => Sampling::Uniform,
                (Some(distance), L1Shape::Push) => Sampling::L1Sphere { distance },
                (Some(distance), L1Shape::Redraw) => Sampling::L1SphereRedraw { distance },
                (Some(distance), L1Shape::Ball) => Sampling::L1Ball { distance },
            };
            let goal = tree.goal.map(|(point, radius)| Goal { point, radius });
            report.goal = goal.map(|g| pt(g.point));
            let steering = steering_for(&req.planner, tree, w, h);
            if goal_directed {
                report.goal_bias =
                    goal.map(|_| steering.goal_bias).filter(|_| !req.planner.algo().is_bidirectional());
                report.range = Some(steering.range).filter(|r| r.is_finite());
            }
            let env = Environment { concentration, length };
            // The fast-path oracle: LtiOracle's answers, most walks skipped (issue 25).
            let closed = ClosedLoop::new(&req.system)?;
            let sums = BlockedSums::from_table(w, h, &prep.sums)?;
            let perfect = FastLtiOracle::with_sums(lattice, closed, sums)?;
            // Refused before any work: the simplifier compares curve lengths.
            if req.simplify && perfect.closed_loop().method() != qrrt_kernel::oracle::Method::Exact {
                return Err(explain(
                    PlanError::Config(ConfigError::Oracle(
                        qrrt_kernel::oracle::OracleError::LengthUnsupported,
                    )),
                    lattice,
                    start,
                    goal.map(|g| g.point),
                ));
            }
            let needs_goal = req.planner.algo() != Algo::Rrt && goal_directed;
            if needs_goal && goal.is_none() {
                return Err(PlanningError::GoalNeeded(req.planner.algo().name()));
            }
            let setup = TreeSetup { tree, start, sampling, goal, env, steering };
            let grow = |oracle: &mut dyn Reachability<Grid = HostLattice>,
                        report: &mut PlanReport,
                        rng: &mut Rng| { plan_tree(oracle, req, &setup, report, rng) };
            if imperfect {
                let mut noisy = ImperfectOracle::new(perfect, req.false_positive, req.false_negative)?;
                grow(&mut noisy, &mut report, rng)
            } else {
                let mut perfect = perfect;
                grow(&mut perfect, &mut report, rng)
            }
            .map_err(|e| explain(e, lattice, start, goal.map(|g| g.point)))?
        }
    };
    report.oracle_calls = stats.oracle_calls;
    let planning_calls = stats.oracle_calls - report.simplify_oracle_calls.unwrap_or(0);
    report.budget_overrun = planning_calls.saturating_sub(req.budget.oracle_calls);
    report.oracle_evaluations = stats.oracle_evaluations;
    report.databases = stats.databases;
    report.failed_final_checks = stats.failed_final_checks;
    report.samples = stats.samples;
    report.grover_iterations = stats.grover_iterations;
    report.unmarked_admissions = stats.unmarked_admissions;
    report.goal_attempts = stats.goal_attempts;
    report.marked_total = stats.marked_total;
    report.status = stats.status;
    if report.goal.is_some() {
        // SPEC 6: with a goal, `path` is always there, empty when the goal was not reached.
        let path = report.path.get_or_insert_with(Vec::new);
        if report.algorithm == Algo::Qfps && !path.is_empty() {
            // q-FPS's legs are straight segments.
            let leg = |w: &[[f32; 2]]| f64::from(w[0][0] - w[1][0]).hypot(f64::from(w[0][1] - w[1][1]));
            report.path_length = Some(path.windows(2).map(leg).sum());
        }
    }
    report.infeasible_edges = infeasible_edges(lattice, req, &report)?;
    let entries = stats.databases * qubits.map_or(0, |q| 1u64 << q);
    report.reachable_share = (entries > 0).then(|| stats.marked_total as f64 / entries as f64);
    let admitted = report.nodes.len().saturating_sub(1);
    report.calls_per_node = (admitted > 0).then(|| stats.oracle_calls as f64 / admitted as f64);
    Ok(report)
}

/// Count the report's edges that the exact oracle rejects (or cannot decide): LTI curves for
/// the tree planners, straight legs for q-FPS.
fn infeasible_edges(
    lattice: &HostLattice,
    req: &PlanRequest,
    report: &PlanReport,
) -> Result<u64, PlanningError> {
    let p = |v: [f32; 2]| Point::new(v[0], v[1]);
    let mut exact = LtiOracle::new(lattice, &req.system)?;
    let mut bad = 0;
    // (from, to) of every edge in the direction the robot drives it (SPEC 6).
    let mut legs: Vec<([f32; 2], [f32; 2])> = Vec::new();
    for (&node, &parent) in report.nodes.iter().zip(&report.parents).skip(1) {
        legs.push((
            *report.nodes.get(usize::from(parent)).ok_or(PlanningError::ParentOutside("tree"))?,
            node,
        ));
    }
    if let (Some(nodes), Some(parents)) = (&report.goal_nodes, &report.goal_parents) {
        for (&node, &parent) in nodes.iter().zip(parents).skip(1) {
            legs.push((
                node,
                *nodes.get(usize::from(parent)).ok_or(PlanningError::ParentOutside("goal tree"))?,
            ));
        }
    }
    // The raw path is made of tree edges; the simplified one has legs of its own.
    if let Some(path) = &report.simplified_path {
        legs.extend(path.windows(2).map(|w| (w[0], w[1])));
    }
    for (from, to) in legs {
        let ok = if report.algorithm == Algo::Qfps {
            qrrt_kernel::oracle::paths::polyline_free(lattice, p(from), &[], p(to))
        } else {
            exact.query(p(from), p(to))
        };
        bad += u64::from(!ok.unwrap_or(false));
    }
    Ok(bad)
}

/// Run q-FPS with `paths` and fill the report's path.
fn find_path<P: PathOracle<Grid = HostLattice> + ?Sized>(
    paths: &mut P,
    q: &QfpsRequest,
    start: Point,
    goal: Goal,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    let n = 1usize << q.qubits;
    let cfg = QfpsConfig {
        waypoints: q.waypoints,
        deviation: q.deviation,
        count: q.count,
        final_check: q.final_check,
        budget,
    };
    let mut amps = vec![Amp::new(0.0, 0.0); n];
    let mut waypoints = vec![Point::default(); n * q.waypoints];
    let mut mask = vec![0u32; words_for(n)];
    let mut out = vec![Point::default(); q.waypoints + 2];
    let ws = QfpsWorkspace::new(&mut amps, &mut waypoints, &mut mask)?;
    let (stats, len) = qfps::plan(paths, start, &goal, &cfg, ws, &mut out, rng)?;
    if len > 0 {
        report.nodes = out[..len].iter().map(|&p| pt(p)).collect();
        report.parents = (0..len as u16).map(|i| i.saturating_sub(1)).collect();
        report.path = Some(report.nodes.clone());
    } else {
        report.nodes = vec![pt(start)];
        report.parents = vec![0];
    }
    Ok(stats)
}

/// Grow a q-RRT or RRT tree with `oracle` and fill the report's tree, path and rule.
#[allow(clippy::too_many_arguments)]
fn grow_tree(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    planner: &Planner,
    tree_req: &TreeRequest,
    start: Point,
    sampling: Sampling,
    goal: Option<Goal>,
    env: Environment,
    steering: Steering,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
    keep_going: &mut dyn FnMut(&PlanStats) -> bool,
) -> Result<PlanStats, PlanError> {
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    let mut buffers = crate::trees::TreeBuffers::new(tree_req.nodes, width, height);
    let mut tree = buffers.tree(start)?;
    let stats = match planner {
        Planner::Qrrt(q) => {
            let cfg = QrrtConfig {
                nodes: tree_req.nodes,
                strategy: q.rule.strategy(env, q.adaptive),
                metric: tree_req.metric,
                sampling,
                final_check: q.final_check,
                goal,
                budget,
            };
            let n = 1usize << q.qubits;
            let mut amps = vec![Amp::new(0.0, 0.0); n];
            let mut entries = vec![Entry::default(); n];
            let mut mask = vec![0u32; words_for(n)];
            // The adaptive strategy's posterior (about 4.5 KiB), on the heap.
            let mut posterior = Box::new(Posterior::EMPTY);
            let ws = QrrtWorkspace::new(&mut amps, &mut entries, &mut mask)?.with_posterior(&mut posterior);
            report.rule = Some(q.rule.name());
            kq::plan(oracle, &cfg, ws, &mut tree, rng)?
        }
        _ => {
            let cfg = RrtConfig {
                nodes: tree_req.nodes,
                metric: tree_req.metric,
                sampling,
                steering,
                goal,
                budget,
            };
            rrt::plan_until(oracle, &cfg, &mut tree, rng, keep_going)?
        }
    };
    tree_into(report, &tree, stats.goal_node)?;
    Ok(stats)
}

/// Fill the report's tree and, when the goal joined as `goal_node`, its path.
fn tree_into<T: TreeStore + ?Sized>(
    report: &mut PlanReport,
    tree: &T,
    goal_node: Option<u16>,
) -> Result<(), PlanError> {
    report.nodes = tree.nodes().iter().map(|&p| pt(p)).collect();
    report.parents = tree.parents().to_vec();
    if let Some(g) = goal_node {
        let mut path = vec![Point::default(); tree.len()];
        let len = tree.path(g, &mut path)?;
        report.path = Some(path[..len].iter().map(|&p| pt(p)).collect());
    }
    Ok(())
}

/// Fill the report's start tree, goal tree and, when they met, the joined path.
fn trees_into<A: TreeStore + ?Sized, B: TreeStore + ?Sized>(
    report: &mut PlanReport,
    ts: &A,
    tg: &B,
    joint: Option<connect::Connection>,
) -> Result<(), PlanError> {
    report.nodes = ts.nodes().iter().map(|&p| pt(p)).collect();
    report.parents = ts.parents().to_vec();
    report.goal_nodes = Some(tg.nodes().iter().map(|&p| pt(p)).collect());
    report.goal_parents = Some(tg.parents().to_vec());
    if let Some(j) = joint {
        let mut path = vec![Point::default(); ts.len() + tg.len()];
        let len = connect::join_path(ts, tg, j, &mut path)?;
        report.path = Some(path[..len].iter().map(|&p| pt(p)).collect());
    }
    Ok(())
}

/// The tree planners' common settings, resolved from the request.
struct TreeSetup<'a> {
    tree: &'a TreeRequest,
    start: Point,
    sampling: Sampling,
    goal: Option<Goal>,
    env: Environment,
    steering: Steering,
}

/// Goal bias and range of a tree planner: the request's, or OMPL's defaults with a goal
/// (RRT-Connect: no bias), none without one (the paper's RRT). q-RRT takes neither.
pub fn steering_for(planner: &Planner, tree: &TreeRequest, width: u32, height: u32) -> Steering {
    let ompl = Steering::ompl(width, height);
    let default = match planner {
        Planner::RrtConnect(_) => Steering { goal_bias: 0.0, ..ompl },
        Planner::RrtStar(_) | Planner::QrrtGoal(_) | Planner::QrrtStar(_) => ompl,
        Planner::QrrtConnect(_) => Steering { goal_bias: 0.0, ..ompl },
        Planner::Rrt(t) if t.goal.is_some() => ompl,
        _ => Steering::NONE,
    };
    Steering {
        goal_bias: tree.goal_bias.unwrap_or(default.goal_bias),
        range: tree.range.unwrap_or(default.range),
    }
}

/// Plan with one of the tree planners, then (with `req.simplify`) simplify its path.
fn plan_tree(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    req: &PlanRequest,
    s: &TreeSetup<'_>,
    report: &mut PlanReport,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    let deadline = req.time_limit.map(|d| std::time::Instant::now() + d);
    let mut keep_going = |_: &PlanStats| deadline.is_none_or(|d| std::time::Instant::now() < d);
    // The goal planners' goal was checked with the request (PlanningError::GoalNeeded).
    let mut stats = match (&req.planner, s.goal) {
        (Planner::RrtConnect(_), Some(g)) => {
            connect_trees(oracle, s, g, req.budget, report, rng, &mut keep_going)?
        }
        (Planner::RrtStar(_), Some(g)) => {
            grow_star(oracle, s, g, None, req.budget, report, rng, &mut keep_going)?
        }
        (Planner::QrrtStar(q), Some(g)) => {
            grow_star(oracle, s, g, Some(q), req.budget, report, rng, &mut keep_going)?
        }
        (Planner::QrrtGoal(q), Some(g)) => {
            quantum_goal_tree(oracle, q, s, g, req.budget, report, rng, &mut keep_going)?
        }
        (Planner::QrrtConnect(q), Some(g)) => {
            quantum_connect_trees(oracle, q, s, g, req.budget, report, rng, &mut keep_going)?
        }
        (planner, _) => grow_tree(
            oracle,
            planner,
            s.tree,
            s.start,
            s.sampling,
            s.goal,
            s.env,
            s.steering,
            req.budget,
            report,
            rng,
            &mut keep_going,
        )?,
    };
    let length = |oracle: &dyn Reachability<Grid = HostLattice>, path: &[[f32; 2]]| -> Option<f64> {
        path.windows(2)
            .map(|w| {
                oracle
                    .curve_length(Point::new(w[0][0], w[0][1]), Point::new(w[1][0], w[1][1]))
                    .ok()
                    .map(f64::from)
            })
            .sum()
    };
    report.path_length = report.path.as_deref().and_then(|p| length(oracle, p));
    if req.simplify {
        if let Some(path) = report.path.clone().filter(|p| p.len() > 2) {
            let mut buf: Vec<Point> = path.iter().map(|v| Point::new(v[0], v[1])).collect();
            let len = buf.len();
            buf.resize(SIMPLIFY_ROOM.max(len * 2 + 4), Point::default());
            let started = std::time::Instant::now();
            let (n, st) = simplify::simplify(oracle, &mut buf, len, req.simplify_budget, rng)?;
            report.simplify_seconds = started.elapsed().as_secs_f64();
            stats.oracle_calls += st.oracle_calls;
            report.simplify_oracle_calls = Some(st.oracle_calls);
            let out: Vec<[f32; 2]> = buf[..n].iter().map(|&p| pt(p)).collect();
            report.simplified_path_length = length(oracle, &out);
            report.simplified_path = Some(out);
        } else if let Some(path) = &report.path {
            report.simplify_oracle_calls = Some(0);
            report.simplified_path_length = report.path_length;
            report.simplified_path = Some(path.clone());
        }
    }
    Ok(stats)
}

/// RRT-Connect: a start tree and a goal tree in host buffers; the report gets both trees and
/// the joined path.
fn connect_trees(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    s: &TreeSetup<'_>,
    goal: Goal,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
    keep_going: &mut dyn FnMut(&PlanStats) -> bool,
) -> Result<PlanStats, PlanError> {
    let (tree_req, start, steering) = (s.tree, s.start, s.steering);
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    let mut a = crate::trees::TreeBuffers::new(tree_req.nodes, width, height);
    let mut b = crate::trees::TreeBuffers::new(tree_req.nodes, width, height);
    let mut ts = a.tree(start)?;
    let mut tg = b.tree(goal.point)?;
    let cfg = ConnectConfig { nodes: tree_req.nodes, metric: tree_req.metric, range: steering.range, budget };
    let (stats, joint) = connect::plan(oracle, &cfg, &mut ts, &mut tg, rng, keep_going)?;
    trees_into(report, &ts, &tg, joint)?;
    Ok(stats)
}

/// The lent buffers of a goal-directed quantum planner with a `2^qubits` database.
struct GoalBuffers {
    amps: Vec<Amp>,
    entries: Vec<BridgeEntry>,
    mask: Vec<u32>,
    posteriors: Box<Posteriors>,
}

impl GoalBuffers {
    fn new(qubits: u32) -> Self {
        let n = 1usize << qubits;
        GoalBuffers {
            amps: vec![Amp::new(0.0, 0.0); n],
            entries: vec![BridgeEntry::default(); n],
            mask: vec![0u32; words_for(n)],
            posteriors: Box::new(Posteriors::EMPTY),
        }
    }

    fn workspace(&mut self) -> Result<GoalWorkspace<'_>, PlanError> {
        Ok(GoalWorkspace::new(&mut self.amps, &mut self.entries, &mut self.mask, &mut self.posteriors)?)
    }
}

/// Goal-biased q-RRT in host buffers.
#[allow(clippy::too_many_arguments)]
fn quantum_goal_tree(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    q: &QuantumGoalRequest,
    s: &TreeSetup<'_>,
    goal: Goal,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
    keep_going: &mut dyn FnMut(&PlanStats) -> bool,
) -> Result<PlanStats, PlanError> {
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    let mut buffers = crate::trees::TreeBuffers::new(s.tree.nodes, width, height);
    let mut tree = buffers.tree(s.start)?;
    let cfg = QgoalConfig {
        nodes: s.tree.nodes,
        metric: s.tree.metric,
        steering: s.steering,
        design: q.design,
        search: q.search(),
        goal,
        budget,
    };
    let mut bufs = GoalBuffers::new(q.qubits);
    let (stats, kind) = qgoal::plan(oracle, &cfg, bufs.workspace()?, &mut tree, rng, keep_going)?;
    report.rule = Some(q.rule_name());
    report.rounds = Some(BTreeMap::from([("grow_start", RoundKind::from(kind))]));
    tree_into(report, &tree, stats.goal_node)?;
    Ok(stats)
}

/// q-RRT-Connect: both trees in host buffers; the report gets both trees, the joined path and
/// the rounds by kind.
#[allow(clippy::too_many_arguments)]
fn quantum_connect_trees(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    q: &QuantumGoalRequest,
    s: &TreeSetup<'_>,
    goal: Goal,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
    keep_going: &mut dyn FnMut(&PlanStats) -> bool,
) -> Result<PlanStats, PlanError> {
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    let mut a = crate::trees::TreeBuffers::new(s.tree.nodes, width, height);
    let mut b = crate::trees::TreeBuffers::new(s.tree.nodes, width, height);
    let mut ts = a.tree(s.start)?;
    let mut tg = b.tree(goal.point)?;
    let cfg = QconnectConfig {
        nodes: s.tree.nodes,
        metric: s.tree.metric,
        range: s.steering.range,
        search: q.search(),
        interleave: q.interleave,
        direct: q.direct,
        budget,
    };
    let mut bufs = GoalBuffers::new(q.qubits);
    let (stats, kinds, joint) =
        qconnect::plan(oracle, &cfg, bufs.workspace()?, &mut ts, &mut tg, rng, keep_going)?;
    report.rule = Some(q.rule_name());
    report.rounds = Some(BTreeMap::from([
        ("grow_start", RoundKind::from(kinds.grow_start)),
        ("grow_goal", RoundKind::from(kinds.grow_goal)),
        ("bridge", RoundKind::from(kinds.bridge)),
    ]));
    report.direct_attempts = q.direct.then_some(kinds.direct.attempts);
    trees_into(report, &ts, &tg, joint)?;
    Ok(stats)
}

/// RRT* (or, with `quantum`, q-RRT*): the tree in host buffers, reordered breadth-first for
/// SPEC 5 (`parents[i] < i`).
#[allow(clippy::too_many_arguments)]
fn grow_star(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    s: &TreeSetup<'_>,
    goal: Goal,
    quantum: Option<&QuantumGoalRequest>,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
    keep_going: &mut dyn FnMut(&PlanStats) -> bool,
) -> Result<PlanStats, PlanError> {
    let (tree_req, start, steering) = (s.tree, s.start, s.steering);
    let m = tree_req.nodes.clamp(1, usize::from(u16::MAX));
    let (mut nodes, mut parents) = (vec![Point::default(); m], vec![0u16; m]);
    let (mut cost, mut inc) = (vec![0f32; m], vec![0f32; m]);
    let (mut fc, mut ns) = (vec![0u16; m], vec![0u16; m]);
    let bufs = StarBuffers {
        nodes: &mut nodes,
        parents: &mut parents,
        cost: &mut cost,
        inc: &mut inc,
        first_child: &mut fc,
        next_sibling: &mut ns,
    };
    let mut tree = StarTree::new(start, bufs)?;
    let cfg =
        StarConfig { nodes: tree_req.nodes, steering, rewire_factor: star::REWIRE_FACTOR, goal, budget };
    let mut stats = match quantum {
        None => star::plan(oracle, &cfg, &mut tree, rng, keep_going)?,
        Some(q) => {
            let (w, h) = (oracle.grid().width(), oracle.grid().height());
            let side = BucketIndex::side_for(w, h, m);
            let (mut heads, mut next) = (vec![0u32; BucketIndex::buckets_for(w, h, side)], vec![0u32; m]);
            let mut index = BucketIndex::new(w, h, side, &mut heads, &mut next)?;
            let qcfg = QstarConfig { star: cfg, search: q.search(), design: q.design };
            let mut bufs = GoalBuffers::new(q.qubits);
            let (stats, kind) =
                qstar::plan(oracle, &qcfg, bufs.workspace()?, &mut tree, Some(&mut index), rng, keep_going)?;
            report.rule = Some(q.rule_name());
            report.rounds = Some(BTreeMap::from([("grow_start", RoundKind::from(kind))]));
            stats
        }
    };
    // Breadth-first order from the root: each parent before its children.
    let (tn, tp) = (tree.nodes(), tree.parents());
    let mut children: Vec<Vec<u16>> = vec![Vec::new(); tn.len()];
    for (i, &p) in tp.iter().enumerate().skip(1) {
        children[usize::from(p)].push(i as u16);
    }
    let mut order = vec![0u16];
    let mut new_index = vec![0u16; tn.len()];
    let mut k = 0;
    while k < order.len() {
        let i = order[k];
        new_index[usize::from(i)] = k as u16;
        order.extend_from_slice(&children[usize::from(i)]);
        k += 1;
    }
    report.nodes = order.iter().map(|&i| pt(tn[usize::from(i)])).collect();
    report.parents = order.iter().map(|&i| new_index[usize::from(tp[usize::from(i)])]).collect();
    if let Some(g) = stats.goal_node {
        let mut path = vec![Point::default(); tree.len()];
        let len = tree.path(g, &mut path)?;
        report.path = Some(path[..len].iter().map(|&p| pt(p)).collect());
        stats.goal_node = Some(new_index[usize::from(g)]);
    }
    Ok(stats)
}

/// Make the lattice of a `--random` run with the run's generator.
pub fn random_lattice(
    size: u32,
    r: f32,
    generator: qrrt_kernel::grid::generate::Generator,
    rng: &mut Rng,
) -> Result<HostLattice, PlanningError> {
    if !(0.0..=1.0).contains(&r) {
        return Err(PlanningError::Rate { flag: "--concentration", value: r });
    }
    let mut lattice = maps::lattice(size.max(1), size.max(1))?;
    qrrt_kernel::grid::generate::random_lattice(&mut lattice, size, size, r, generator, rng)
        .map_err(|source| PlanningError::Lattice { size, source })?;
    Ok(lattice)
}

/// Shortcut used by tests and benchmarks: load the lattice, plan, report.
pub fn plan_on_map(path: &std::path::Path, req: &PlanRequest) -> Result<PlanReport, PlanningError> {
    let lattice = maps::load(path)?;
    let mut rng = Rng::seed_from_u64(req.seed);
    run(&lattice, req, &mut rng)
}
