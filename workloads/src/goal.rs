//! SPEC 6's goal-directed workloads on the M4F lattice (features `goal-rrt`, `goal-connect`,
//! `goal-star`, `goal-qconnect`): RRT with OMPL's goal bias and range, RRT-Connect, RRT* and
//! q-RRT-Connect (a `2^6` database, the prior-free posteriors), each followed by path
//! simplification, from the profile's start to a fixed goal 14 to 18 cells away (4-connected)
//! in the same component. Each feature links one planner, so that `firmware/check` can
//! report the flash each adds; the host (`qrrt digest --board m4f --goal ...`) has them all.

use super::{Digest, Error, Sink, MAP_72};
use qrrt_kernel::prelude::*;

/// The goal: the centre of cell (48, 34), 14 to 18 steps (4-connected) from the start cell (48, 44).
pub const GOAL: Point = Point::new(48.5, 34.5);
/// Tree capacity of the goal workloads.
const M: usize = 256;
/// Their budget.
#[cfg_attr(not(feature = "goal"), allow(dead_code))]
const BUDGET: Budget = Budget { databases: 0, samples: 100_000, oracle_calls: 100_000 };

/// Which goal workloads to run (the host picks; the firmware runs what it linked).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Goals {
    /// RRT with goal bias and range.
    pub rrt: bool,
    /// RRT-Connect.
    pub connect: bool,
    /// RRT*.
    pub star: bool,
    /// q-RRT-Connect.
    pub qconnect: bool,
}

impl Goals {
    /// Every goal workload this build has.
    pub const BUILT: Goals = Goals {
        rrt: cfg!(feature = "goal-rrt"),
        connect: cfg!(feature = "goal-connect"),
        star: cfg!(feature = "goal-star"),
        qconnect: cfg!(feature = "goal-qconnect"),
    };
}

#[cfg_attr(not(feature = "goal"), allow(dead_code))]
/// Digest a path and its simplification (every leg `reach(x_i, x_i+1)`).
fn path_digest<S: Sink, O: Reachability>(
    d: &mut Digest<'_, S>,
    oracle: &mut O,
    name: &str,
    path: &mut [Point],
    len: usize,
    rng: &mut Rng,
) -> Result<(), Error> {
    d.s(name).s(" path").dec(len as u64);
    for p in path.iter().take(len) {
        d.f32(p.x).f32(p.y);
    }
    d.nl();
    let (n, st) = qrrt_kernel::planner::simplify::simplify(oracle, path, len, 10_000, rng)?;
    d.s(name).s(" simplified calls").dec(st.oracle_calls).s(" changes").dec(u64::from(st.changes));
    d.s(" path").dec(n as u64);
    for p in path.iter().take(n) {
        d.f32(p.x).f32(p.y);
    }
    d.nl();
    Ok(())
}

#[cfg_attr(not(feature = "goal"), allow(dead_code))]
fn stats_line<S: Sink>(d: &mut Digest<'_, S>, name: &str, stats: &PlanStats, nodes: usize) {
    d.s(name).s(" status ").s(stats.status.as_str()).s(" nodes").dec(nodes as u64);
    d.s(" calls").dec(stats.oracle_calls).s(" samples").dec(stats.samples);
    d.s(" goal_attempts").dec(stats.goal_attempts).nl();
}

