//! Goal-biased q-RRT: q-RRT's rounds (Algorithm 2 lines 3-16) with OMPL's range and an
//! analogue of RRT's goal bias (SPEC 6), in one of two designs ([`GoalBiasDesign`]).
//!
//! Each entry of a database is a uniform draw steered to at most `range` from its nearest
//! node; it is marked when `reach(parent, entry)`. `k` comes from the prior-free posterior
//! ([`Search::Adaptive`]) or, as a bound, from the true marked count ([`Search::Exact`]).
//! Once a node lands within the goal radius the goal itself is tried from it, one classical
//! call (as q-RRT and RRT do); the plan is complete when the exact goal is a node.

use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::planner::adaptive::Posterior;
use crate::planner::qround::BridgeEntry;
use crate::planner::qround::{fill, single_query_round, GoalWorkspace, KindStats, Opened, Outcome, Search};
use crate::planner::round::{Amplifier, Database};
use crate::planner::steer::Steering;
use crate::planner::tree::{Metric, TreeStore};
use crate::planner::{
    admit, check_tree_plan, drive, resolve_nodes, Budget, BuildError, Goal, Incremental, PlanError,
    PlanStats, Progress, Run, RunError, Sampling, Status,
};
use crate::point::Point;
use crate::rng::Rng;

/// Where the goal bias acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum GoalBiasDesign {
    /// With probability `goal_bias` per round, instead of a database, one classical step from
    /// the goal's nearest node toward the goal (at most `range`, one call): RRT's goal sample.
    Attempt,
    /// Each database entry is, with probability `goal_bias`, the goal steered from its nearest
    /// node (those entries are one and the same candidate): the bias costs no call, and when
    /// that step is reachable it holds a share of about `goal_bias` of the marked amplitude.
    /// The default: fewer median calls than `Attempt` on four of five maps, and a lower
    /// geometric mean (`bench/quantum-goal/run`, `docs/results/quantum-goal.md`).
    #[default]
    Entries,
}

/// Goal-biased q-RRT settings.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QgoalConfig {
    /// Most nodes in the tree (the goal node included); a full tree ends `tree_full`.
    pub nodes: usize,
    /// Nearest-node metric.
    pub metric: Metric,
    /// Goal bias and range (OMPL's defaults: [`Steering::ompl`]).
    pub steering: Steering,
    /// Where the bias acts.
    pub design: GoalBiasDesign,
    /// How `k` is chosen.
    pub search: Search,
    /// The goal and the radius within which it is tried.
    pub goal: Goal,
    /// Rounds (`databases`) and oracle calls: a hard bound, the goal attempt included.
    pub budget: Budget,
}

/// Goal-biased q-RRT as an [`Incremental`] planner: one step is one round (a database
/// round, or with [`GoalBiasDesign::Attempt`] possibly RRT's one-call goal step).
#[derive(Debug)]
pub struct Qgoal<'a, O: ?Sized, T: ?Sized> {
    oracle: &'a mut O,
    tree: &'a mut T,
    cfg: QgoalConfig,
    amp: Amplifier<'a>,
    entries: Database<'a, BridgeEntry>,
    posterior: &'a mut Posterior,
    /// Its steps are rounds (database rounds and goal steps), against `budget.databases`.
    run: Run,
    kind: KindStats,
}

/// The calls a round may spend: one stays in reserve for the goal attempt that may follow an
/// admission.
fn call_budget(cfg: &QgoalConfig) -> u64 {
    cfg.budget.oracle_calls.saturating_sub(1)
}

