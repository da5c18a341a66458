//! The goal-directed quantum planners' runners: goal-biased q-RRT and q-RRT-Connect.

use super::*;

use crate::io::maps::HostLattice;
use qrrt_kernel::oracle::Reachability;
use qrrt_kernel::planner::qconnect::{self, QconnectConfig};
use qrrt_kernel::planner::qgoal::{self, QgoalConfig};
use qrrt_kernel::planner::qround::{BridgeEntry, GoalWorkspace, Posteriors};
use qrrt_kernel::planner::{drive, Budget, Goal, PlanError, PlanStats};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::Rng;
use std::collections::BTreeMap;

/// The lent buffers of a goal-directed quantum planner with a `2^qubits` database.
pub(super) struct GoalBuffers {
    amps: Vec<Amp>,
    entries: Vec<BridgeEntry>,
    mask: Vec<u32>,
    posteriors: Box<Posteriors>,
}

impl GoalBuffers {
    pub(super) fn new(qubits: u32) -> Self {
        let n = 1usize << qubits;
        GoalBuffers {
            amps: vec![Amp::new(0.0, 0.0); n],
            entries: vec![BridgeEntry::default(); n],
            mask: vec![0u32; words_for(n)],
            posteriors: Box::new(Posteriors::EMPTY),
        }
    }

    pub(super) fn workspace(&mut self) -> Result<GoalWorkspace<'_>, PlanError> {
        Ok(GoalWorkspace::new(&mut self.amps, &mut self.entries, &mut self.mask, &mut self.posteriors)?)
    }
}

/// Goal-biased q-RRT in host buffers.
#[allow(clippy::too_many_arguments)]
pub(super) fn quantum_goal_tree(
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
pub(super) fn quantum_connect_trees(
    oracle: &mut dyn Reachability<Grid = HostLattice>,
    (q, workers): (&QuantumGoalRequest, Option<usize>),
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
    let planner = qconnect::Qconnect::new(oracle, &cfg, bufs.workspace()?, &mut ts, &mut tg)?;
    // Pq-RRT-Connect: the workers share every database.
    let (stats, kinds, joint) = match workers {
        Some(w) => drive(planner.with_workers(w)?, rng, keep_going)?,
        None => drive(planner, rng, keep_going)?,
    };
    if workers.is_some() {
        report.parallel_depth = Some(kinds.parallel_depth);
    }
    report.rule = Some(q.rule_name());
    report.rounds = Some(connect_kinds(kinds.grow_start, kinds.grow_goal, kinds.bridge));
    report.direct_attempts = q.direct.then_some(kinds.direct.attempts);
    trees_into(report, &ts, &tg, joint)?;
    Ok(stats)
}
