//! The tree planners' runner: RRT and q-RRT (one tree), RRT-Connect (two), and the wiring
//! they share (host buffers, steering, trees into the report).

use super::*;

use crate::io::maps::HostLattice;
use qrrt_kernel::oracle::Reachability;
use qrrt_kernel::planner::adaptive::Posterior;
use qrrt_kernel::planner::connect::{self, ConnectConfig};
use qrrt_kernel::planner::parallel::{self, ParallelRrtConfig};
use qrrt_kernel::planner::pqrrt::{self, ParallelStats, PqrrtConfig};
use qrrt_kernel::planner::qrrt::{self as kq, Entry, QrrtConfig, QrrtWorkspace};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::rules::Environment;
use qrrt_kernel::planner::simplify;
use qrrt_kernel::planner::{Budget, Goal, PlanError, PlanStats, Sampling, Steering, TreeStore};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::{Point, Rng};

/// Grow a q-RRT or RRT tree with `oracle` and fill the report's tree, path and rule.
#[allow(clippy::too_many_arguments)]
pub(super) fn grow_tree(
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
        Planner::Qrrt(q) | Planner::Pqrrt { qrrt: q, .. } => {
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
            match planner.workers() {
                Some(workers) => {
                    let cfg = PqrrtConfig { qrrt: cfg, workers };
                    let out = pqrrt::plan(oracle, &cfg, ws, &mut tree, rng, keep_going)?;
                    parallel_into(report, &out);
                    out.plan
                }
                // `kq::plan` with the request's stop flag (and time limit) between rounds.
                None => {
                    qrrt_kernel::planner::drive(kq::Qrrt::new(oracle, &cfg, ws, &mut tree)?, rng, keep_going)?
                }
            }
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
            match planner.workers() {
                Some(workers) => {
                    let cfg = ParallelRrtConfig { rrt: cfg, workers };
                    let out = parallel::plan(oracle, &cfg, &mut tree, rng, keep_going)?;
                    parallel_into(report, &out);
                    out.plan
                }
                None => rrt::plan_until(oracle, &cfg, &mut tree, rng, keep_going)?,
            }
        }
    };
    tree_into(report, &tree, stats.goal_node)?;
    Ok(stats)
}

/// A parallel run's depth and repeated picks into the report.
fn parallel_into(report: &mut PlanReport, out: &ParallelStats) {
    report.parallel_depth = Some(out.parallel_depth);
    report.duplicate_picks = (report.algorithm == Algo::Pqrrt).then_some(out.duplicate_picks);
}

/// Fill the report's tree and, when the goal joined as `goal_node`, its path.
pub(super) fn tree_into<T: TreeStore + ?Sized>(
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
pub(super) fn trees_into<A: TreeStore + ?Sized, B: TreeStore + ?Sized>(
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
pub(super) struct TreeSetup<'a> {
    pub(super) tree: &'a TreeRequest,
    pub(super) start: Point,
    pub(super) sampling: Sampling,
    pub(super) goal: Option<Goal>,
    pub(super) env: Environment,
    pub(super) steering: Steering,
}

/// Goal bias and range of a tree planner: the request's, or OMPL's defaults with a goal
/// (RRT-Connect: no bias), none without one (the paper's RRT). q-RRT takes neither.
pub fn steering_for(planner: &Planner, tree: &TreeRequest, width: u32, height: u32) -> Steering {
    let ompl = Steering::ompl(width, height);
    let default = match planner {
        Planner::RrtConnect(_) => Steering { goal_bias: 0.0, ..ompl },
        Planner::RrtStar(_) | Planner::QrrtGoal(_) | Planner::QrrtStar(_) => ompl,
        Planner::QrrtConnect(_) | Planner::PqrrtConnect { .. } | Planner::ParallelRrtConnect { .. } => {
            Steering { goal_bias: 0.0, ..ompl }
        }
        Planner::Rrt(t) | Planner::ParallelRrt { tree: t, .. } if t.goal.is_some() => ompl,
        _ => Steering::NONE,
    };
    Steering {
        goal_bias: tree.goal_bias.unwrap_or(default.goal_bias),
        range: tree.range.unwrap_or(default.range),
    }
}

/// Plan with one of the tree planners, then (with `req.simplify`) simplify its path.
pub(super) fn plan_tree(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    req: &PlanRequest,
    s: &TreeSetup<'_>,
    report: &mut PlanReport,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    let deadline = req.time_limit.map(|d| std::time::Instant::now() + d);
    let stopped = || req.stop.as_ref().is_some_and(StopFlag::is_raised);
    let mut keep_going = |_: &PlanStats| deadline.is_none_or(|d| std::time::Instant::now() < d) && !stopped();
    // The goal planners' goal was checked with the request (PlanningError::GoalNeeded).
    let mut stats = match (&req.planner, s.goal) {
        (Planner::RrtConnect(_), Some(g)) => {
            connect_trees(oracle, s, g, None, req.budget, report, rng, &mut keep_going)?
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
            quantum_connect_trees(oracle, (q, None), s, g, req.budget, report, rng, &mut keep_going)?
        }
        (Planner::PqrrtConnect { quantum, workers }, Some(g)) => {
            let q = (quantum, Some(*workers));
            quantum_connect_trees(oracle, q, s, g, req.budget, report, rng, &mut keep_going)?
        }
        (Planner::ParallelRrtConnect { workers, .. }, Some(g)) => {
            connect_trees(oracle, s, g, Some(*workers), req.budget, report, rng, &mut keep_going)?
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

/// RRT-Connect (`workers: None`) or parallel RRT-Connect: a start tree and a goal tree in host
/// buffers; the report gets both trees, the joined path and, with workers, the depth.
#[allow(clippy::too_many_arguments)]
pub(super) fn connect_trees(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    s: &TreeSetup<'_>,
    goal: Goal,
    workers: Option<usize>,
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
    let cfg = ConnectConfig { nodes: s.tree.nodes, metric: s.tree.metric, range: s.steering.range, budget };
    let (stats, joint) = match workers {
        Some(w) => {
            let (out, joint) = parallel::plan_connect(oracle, &cfg, w, &mut ts, &mut tg, rng, keep_going)?;
            report.parallel_depth = Some(out.parallel_depth);
            (out.plan, joint)
        }
        None => connect::plan(oracle, &cfg, &mut ts, &mut tg, rng, keep_going)?,
    };
    trees_into(report, &ts, &tg, joint)?;
    Ok(stats)
}