impl<'a, O: Reachability + ?Sized, T: TreeStore + ?Sized> Qgoal<'a, O, T> {
    /// Check the inputs (the tree, the goal, the steering, the workspace) and set up the run.
    pub fn new(
        oracle: &'a mut O,
        cfg: &QgoalConfig,
        ws: GoalWorkspace<'a>,
        tree: &'a mut T,
    ) -> Result<Self, BuildError> {
        let cfg = &QgoalConfig { nodes: resolve_nodes(cfg.nodes, tree.capacity()), ..*cfg };
        check_tree_plan(oracle.grid(), cfg.nodes, Some(&cfg.goal), Sampling::Uniform, &*tree)?;
        cfg.steering.check()?;
        cfg.search.check()?;
        let Opened { amp, entries, posteriors } = ws.open()?;
        let posterior = &mut posteriors.grow_start;
        posterior.init(amp.len());
        let mut run = Run::new(cfg.budget.databases, call_budget(cfg));
        if tree.root() == cfg.goal.point {
            run.stats.goal_node = Some(0);
            run = run.ended_as(Status::Complete);
        }
        let kind = KindStats::default();
        Ok(Qgoal { oracle, tree, cfg: *cfg, amp, entries, posterior, run, kind })
    }

    /// The run's result so far.
    fn output(&self) -> (PlanStats, KindStats) {
        (self.run.stats, self.kind)
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<(PlanStats, KindStats)> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

impl<O: Reachability + ?Sized, T: TreeStore + ?Sized> Incremental for Qgoal<'_, O, T> {
    type Output = (PlanStats, KindStats);

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<Self::Output>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        let budget = call_budget(&self.cfg);
        let Qgoal { oracle, tree, cfg, amp, entries, posterior, run, kind, .. } = self;
        let stats = &mut run.stats;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        let (w, h) = (oracle.grid().width(), oracle.grid().height());
        let (bias, steering) = (cfg.steering.goal_bias, cfg.steering);
        let goal = cfg.goal.point;
        if cfg.design == GoalBiasDesign::Attempt && bias > 0.0 && rng.chance(bias) {
            // RRT's goal sample: one classical step toward the goal.
            let parent = tree.nearest(goal, cfg.metric);
            let from = tree.node(parent)?;
            let to = steering.steer(from, goal, w, h);
            stats.samples += 1;
            if to != from {
                stats.oracle_calls += 1;
                if oracle.reachable(from, to, rng)?
                    && admit(tree, (to, parent), cfg.nodes, Some(&cfg.goal), stats, oracle, rng)?
                {
                    self.run.finish();
                    return Ok(Progress::Done(self.output()));
                }
            }
            return Ok(Progress::Running);
        }
        // Algorithm 2 lines 3-7, with the range (and, by design, goal entries).
        let goal_entries = (cfg.design == GoalBiasDesign::Entries).then_some((goal, bias));
        let nearest = |p: Point| tree.nearest(p, cfg.metric);
        fill(entries, tree.nodes(), nearest, steering, goal_entries, (w, h), rng)?;
        let entries = &*entries;
        let edge = |e: &BridgeEntry| (tree.node_or_root(e.parent), e.point);
        let outcome =
            single_query_round(oracle, amp, cfg.search, posterior, budget, stats, kind, rng, entries, edge)?;
        match outcome {
            Outcome::Found(i) => {
                let e = *entries.get(i);
                if admit(tree, (e.point, e.parent), cfg.nodes, Some(&cfg.goal), stats, oracle, rng)? {
                    self.run.finish();
                    return Ok(Progress::Done(self.output()));
                }
            }
            Outcome::Missed => {}
            Outcome::OverBudget => return Ok(self.end(Status::BudgetExhausted)),
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> (PlanStats, KindStats) {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Plan from `tree`'s root (the tree holds only it) to `cfg.goal`: [`drive`] over [`Qgoal`].
/// Returns the counters and those of its rounds (one kind; its realised share is the
/// databases' marked share). Input errors come before any work; `keep_going` is asked before
/// each round (a host's time limit; false ends the run as [`Status::BudgetExhausted`]).
pub fn plan<O, T, F>(
    oracle: &mut O,
    cfg: &QgoalConfig,
    ws: GoalWorkspace<'_>,
    tree: &mut T,
    rng: &mut Rng,
    keep_going: F,
) -> Result<(PlanStats, KindStats), PlanError>
where
    O: Reachability + ?Sized,
    T: TreeStore + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    Ok(drive(Qgoal::new(oracle, cfg, ws, tree)?, rng, keep_going)?)
}
