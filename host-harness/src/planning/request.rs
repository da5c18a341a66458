//! What a plan asks for: the planner and its settings (one variant each), the tree, the
//! budgets, the oracle.

use super::*;

use qrrt_kernel::oracle::LtiSystem;
use qrrt_kernel::planner::adaptive::AdaptiveConfig;
use qrrt_kernel::planner::qconnect::Interleave;
use qrrt_kernel::planner::qfps::{PathCount, QfpsConfig};
use qrrt_kernel::planner::qgoal::GoalBiasDesign;
use qrrt_kernel::planner::qround::Search;
use qrrt_kernel::planner::rules::{Environment, IterationRule, Strategy};
use qrrt_kernel::planner::{Budget, Metric};
use qrrt_kernel::theory::PStarCoefficients;
use qrrt_kernel::Point;
use serde::{Deserialize, Serialize};

/// The planner to run: one variant per entry of [`super::registry::PLANNERS`], which holds
/// its name, its one line and what it takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algo {
    /// `qrrt`.
    Qrrt,
    /// `rrt`.
    Rrt,
    /// `qfps`.
    Qfps,
    /// `rrt-connect`.
    RrtConnect,
    /// `rrt-star`.
    RrtStar,
    /// `qrrt-goal`.
    QrrtGoal,
    /// `qrrt-connect`.
    QrrtConnect,
    /// `qrrt-star`.
    QrrtStar,
    /// `pqrrt`.
    Pqrrt,
    /// `parallel-rrt`.
    ParallelRrt,
    /// `pqrrt-connect`.
    PqrrtConnect,
    /// `parallel-rrt-connect`.
    ParallelRrtConnect,
}