/// The goal workloads of `which` (only those this build has run): a digest of each plan's
/// counters, its path and its simplified path.
pub fn run_m4f_goal<S: Sink>(sink: &mut S, which: Goals) -> Result<(), Error> {
    let mut d = Digest::new(sink);
    d.s("profile m4f-goal").nl();
    let mut lattice = Lattice72::new(1, 1)?;
    parse_map(MAP_72, &mut lattice)?;
    let (w, h) = (lattice.width(), lattice.height());
    let goal = Goal { point: GOAL, radius: 4.0 };
    let steering = Steering::ompl(w, h);
    let mut path = [Point::default(); 2 * M];
    #[cfg(feature = "goal-rrt")]
    if which.rrt {
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
        let mut rng = Rng::seed_from_u64(606);
        let cfg = RrtConfig { nodes: M, steering, goal: Some(goal), budget: BUDGET, ..RrtConfig::paper() };
        let mut tree = Tree::<M>::new(super::M4F.start);
        let stats = qrrt_kernel::planner::rrt::plan(&mut oracle, &cfg, &mut tree, &mut rng)?;
        stats_line(&mut d, "goal-rrt", &stats, tree.len());
        if let Some(g) = stats.goal_node {
            let len = tree.path(g, &mut path)?;
            path_digest(&mut d, &mut oracle, "goal-rrt", &mut path, len, &mut rng)?;
        }
    }
    #[cfg(feature = "goal-connect")]
    if which.connect {
        use qrrt_kernel::planner::connect::{self, ConnectConfig};
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
        let mut rng = Rng::seed_from_u64(707);
        let cfg = ConnectConfig { nodes: M, metric: Metric::L2, range: steering.range, budget: BUDGET };
        let (mut a, mut b) = (Tree::<M>::new(super::M4F.start), Tree::<M>::new(GOAL));
        let (stats, joint) = connect::plan(&mut oracle, &cfg, &mut a, &mut b, &mut rng, |_| true)?;
        stats_line(&mut d, "goal-connect", &stats, a.len() + b.len());
        if let Some(j) = joint {
            let len = connect::join_path(&a, &b, j, &mut path)?;
            path_digest(&mut d, &mut oracle, "goal-connect", &mut path, len, &mut rng)?;
        }
    }
    #[cfg(feature = "goal-star")]
    if which.star {
        use qrrt_kernel::planner::star::{self, StarBuffers, StarConfig, StarTree};
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
        let mut rng = Rng::seed_from_u64(808);
        let (mut nodes, mut parents) = ([Point::default(); M], [0u16; M]);
        let (mut cost, mut inc) = ([0f32; M], [0f32; M]);
        let (mut fc, mut ns) = ([0u16; M], [0u16; M]);
        let bufs = StarBuffers {
            nodes: &mut nodes,
            parents: &mut parents,
            cost: &mut cost,
            inc: &mut inc,
            first_child: &mut fc,
            next_sibling: &mut ns,
        };
        let mut tree = StarTree::new(super::M4F.start, bufs)?;
        let cfg = StarConfig { nodes: M, steering, rewire_factor: star::REWIRE_FACTOR, goal, budget: BUDGET };
        let stats = star::plan(&mut oracle, &cfg, &mut tree, &mut rng, |_| true)?;
        stats_line(&mut d, "goal-star", &stats, tree.len());
        if let Some(g) = stats.goal_node {
            let cost = tree.costs().get(usize::from(g)).copied().unwrap_or(0.0);
            d.s("goal-star cost").f32(cost).nl();
            let len = tree.path(g, &mut path)?;
            path_digest(&mut d, &mut oracle, "goal-star", &mut path, len, &mut rng)?;
        }
    }
    #[cfg(feature = "goal-qconnect")]
    if which.qconnect {
        use qrrt_kernel::planner::connect::join_path;
        use qrrt_kernel::planner::qconnect::{self, QconnectConfig};
        use qrrt_kernel::planner::qround::{BridgeEntry, GoalWorkspace, KindStats, Posteriors, Search};
        use qrrt_kernel::quantum::Amp;
        const N: usize = 64;
        let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
        let mut rng = Rng::seed_from_u64(909);
        let mut amps = [Amp::new(0.0, 0.0); N];
        let mut entries = [BridgeEntry::default(); N];
        let mut mask = [0u32; words_for(N)];
        let mut posteriors = Posteriors::EMPTY;
        let ws = GoalWorkspace::new(&mut amps, &mut entries, &mut mask, &mut posteriors)?;
        let cfg = QconnectConfig {
            nodes: M,
            metric: Metric::L2,
            range: steering.range,
            search: Search::default(),
            interleave: Default::default(),
            direct: true,
            budget: Budget { databases: 100_000, ..BUDGET },
        };
        let (mut a, mut b) = (Tree::<M>::new(super::M4F.start), Tree::<M>::new(GOAL));
        let planner = qconnect::Qconnect::new(&mut oracle, &cfg, ws, &mut a, &mut b)?;
        let (plan, ticks) = super::timed(&mut d, |d| super::stepped(d, planner, &mut rng));
        let ((stats, kinds, joint), steps) = plan?;
        stats_line(&mut d, "goal-qconnect", &stats, a.len() + b.len());
        let kind = |d: &mut Digest<'_, S>, name: &str, k: &KindStats| {
            d.s("goal-qconnect ").s(name).s(" rounds").dec(k.rounds).s(" marked").dec(k.marked);
            d.s(" calls").dec(k.calls).s(" iterates").dec(k.iterates);
            d.s(" check_queries").dec(k.check_queries).s(" found").dec(k.found).nl();
        };
        kind(&mut d, "grow_start", &kinds.grow_start);
        kind(&mut d, "grow_goal", &kinds.grow_goal);
        kind(&mut d, "bridge", &kinds.bridge);
        if let Some(j) = joint {
            let len = join_path(&a, &b, j, &mut path)?;
            path_digest(&mut d, &mut oracle, "goal-qconnect", &mut path, len, &mut rng)?;
        }
        // Board facts (`fw ` lines are not part of the compared digest): the plan's ticks.
        if d.has_clock() {
            d.s("fw cost qconnect rounds").dec(stats.databases).s(" ticks").dec(ticks);
            d.s(" worst_step").dec(steps.worst).s(" steps").dec(steps.steps).nl();
        }
    }
    let _ = (which, &mut path, steering, goal);
    d.s("end").nl();
    Ok(())
}
