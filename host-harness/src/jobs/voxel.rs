//! Planning on `D`-dimensional lattices (SPEC 7): the space planners (RRT,
//! RRT-Connect, RRT*, goal-biased q-RRT, q-RRT-Connect, q-RRT* and q-FPS,
//! [`qrrt_kernel::space::planners`])
//! over the kernel's [`VoxelSpace`], one oracle call per motion check. Every path is checked leg by leg
//! with the plain `f64` reference ([`crate::reference::voxel`]).

use crate::planning::registry::{self, Surface};
use crate::planning::spaces::{plan_on, SpacePlan, SpacePlanError};
use crate::planning::Algo;
use crate::reference::voxel::RefVoxels;
use qrrt_kernel::planner::qround::Search;
use qrrt_kernel::planner::{Budget, PlanError, PlanStats, Status, FILL_TREE};
use qrrt_kernel::space::planners::qfps::SpaceQfpsConfig;
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::voxel::length::curve_length;
use qrrt_kernel::voxel::sums::VolumeSums;
use qrrt_kernel::voxel::{Rates, VoxelGrid, VoxelOracle, VoxelPoint, VoxelSpace};
use qrrt_kernel::Rng;
use serde::Serialize;
use std::time::Instant;

/// Whether voxel lattices run `algo` (`with_tree`: also the planners that only grow a tree).
pub fn runs(algo: Algo, with_tree: bool) -> bool {
    let p = registry::entry(algo);
    p.surfaces.contains(&Surface::Space)
        && (with_tree || registry::goal_planners(Surface::Space).any(|q| q == p))
}

/// Why a voxel plan cannot run.
#[derive(Debug, thiserror::Error)]
pub enum VoxelRunError {
    /// A planner voxel lattices do not run, or a goal planner without a goal.
    #[error("--algo {0}: voxel maps run {names} with a goal, and rrt and qrrt to grow a tree", names = registry::goal_names(Surface::Space))]
    Algo(&'static str),
    /// The table or the tree could not be set up.
    #[error("{0}")]
    Setup(String),
    /// A buffer would be over the host's limit.
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// A planner refused its inputs or failed.
    #[error("{planner}: {error}")]
    Plan {
        /// The planner.
        planner: &'static str,
        /// What it said.
        error: PlanError,
    },
}

/// One plan's settings.
#[derive(Debug, Clone)]
pub struct VoxelPlanConfig {
    /// Oracle-call budget.
    pub max_oracle_calls: u64,
    /// Most nodes per tree (`FILL_TREE`: the buffers' size, `max_nodes`).
    pub nodes: usize,
    /// Buffer size of each tree.
    pub max_nodes: usize,
    /// Database qubits of the quantum planners.
    pub qubits: u32,
    /// Wall-clock limit, seconds.
    pub time_limit: Option<f64>,
    /// Goal bias of rrt and qrrt-goal [default: OMPL's 0.05]; rrt and qrrt without a goal
    /// use none.
    pub goal_bias: Option<f32>,
    /// Range [default: 0.2 x the lattice's diagonal, OMPL's].
    pub range: Option<f32>,
    /// How the quantum planners choose `k`.
    pub search: Search,
    /// q-FPS's paths and count (its budget is `max_oracle_calls`).
    pub qfps: SpaceQfpsConfig,
    /// Raised by another thread to end the plan early, as the time limit ends it.
    pub stop: Option<crate::planning::StopFlag>,
    /// q-RRT-Connect's bridge interleaving and direct connections.
    pub rounds: sp::qconnect::QconnectRounds,
}

/// One plan's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelRun {
    /// Planner name.
    pub planner: String,
    /// The run's seed.
    pub seed: u64,
    /// Whether the path reaches the exact goal (or, without a goal, the tree is complete).
    pub solved: bool,
    /// How the plan ended (SPEC 5 spelling).
    #[serde(serialize_with = "crate::planning::status_name")]
    pub status: Status,
    /// Oracle calls (motion checks, state checks, Grover iterates).
    pub oracle_calls: u64,
    /// The simulator's classical evaluations for phase masks.
    pub oracle_evaluations: u64,
    /// Nodes over both trees.
    pub nodes: usize,
    /// Oracle calls when the goal first joined (solved goal runs; the anytime RRT* and q-RRT*
    /// go on improving the path after it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_solution_calls: Option<u64>,
    /// Databases built (quantum planners) or samples drawn (classical ones): the CSV's
    /// `rounds` column (the JSON has `databases` and `samples`).
    #[serde(skip)]
    pub rounds: u64,
    /// Databases built (quantum planners).
    pub databases: u64,
    /// States drawn.
    pub samples: u64,
    /// q-RRT-Connect's rounds by kind (`grow_start`, `grow_goal`, `bridge`), as a lattice
    /// plan reports them.
    #[serde(skip_serializing_if = "Option::is_none", rename = "rounds")]
    pub kinds: Option<std::collections::BTreeMap<&'static str, crate::planning::RoundKind>>,
    /// q-RRT-Connect: its direct classical connection attempts (one call each).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direct_attempts: Option<u64>,
    /// q-RRT-Connect with `--greedy-connect`: the calls of its greedy connection steps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub greedy_calls: Option<u64>,
    /// Mean share of marked entries over the databases (quantum planners).
    pub reachable_share: Option<f64>,
    /// q-RRT-Connect: the calls of its classical connections, direct attempts and greedy steps
    /// (the rest are its amplified grow and bridge rounds and the two setup checks).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub connect_calls: Option<u64>,
    /// The sum of the path's curve lengths (SPEC 6; solved goal runs).
    pub path_length: Option<f64>,
    /// The path's Euclidean (polyline) length (solved goal runs).
    pub euclidean_length: Option<f64>,
    /// Legs of the path, or edges of the tree, that the `f64` reference rejects (0 for a
    /// correct planner).
    pub infeasible_edges: u64,
    /// Goal bias in use.
    pub goal_bias: Option<f32>,
    /// Range in use (the tree planners; q-FPS has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f32>,
    /// The path, start to goal (goal runs), or the tree's nodes (tree runs).
    pub path: Vec<Vec<f32>>,
    /// Tree runs: each node's parent (the root its own); empty for goal runs.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parents: Vec<u16>,
    /// Wall time of the plan, seconds (not serialised: it differs between runs).
    #[serde(skip)]
    pub time_s: f64,
}

