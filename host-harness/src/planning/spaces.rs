//! The one place a plan over any [`Space`] is wired to a kernel planner: the voxel lattices
//! (`jobs::voxel`), the kinematic chain (`jobs::chain`) and the Python package's callback
//! space (`qrrt.plan_space`) all plan through [`plan_on`], so every planner the registry
//! lists for spaces runs on each of them the same way, with the same buffers and the same
//! counters.

use crate::planning::Algo;
use crate::trees::{joined_path, root_path};
use qrrt_kernel::planner::qround::Posteriors;
use qrrt_kernel::planner::rewire::REWIRE_FACTOR;
use qrrt_kernel::planner::star_tree::{StarBuffers, StarTree};
use qrrt_kernel::planner::{PlanError, PlanStats};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::space::order::KeyOrder;
use qrrt_kernel::space::planners::qconnect::{QconnectRounds, SpaceQconnectStats};
use qrrt_kernel::space::planners::qfps::{SpaceQfpsConfig, SpaceQfpsWorkspace};
use qrrt_kernel::space::planners::qrrt::{SpaceEntry, SpaceWorkspace};
use qrrt_kernel::space::planners::star::SpaceStarConfig;
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::{Space, SpaceTree};
use qrrt_kernel::Rng;

/// What one plan over a space asks for: the planner, the shared settings (with the goal, or
/// `None` to grow a tree), q-RRT-Connect's rounds, q-FPS's paths, the database size and the
/// trees' buffers.
#[derive(Debug, Clone, Copy)]
pub struct SpacePlan<S> {
    /// The planner.
    pub algo: Algo,
    /// The settings every space planner shares.
    pub config: SpaceConfig<S>,
    /// q-RRT-Connect's bridge interleaving and direct connections.
    pub rounds: QconnectRounds,
    /// q-FPS's paths and count (its budget is `config.budget`).
    pub qfps: SpaceQfpsConfig,
    /// Database qubits of the quantum planners.
    pub qubits: u32,
    /// Buffer size of each tree (at most 65,536).
    pub max_nodes: usize,
}

/// What a plan over a space returned.
#[derive(Debug, Clone)]
pub struct SpaceOutcome<S, T = PlanStats> {
    /// The run's counters.
    pub stats: T,
    /// The path, start to goal (goal runs that solved; empty otherwise).
    pub path: Vec<S>,
    /// The start tree's states (tree runs: the tree; goal runs: the start tree, or q-FPS's
    /// path).
    pub tree: Vec<S>,
    /// Each of `tree`'s parents (the root its own).
    pub parents: Vec<u16>,
    /// The goal tree's states and parents (RRT-Connect, q-RRT-Connect).
    pub goal_tree: Option<(Vec<S>, Vec<u16>)>,
    /// Nodes over both trees.
    pub nodes: usize,
    /// q-RRT-Connect's rounds by kind.
    pub kinds: Option<SpaceQconnectStats>,
}