impl Algo {
    /// SPEC 5 name (the registry's).
    pub fn name(self) -> &'static str {
        super::registry::entry(self).name
    }

    /// Whether it runs parallel workers (`--workers`; its report has `parallel_depth`).
    pub fn is_parallel(self) -> bool {
        super::registry::entry(self).workers
    }

    /// Whether it is one of the goal-directed quantum planners.
    pub fn is_quantum_goal(self) -> bool {
        matches!(self, Algo::QrrtGoal | Algo::QrrtConnect | Algo::QrrtStar | Algo::PqrrtConnect)
    }

    /// Whether it is anytime (RRT*, q-RRT*): it spends its budget improving the path.
    pub fn is_anytime(self) -> bool {
        matches!(self, Algo::RrtStar | Algo::QrrtStar)
    }

    /// Whether it plans with two trees (its report has `goal_nodes`).
    pub fn is_bidirectional(self) -> bool {
        matches!(self, Algo::RrtConnect | Algo::QrrtConnect | Algo::PqrrtConnect | Algo::ParallelRrtConnect)
    }

    /// Whether it grows trees toward a goal with goal bias and range (SPEC 6).
    pub fn is_classical_tree(self) -> bool {
        matches!(
            self,
            Algo::Rrt | Algo::ParallelRrt | Algo::RrtConnect | Algo::ParallelRrtConnect | Algo::RrtStar
        )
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

    /// The goal-directed and space planners' search for the rules that need no model of the
    /// map (adaptive, exact, counting, bbht); `None` for the `p*` and L1 rules.
    pub fn search(self, adaptive: AdaptiveConfig) -> Option<Search> {
        Some(match self {
            QrrtRule::Adaptive => Search::Adaptive(adaptive),
            QrrtRule::Exact => Search::Exact,
            QrrtRule::Counting { bits } => Search::Counting { bits },
            QrrtRule::Bbht => Search::Bbht,
            _ => return None,
        })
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
    /// How each round picks `k`: the prior-free posterior (the default), the true `m` (a
    /// bound), quantum counting or BBHT (SPEC 3's rules that need no model of the map).
    pub search: Search,
    /// Where goal-biased q-RRT's bias acts.
    pub design: GoalBiasDesign,
    /// When q-RRT-Connect's bridge rounds run.
    pub interleave: Interleave,
    /// q-RRT-Connect's direct classical connection attempts (`--no-direct` turns
    /// them off).
    pub direct: bool,
    /// q-RRT*'s amplified choose-parent and rewiring (`--amplified-insert`).
    pub amplified: bool,
}

impl QuantumGoalRequest {
    /// The defaults (`n = 9`, the posterior, the default design and interleaving) for `tree`.
    pub fn new(tree: TreeRequest) -> Self {
        QuantumGoalRequest {
            tree,
            qubits: 9,
            search: Search::default(),
            design: GoalBiasDesign::default(),
            interleave: Interleave::default(),
            direct: true,
            amplified: false,
        }
    }

    /// The rule's name in reports: `adaptive`, `exact`, `counting` or `bbht`.
    pub fn rule_name(&self) -> &'static str {
        self.search.name()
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
        self.search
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
    /// Pq-RRT: q-RRT's settings and the workers.
    Pqrrt {
        /// The database, rule and tree.
        qrrt: QrrtRequest,
        /// Workers `P`.
        workers: usize,
    },
    /// Parallel RRT: RRT's settings and the workers.
    ParallelRrt {
        /// The tree.
        tree: TreeRequest,
        /// Workers `P`.
        workers: usize,
    },
    /// Pq-RRT-Connect: q-RRT-Connect's settings and the workers.
    PqrrtConnect {
        /// The databases, search and trees.
        quantum: QuantumGoalRequest,
        /// Workers `P`.
        workers: usize,
    },
    /// Parallel RRT-Connect: RRT-Connect's settings and the workers.
    ParallelRrtConnect {
        /// The trees.
        tree: TreeRequest,
        /// Workers `P`.
        workers: usize,
    },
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
            Planner::Pqrrt { .. } => Algo::Pqrrt,
            Planner::ParallelRrt { .. } => Algo::ParallelRrt,
            Planner::PqrrtConnect { .. } => Algo::PqrrtConnect,
            Planner::ParallelRrtConnect { .. } => Algo::ParallelRrtConnect,
        }
    }

    /// The workers of a parallel planner.
    pub fn workers(&self) -> Option<usize> {
        match self {
            Planner::Pqrrt { workers, .. }
            | Planner::ParallelRrt { workers, .. }
            | Planner::PqrrtConnect { workers, .. }
            | Planner::ParallelRrtConnect { workers, .. } => Some(*workers),
            _ => None,
        }
    }

    /// This planner run by `workers` parallel workers: q-RRT becomes Pq-RRT and RRT parallel
    /// RRT, with the same settings; `None` for the planners that have no parallel form.
    pub fn parallel(self, workers: usize) -> Option<Planner> {
        match self {
            Planner::Qrrt(qrrt) | Planner::Pqrrt { qrrt, .. } => Some(Planner::Pqrrt { qrrt, workers }),
            Planner::Rrt(tree) | Planner::ParallelRrt { tree, .. } => {
                Some(Planner::ParallelRrt { tree, workers })
            }
            Planner::QrrtConnect(quantum) | Planner::PqrrtConnect { quantum, .. } => {
                Some(Planner::PqrrtConnect { quantum, workers })
            }
            Planner::RrtConnect(tree) | Planner::ParallelRrtConnect { tree, .. } => {
                Some(Planner::ParallelRrtConnect { tree, workers })
            }
            _ => None,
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
    /// Raised by another thread to end the planning early, as a time limit ends it (the
    /// Python package's Ctrl-C); `None`: nothing can.
    pub stop: Option<StopFlag>,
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
            stop: None,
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
            Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } => Some(&q.tree),
            Planner::Rrt(t) | Planner::RrtConnect(t) | Planner::RrtStar(t) => Some(t),
            Planner::ParallelRrt { tree, .. } | Planner::ParallelRrtConnect { tree, .. } => Some(tree),
            Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(&q.tree),
            Planner::PqrrtConnect { quantum, .. } => Some(&quantum.tree),
            Planner::Qfps(_) => None,
        }
    }

    /// The tree settings, mutably (see [`PlanRequest::tree`]).
    pub fn tree_mut(&mut self) -> Option<&mut TreeRequest> {
        match &mut self.planner {
            Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } => Some(&mut q.tree),
            Planner::Rrt(t) | Planner::RrtConnect(t) | Planner::RrtStar(t) => Some(t),
            Planner::ParallelRrt { tree, .. } | Planner::ParallelRrtConnect { tree, .. } => Some(tree),
            Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(&mut q.tree),
            Planner::PqrrtConnect { quantum, .. } => Some(&mut quantum.tree),
            Planner::Qfps(_) => None,
        }
    }

    /// The q-RRT settings of a q-RRT request.
    pub fn qrrt_mut(&mut self) -> Option<&mut QrrtRequest> {
        match &mut self.planner {
            Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } => Some(q),
            _ => None,
        }
    }

    /// This request run by `workers` parallel workers ([`Planner::parallel`]: q-RRT as
    /// Pq-RRT, RRT as parallel RRT, ...); as it is for a planner without a parallel form, or
    /// with `None`.
    pub fn with_workers(mut self, workers: Option<usize>) -> Self {
        if let Some(p) = workers.and_then(|w| self.planner.clone().parallel(w)) {
            self.planner = p;
        }
        self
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
