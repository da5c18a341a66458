//! Host driver for the planners: one `qrrt plan` run from a request to a SPEC 5 report.

mod check;
mod error;
mod fps;
mod quantum_goal;
pub mod registry;
mod report;
mod request;
pub mod spaces;
mod stars;
mod stop;
mod trees;

use check::infeasible_edges;
pub use error::*;
use fps::find_path;
use quantum_goal::{quantum_connect_trees, quantum_goal_tree, GoalBuffers};
pub use report::*;
pub use request::*;
use stars::grow_star;
pub use stop::StopFlag;
pub use trees::steering_for;
use trees::{plan_tree, tree_into, trees_into, TreeSetup};

use crate::io::maps::{self, HostLattice};
use qrrt_kernel::grid::components::{label_components, max_components};
use qrrt_kernel::grid::sums::BlockedSums;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::oracle::{
    ClosedLoop, FastLtiOracle, ImperfectOracle, LtiSystem, Reachability, SegmentPaths,
};
use qrrt_kernel::planner::rules::{Environment, Strategy};
use qrrt_kernel::planner::{ConfigError, Goal, PlanError, Sampling, Status};
use qrrt_kernel::theory;
use qrrt_kernel::{Point, Rng};

/// Tree capacity of the host build (`--nodes` may not exceed it).
pub const TREE_CAPACITY: usize = crate::trees::MAX_NODES;
/// Oracle calls the simplification of one path may spend by default.
pub const DEFAULT_SIMPLIFY_BUDGET: u64 = 10_000;
/// Points a path may grow to while it is simplified (shortcuts add points on their lines).
pub const SIMPLIFY_ROOM: usize = 4096;
/// Workers of the parallel planners when none are asked for: the authors' code uses 8.
pub const DEFAULT_WORKERS: usize = 8;
/// Largest database of the host build.
pub const MAX_PLAN_QUBITS: u32 = 20;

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
        Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } => Some(q.qubits),
        Planner::Qfps(q) => Some(q.qubits),
        Planner::QrrtGoal(q) | Planner::QrrtConnect(q) | Planner::QrrtStar(q) => Some(q.qubits),
        Planner::PqrrtConnect { quantum, .. } => Some(quantum.qubits),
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
    // (all zeros gave p* = 0 and an unbounded iteration count).
    if let Planner::Qrrt(QrrtRequest { rule: QrrtRule::Fitted(Some(c)), .. })
    | Planner::Pqrrt { qrrt: QrrtRequest { rule: QrrtRule::Fitted(Some(c)), .. }, .. } = &req.planner
    {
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
        workers: req.planner.workers(),
        parallel_depth: None,
        duplicate_picks: None,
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
    // planner stops at once, before any oracle call.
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
    // RRT and q-RRT with a one-node tree and a goal (they failed with "the tree is
    // full"): the start is the whole result when it is the goal, else there is no room for it.
    if let (
        Some(goal),
        Planner::Rrt(tree)
        | Planner::Qrrt(QrrtRequest { tree, .. })
        | Planner::ParallelRrt { tree, .. }
        | Planner::Pqrrt { qrrt: QrrtRequest { tree, .. }, .. },
    ) = (goal_point, &req.planner)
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
        | Planner::Pqrrt { qrrt: QrrtRequest { tree, .. }, .. }
        | Planner::Rrt(tree)
        | Planner::ParallelRrt { tree, .. }
        | Planner::RrtConnect(tree)
        | Planner::RrtStar(tree)
        | Planner::QrrtGoal(QuantumGoalRequest { tree, .. })
        | Planner::QrrtConnect(QuantumGoalRequest { tree, .. })
        | Planner::QrrtStar(QuantumGoalRequest { tree, .. })
        | Planner::PqrrtConnect { quantum: QuantumGoalRequest { tree, .. }, .. }
        | Planner::ParallelRrtConnect { tree, .. } => {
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
            if l1_distance.is_some()
                && goal_directed
                && !matches!(req.planner.algo(), Algo::Rrt | Algo::ParallelRrt)
            {
                return Err(PlanningError::L1Planner(req.planner.algo().name()));
            }
            report.l1_distance = l1_distance;
            if let Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } = &req.planner {
                // A model rule's k can be huge (r near 1); refuse what cannot finish.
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
            // The fast-path oracle: LtiOracle's answers, most walks skipped.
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
            let needs_goal = !matches!(req.planner.algo(), Algo::Rrt | Algo::ParallelRrt) && goal_directed;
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