/// Why a plan over a space did not run.
#[derive(Debug, thiserror::Error)]
pub enum SpacePlanError {
    /// The planner does not run over a space (the registry's lattice-only planners), or it
    /// needs a goal and none was given.
    #[error("--algo {0}: {1}")]
    Algo(&'static str, &'static str),
    /// A buffer would be over the host's limit.
    #[error(transparent)]
    Limit(#[from] crate::limits::LimitError),
    /// The planner refused its inputs or failed.
    #[error("{0}")]
    Plan(#[from] PlanError),
}

/// The buffers of one plan: both trees (with their sort orders), the database and the
/// posteriors.
struct Buffers<S> {
    s1: Vec<S>,
    p1: Vec<u16>,
    o1: Vec<u16>,
    s2: Vec<S>,
    p2: Vec<u16>,
    o2: Vec<u16>,
    amps: Vec<Amp>,
    mask: Vec<u32>,
    entries: Vec<SpaceEntry<S>>,
    post: Box<Posteriors>,
}

impl<S: Copy> Buffers<S> {
    fn new(start: S, target: S, cap: usize, qubits: u32) -> Self {
        let n = 1usize << qubits.min(30);
        Buffers {
            s1: vec![start; cap],
            p1: vec![0; cap],
            o1: vec![0; cap],
            s2: vec![target; cap],
            p2: vec![0; cap],
            o2: vec![0; cap],
            amps: vec![Amp::new(0.0, 0.0); n],
            mask: vec![0; words_for(n)],
            entries: vec![SpaceEntry { state: start, parent: 0 }; n],
            post: Box::new(Posteriors::EMPTY),
        }
    }
}

fn tree_err(e: qrrt_kernel::planner::TreeError) -> SpacePlanError {
    SpacePlanError::Plan(PlanError::Run(e.into()))
}

/// A tree's states and parents, root first.
fn tree_of<S: Copy>(t: &SpaceTree<'_, S>) -> (Vec<S>, Vec<u16>) {
    (t.states().to_vec(), t.parents().to_vec())
}

/// Plan once over `space` from `start` as `plan` asks; `keep_going` is asked before each step
/// (a host's time limit or stop flag). Every planner over a space runs here.
pub fn plan_on<Sp, F>(
    space: &mut Sp,
    plan: &SpacePlan<Sp::State>,
    start: Sp::State,
    rng: &mut Rng,
    keep_going: F,
) -> Result<SpaceOutcome<Sp::State>, SpacePlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    let algo = plan.algo;
    let c = &plan.config;
    let goal = c.goal;
    if goal.is_none() && !matches!(algo, Algo::Rrt | Algo::Qrrt) {
        return Err(SpacePlanError::Algo(algo.name(), "this planner needs a goal"));
    }
    let cap = plan.max_nodes;
    let mut b = Buffers::new(start, goal.unwrap_or(start), cap, plan.qubits);
    let Buffers { s1, p1, o1, s2, p2, o2, amps, mask, entries, post } = &mut b;
    let ws =
        |amps, mask, entries, post| SpaceWorkspace::new(amps, mask, entries, post).map_err(PlanError::from);
    let mut out: SpaceOutcome<Sp::State, Option<PlanStats>> = SpaceOutcome {
        stats: None,
        path: Vec::new(),
        tree: Vec::new(),
        parents: Vec::new(),
        goal_tree: None,
        nodes: 0,
        kinds: None,
    };
    match (algo, goal) {
        (Algo::Rrt | Algo::Qrrt | Algo::QrrtGoal, _) => {
            let mut a = SpaceTree::with_order(&*space, s1, p1, o1, start).map_err(tree_err)?;
            let stats = if algo == Algo::Rrt {
                sp::rrt::plan(space, c, &mut a, rng, keep_going)?
            } else {
                sp::qrrt::plan(space, c, &mut a, ws(amps, mask, entries, post)?, rng, keep_going)?.0
            };
            out.path = stats.goal_node.map(|g| root_path(&a, g)).unwrap_or_default();
            out.stats = Some(stats);
            (out.tree, out.parents) = tree_of(&a);
            out.nodes = a.len();
        }
        (Algo::RrtConnect | Algo::QrrtConnect, Some(g)) => {
            let mut a = SpaceTree::with_order(&*space, s1, p1, o1, start).map_err(tree_err)?;
            let mut t = SpaceTree::with_order(&*space, s2, p2, o2, g).map_err(tree_err)?;
            let joint = if algo == Algo::RrtConnect {
                let (s, j) = sp::connect::plan(space, c, &mut a, &mut t, rng, keep_going)?;
                out.stats = Some(s);
                j
            } else {
                let w = ws(amps, mask, entries, post)?;
                let (s, j, q) =
                    sp::qconnect::plan(space, c, plan.rounds, &mut a, &mut t, w, rng, keep_going)?;
                (out.stats, out.kinds) = (Some(s), Some(q));
                j
            };
            out.path = joint.map(|j| joined_path(&a, &t, j)).unwrap_or_default();
            (out.tree, out.parents) = tree_of(&a);
            out.goal_tree = Some(tree_of(&t));
            out.nodes = a.len() + t.len();
        }
        (Algo::RrtStar | Algo::QrrtStar, Some(_)) => {
            let sc = SpaceStarConfig { base: *c, rewire_factor: REWIRE_FACTOR };
            // RRT*'s tree holds at most 65,535 nodes (its child lists keep one index free).
            let n = cap.min(usize::from(u16::MAX));
            let (mut cost, mut inc, mut fc, mut ns) =
                (vec![0f32; n], vec![0f32; n], vec![0u16; n], vec![0u16; n]);
            let bufs = StarBuffers {
                nodes: s2,
                parents: p2,
                cost: &mut cost,
                inc: &mut inc,
                first_child: &mut fc,
                next_sibling: &mut ns,
            };
            let mut t = StarTree::new(start, bufs).map_err(tree_err)?;
            let order = KeyOrder::new(&*space, o2, &start);
            let stats = if algo == Algo::RrtStar {
                sp::star::plan(space, &sc, &mut t, order, rng, keep_going)?
            } else {
                let w = ws(amps, mask, entries, post)?;
                sp::star::plan_quantum(space, &sc, &mut t, order, w, rng, keep_going)?.0
            };
            out.stats = Some(stats);
            let mut path = vec![start; t.len()];
            let len = match stats.goal_node {
                Some(gi) => t.path(gi, &mut path).map_err(tree_err)?,
                None => 0,
            };
            path.truncate(len);
            out.path = path;
            out.nodes = t.len();
        }
        (Algo::Qfps, Some(g)) => {
            let k = plan.qfps.waypoints;
            crate::limits::waypoints_of(k, plan.qubits, std::mem::size_of::<Sp::State>())?;
            let mut wps = vec![start; amps.len().saturating_mul(k)];
            let mut path = vec![start; k + 2];
            let w = SpaceQfpsWorkspace::new(amps, mask, &mut wps).map_err(PlanError::from)?;
            let q = SpaceQfpsConfig { budget: c.budget, ..plan.qfps };
            let (stats, _, len) = sp::qfps::plan(space, &start, &g, &q, w, &mut path, rng, keep_going)?;
            path.truncate(len);
            out.stats = Some(stats);
            out.nodes = len;
            out.path = path;
        }
        (other, _) => {
            return Err(SpacePlanError::Algo(other.name(), "this planner runs on the lattice only"))
        }
    }
    let SpaceOutcome { stats, path, tree, parents, goal_tree, nodes, kinds } = out;
    let stats = stats.ok_or(SpacePlanError::Algo(algo.name(), "no planner ran"))?;
    Ok(SpaceOutcome { stats, path, tree, parents, goal_tree, nodes, kinds })
}