fn f64s<const D: usize>(p: &VoxelPoint<D>) -> Vec<f64> {
    p.iter().map(|&x| f64::from(x)).collect()
}

/// The summed-volume table of `grid` (host storage).
pub fn table<S: AsRef<[u32]>, const D: usize>(grid: &VoxelGrid<S, D>) -> Result<Vec<u32>, VoxelRunError> {
    let mut t = vec![0u32; VolumeSums::len_for(&grid.dims())];
    VolumeSums::build(grid, &mut t).map_err(|e| VoxelRunError::Setup(e.to_string()))?;
    Ok(t)
}

/// The plain `f64` reference's copy of `grid`.
pub fn reference_of<S: AsRef<[u32]>, const D: usize>(grid: &VoxelGrid<S, D>) -> RefVoxels {
    RefVoxels {
        dims: grid.dims().iter().map(|&l| l as usize).collect(),
        blocked: (0..grid.cells()).map(|i| grid.is_blocked_index(i)).collect(),
    }
}

/// Plan once with `algo` from `start` (to `goal`, or growing a tree of `cfg.nodes` nodes when
/// `goal` is `None`), on `grid` with its `table`; every leg or edge is checked with `refv`.
#[allow(clippy::too_many_arguments)]
pub fn plan_once<S: AsRef<[u32]>, const D: usize>(
    grid: &VoxelGrid<S, D>,
    table: &[u32],
    refv: &RefVoxels,
    start: VoxelPoint<D>,
    goal: Option<VoxelPoint<D>>,
    algo: Algo,
    cfg: &VoxelPlanConfig,
    seed: u64,
) -> Result<VoxelRun, VoxelRunError> {
    let setup = |e: qrrt_kernel::grid::GridError| VoxelRunError::Setup(e.to_string());
    let sums = VolumeSums::from_table(&grid.dims(), table).map_err(setup)?;
    let mut oracle = VoxelOracle::with_table(grid, Rates::spec(), sums).map_err(setup)?;
    let mut space = VoxelSpace::new(&mut oracle);
    let defaults = SpaceConfig::ompl(&space, goal);
    let goal_bias = if goal.is_some() { cfg.goal_bias.unwrap_or(defaults.goal_bias) } else { 0.0 };
    // A tree run is the paper's Algorithm 2: a sample joins its nearest node directly.
    let range = cfg.range.unwrap_or(if goal.is_some() { defaults.range } else { f32::INFINITY });
    let budget = Budget { oracle_calls: cfg.max_oracle_calls, samples: u64::MAX, databases: u64::MAX };
    let c = SpaceConfig { goal_bias, range, search: cfg.search, budget, nodes: cfg.nodes, ..defaults };
    let mut rng = Rng::seed_from_u64(seed);
    let t = Instant::now();
    let limit = cfg.time_limit;
    let stopped = || cfg.stop.as_ref().is_some_and(crate::planning::StopFlag::is_raised);
    // The calls when the goal first joined (asked before each step, so read at the step after).
    let first = std::cell::Cell::new(None::<u64>);
    let keep_going = |s: &PlanStats| {
        if s.goal_node.is_some() && first.get().is_none() {
            first.set(Some(s.oracle_calls));
        }
        limit.is_none_or(|l| t.elapsed().as_secs_f64() < l) && !stopped()
    };
    let n = 1usize << cfg.qubits;
    let plan = SpacePlan {
        algo,
        config: c,
        rounds: cfg.rounds,
        qfps: cfg.qfps,
        qubits: cfg.qubits,
        max_nodes: cfg.max_nodes,
    };
    let out = plan_on(&mut space, &plan, start, &mut rng, keep_going).map_err(|e| match e {
        SpacePlanError::Limit(l) => VoxelRunError::Limit(l),
        SpacePlanError::Algo(..) => VoxelRunError::Algo(algo.name()),
        SpacePlanError::Plan(error) => VoxelRunError::Plan { planner: algo.name(), error },
    })?;
    let rates: Vec<f64> = Rates::<D>::spec().get().iter().map(|&x| f64::from(x)).collect();
    let leg_bad = |x: &VoxelPoint<D>, y: &VoxelPoint<D>| !refv.reach(&rates, &f64s(x), &f64s(y)).reachable;
    let stats = out.stats;
    let (path, parents, infeasible) = if goal.is_some() {
        let bad = out.path.windows(2).filter(|w| leg_bad(&w[0], &w[1])).count();
        (out.path, Vec::new(), bad)
    } else {
        let bad = out
            .parents
            .iter()
            .enumerate()
            .skip(1)
            .filter(|&(i, &p)| leg_bad(&out.tree[usize::from(p)], &out.tree[i]))
            .count();
        (out.tree, out.parents, bad)
    };
    let nodes = out.nodes;
    let connect_calls = out.kinds.map(|q| q.direct.attempts + q.greedy_calls);
    let greedy_calls = out.kinds.filter(|_| cfg.rounds.greedy).map(|q| q.greedy_calls);
    let kinds = out.kinds.as_ref().map(crate::planning::kinds_of);
    let time_s = t.elapsed().as_secs_f64();
    let quantum =
        matches!(algo, Algo::Qrrt | Algo::QrrtGoal | Algo::QrrtConnect | Algo::QrrtStar | Algo::Qfps);
    let solved = stats.status == Status::Complete && (goal.is_none() || !path.is_empty());
    let euclidean = goal.is_some().then(|| {
        path.windows(2)
            .map(|w| f64s(&w[0]).iter().zip(f64s(&w[1])).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt())
            .sum::<f64>()
    });
    // SPEC 6's path length: the sum of the legs' closed-loop curve lengths.
    let rates = Rates::<D>::spec();
    let curves = goal.is_some().then(|| {
        path.windows(2).map(|w| curve_length(&rates, &w[0], &w[1]).map_or(f64::NAN, f64::from)).sum::<f64>()
    });
    Ok(VoxelRun {
        planner: algo.name().to_string(),
        seed,
        solved,
        status: stats.status,
        oracle_calls: stats.oracle_calls,
        oracle_evaluations: stats.oracle_evaluations,
        first_solution_calls: (solved && goal.is_some()).then(|| first.get().unwrap_or(stats.oracle_calls)),
        nodes,
        rounds: if quantum { stats.databases } else { stats.samples },
        databases: stats.databases,
        samples: stats.samples,
        direct_attempts: out.kinds.filter(|_| cfg.rounds.direct).map(|q| q.direct.attempts),
        greedy_calls,
        kinds,
        reachable_share: (quantum && stats.databases > 0)
            .then(|| stats.marked_total as f64 / (stats.databases as f64 * n as f64)),
        connect_calls,
        path_length: if solved { curves } else { None },
        euclidean_length: if solved { euclidean } else { None },
        infeasible_edges: infeasible as u64,
        goal_bias: (goal.is_some()
            && matches!(algo, Algo::Rrt | Algo::QrrtGoal | Algo::RrtStar | Algo::QrrtStar))
        .then_some(goal_bias),
        range: (algo != Algo::Qfps).then_some(range),
        path: path.iter().map(|p| p.to_vec()).collect(),
        parents,
        time_s,
    })
}

/// The defaults of a goal run: the tree to its buffers' size.
pub fn goal_config(
    max_oracle_calls: u64,
    max_nodes: usize,
    qubits: u32,
    time_limit: Option<f64>,
    search: Search,
) -> VoxelPlanConfig {
    VoxelPlanConfig {
        max_oracle_calls,
        nodes: FILL_TREE,
        max_nodes,
        qubits,
        time_limit,
        goal_bias: None,
        range: None,
        stop: None,
        search,
        qfps: SpaceQfpsConfig::default(),
        rounds: sp::qconnect::QconnectRounds::default(),
    }
}
