//! The planner layer: classical RRT (the paper's baseline, section V-B), q-RRT (Algorithm 2)
//! and q-FPS (Algorithm 1), over the oracle layer's traits.
//!
//! The files are in three folders, one per family:
//!
//! * [`trees`]: what every planner grows and draws: [`tree`] (the tree, inline or lent, and
//!   nearest-parent search, section IV-A), [`spatial`] (the bucket index that makes the
//!   search near-constant for large trees), [`mod@candidate`] (how candidate points are
//!   drawn, Algorithm 2 lines 4-5, section V-D), [`steer`] (SPEC 6's goal bias and range)
//!   and [`simplify`] (OMPL's path simplification);
//! * [`classical`]: [`rrt`] (the paper's baseline, section V-B, and OMPL's RRT), [`connect`]
//!   (RRT-Connect), [`star`] (RRT*) and [`parallel`] (parallel RRT, `P` samples a round);
//! * [`quantum`]: [`rules`] (fixed-`k` iteration rules, SPEC 3) and [`adaptive`] (which
//!   learns `k` from the final checks), `round` (private: the quantum round q-RRT and q-FPS
//!   share: database, phase mask, amplification, measurement, final check), [`qrrt`]
//!   (Algorithm 2), [`qfps`] (Algorithm 1), and the goal-directed forms over [`qround`]:
//!   [`qgoal`] (goal-biased q-RRT), [`qconnect`] (q-RRT-Connect with amplified bridges and
//!   direct connections), [`qstar`] (q-RRT*), with SPEC 6's accounting; and [`pqrrt`]
//!   (Pq-RRT: `P` workers measure one shared database).
//!
//! Every module keeps its path here as well (`planner::qconnect` is
//! `planner::quantum::qconnect`), so that callers need not know the folders.
//!
//! A planner takes an oracle (which owns its grid), a config, caller-lent or owned buffers,
//! and the run's generator; nothing else. Oracle-call accounting follows SPEC 3 exactly: one
//! Grover iterate = 1 call, one final check = 1 call, quantum counting with `t` bits =
//! `2^t - 1` calls, one classical RRT sample = 1 call. The classical evaluations the simulator
//! makes to build a phase mask are counted separately in [`PlanStats::oracle_evaluations`].

pub mod classical;
mod error;
pub mod quantum;
pub mod trees;

pub use classical::{connect, parallel, rrt, star};
pub use quantum::{adaptive, pqrrt, qconnect, qfps, qgoal, qround, qrrt, qstar, rules};
use quantum::{pround, round};
pub use trees::{candidate, rewire, simplify, spatial, star_tree, steer, tree};

pub use candidate::{candidate, Sampling};
pub use error::{BuildError, ConfigError, PlanError, RunError, WorkspaceError};
pub use spatial::BucketIndex;
pub use steer::Steering;
pub use tree::{LentTree, Metric, Tree, TreeError, TreeStore};

use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::point::Point;
use crate::rng::Rng;
use core::fmt;

/// A config's `nodes` that means "grow the tree to its capacity `M`": the default of the
/// configs that have no paper value (`QrrtConfig::default()`, `RrtConfig::default()`), so
/// that a default config fits whatever tree it is given. `new` resolves it to the tree's
/// capacity (the smaller one for the two-tree planners).
pub const FILL_TREE: usize = usize::MAX;

/// `nodes`, with [`FILL_TREE`] resolved to `capacity`.
pub(crate) const fn resolve_nodes(nodes: usize, capacity: usize) -> usize {
    if nodes == FILL_TREE {
        capacity
    } else {
        nodes
    }
}

/// Plan to `point`: once a node lands within `radius` of it, the planner tries to join the
/// goal point itself to that node through the oracle (see `admit`); the plan is complete
/// when the goal is a node.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Goal {
    /// The goal.
    pub point: Point,
    /// Euclidean radius within which the goal connection is tried.
    pub radius: f32,
}

/// Limits every planner checks before each unit of work.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Budget {
    /// Databases (q-RRT, q-FPS).
    pub databases: u64,
    /// Samples: classical RRT's, and the draws of a q-RRT or Pq-RRT run that redraws its L1
    /// candidates (`Sampling::L1SphereRedraw`; no database starts once they reach it).
    pub samples: u64,
    /// Oracle calls (all planners; SPEC 3 accounting), a hard bound wherever a unit of work
    /// can be priced before it starts: q-RRT and q-FPS start no Grover iterates (and q-FPS no
    /// quantum count) whose calls and final check would cross it, RRT-Connect and RRT* check
    /// it before every call, and goal-biased q-RRT, q-RRT-Connect and q-RRT* price each round
    /// (`j` calls per iterate and check) and their goal attempts before they start them.
    /// What remains is one unit, reported as the run's overrun: RRT's
    /// goal attempt after its last sample (1 call), and the quantum count of q-RRT's
    /// `counting` rule (`2^t - 1` calls, priced inside the rule).
    pub oracle_calls: u64,
}

impl Default for Budget {
    /// 100,000 databases, 10^7 samples, 10^8 oracle calls.
    fn default() -> Self {
        Budget { databases: 100_000, samples: 10_000_000, oracle_calls: 100_000_000 }
    }
}

/// How a plan ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Status {
    /// The tree reached its target size, or (with a goal) the goal point joined the tree.
    Complete,
    /// A goal was given, and the tree reached its target size first.
    TreeFull,
    /// A budget ran out; the partial tree is kept.
    BudgetExhausted,
    /// The goal's cell lies outside the start's 4-connected component, so no planner can
    /// reach it: a curve only enters free cells, and consecutive cells share an edge (a
    /// corner crossing enters both side cells, SPEC 2). Decided from the map's components
    /// before any oracle call, by a caller that holds them ([`crate::grid::components`]);
    /// the planners here never set it themselves.
    GoalUnreachable,
}

impl Status {
    /// The SPEC 5 spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Complete => "complete",
            Status::TreeFull => "tree_full",
            Status::BudgetExhausted => "budget_exhausted",
            Status::GoalUnreachable => "goal_unreachable",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Counters of one plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PlanStats {
    /// Oracle calls (SPEC 3).
    pub oracle_calls: u64,
    /// Classical evaluations the simulator made to build phase masks.
    pub oracle_evaluations: u64,
    /// Databases built.
    pub databases: u64,
    /// Candidate points drawn (database entries or RRT samples; an L1 redraw's rejected draws
    /// included in q-RRT's).
    pub samples: u64,
    /// Final checks that rejected the measured entry.
    pub failed_final_checks: u64,
    /// Entries admitted without a final check that the oracle had tagged unreachable
    /// (Theorem 1's event E).
    pub unmarked_admissions: u64,
    /// Sum over databases of the number of marked entries `m`.
    pub marked_total: u64,
    /// Grover iterates applied.
    pub grover_iterations: u64,
    /// Attempts to join the goal to a node within the goal radius (one oracle call each).
    pub goal_attempts: u64,
    /// The tree node that is the goal point, once it was joined.
    pub goal_node: Option<u16>,
    /// How the plan ended.
    pub status: Status,
}

impl PlanStats {
    pub(crate) fn new() -> Self {
        PlanStats {
            oracle_calls: 0,
            oracle_evaluations: 0,
            databases: 0,
            samples: 0,
            failed_final_checks: 0,
            unmarked_admissions: 0,
            marked_total: 0,
            grover_iterations: 0,
            goal_attempts: 0,
            goal_node: None,
            status: Status::BudgetExhausted,
        }
    }
}

/// What one step of an incremental planner ([`Incremental::step`]) returned.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Progress<R> {
    /// The run goes on: call `step` again.
    Running,
    /// The run ended with this result; every later `step` returns it again, with no work.
    Done(R),
}

/// A planner that runs one bounded unit of work per call, the way smoltcp's
/// `Interface::poll` takes a slice of the caller's time: built once over its oracle, config,
/// tree and lent buffers (every input check happens there, before any work and before the
/// generator is touched), then stepped until [`Progress::Done`]. One step is one iteration
/// of the planner's loop: one sample (RRT, RRT*), one extend-and-connect (RRT-Connect), one
/// database round (q-RRT, q-FPS, and the goal-directed quantum planners). The blocking
/// `plan` functions are [`drive`] over these steps, so a stepped run and a blocking run with
/// the same generator give the same tree, bit for bit.
pub trait Incremental {
    /// What the run returns when it ends.
    type Output;

    /// One unit of work with the run's generator.
    fn step(&mut self, rng: &mut Rng) -> Result<Progress<Self::Output>, RunError>;

    /// The counters so far.
    fn stats(&self) -> &PlanStats;

    /// Whether the run has ended, or its next step would end it on a spent budget without
    /// doing any work.
    fn spent(&self) -> bool;

    /// End the run now, as [`Status::BudgetExhausted`] unless it had already ended (a
    /// caller's time limit); the partial result.
    fn stop(&mut self) -> Self::Output;

    /// Most steps a run takes before it ends: its budget's units (samples or databases) plus
    /// the one that reports the end. Bounds every loop that drives it.
    fn max_steps(&self) -> u64;
}

/// What every incremental planner keeps of its run beside its own state: the counters,
/// whether the run has ended, its steps, and the two limits it checks before each step (its
/// unit, whether samples, databases or rounds, and oracle calls).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    /// The counters so far.
    pub(crate) stats: PlanStats,
    ended: bool,
    steps: u64,
    max_units: u64,
    max_calls: u64,
}

impl Run {
    /// A fresh run of at most `max_units` steps that starts no step at `max_calls` calls.
    pub(crate) fn new(max_units: u64, max_calls: u64) -> Self {
        Run { stats: PlanStats::new(), ended: false, steps: 0, max_units, max_calls }
    }

    /// This run, over before its first step (the tree already complete, the start the goal).
    pub(crate) fn ended_as(mut self, status: Status) -> Self {
        self.end(status);
        self
    }

    /// Whether the run has ended, or its next step would end it on a spent budget.
    pub(crate) fn spent(&self) -> bool {
        self.ended || self.steps >= self.max_units || self.stats.oracle_calls >= self.max_calls
    }

    /// Begin a step: false when the run is over (ended now as [`Status::BudgetExhausted`]
    /// when its budget is spent); else the step is counted.
    pub(crate) fn begin(&mut self) -> bool {
        if !self.ended && self.spent() {
            self.end(Status::BudgetExhausted);
        }
        if self.ended {
            return false;
        }
        self.steps += 1;
        true
    }

    /// End the run with `status`; a run whose tree holds the goal is complete (SPEC 1).
    pub(crate) fn end(&mut self, status: Status) {
        self.stats.status = if self.stats.goal_node.is_some() { Status::Complete } else { status };
        self.ended = true;
    }

    /// End the run with the status [`admit`] set.
    pub(crate) fn finish(&mut self) {
        self.ended = true;
    }

    /// End the run now as [`Status::BudgetExhausted`], unless it had ended.
    pub(crate) fn stop(&mut self) {
        if !self.ended {
            self.end(Status::BudgetExhausted);
        }
    }

    /// Most steps the run takes: its units and the one that reports the end.
    pub(crate) fn max_steps(&self) -> u64 {
        self.max_units.saturating_add(1)
    }
}

/// Run `planner` to its end: before each step, `keep_going` is asked (unless the budget is
/// already spent; a host's time limit), and false ends the run as
/// [`Status::BudgetExhausted`]. At most [`Incremental::max_steps`] steps.
pub fn drive<P: Incremental, F: FnMut(&PlanStats) -> bool>(
    mut planner: P,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<P::Output, RunError> {
    for _ in 0..planner.max_steps() {
        if !planner.spent() && !keep_going(planner.stats()) {
            break;
        }
        if let Progress::Done(out) = planner.step(rng)? {
            return Ok(out);
        }
    }
    Ok(planner.stop())
}

/// Check a start point: inside the map and in a free cell.
pub fn check_start<G: Grid + ?Sized>(grid: &G, start: Point) -> Result<(), ConfigError> {
    let (cx, cy) = grid.cell_of(start).map_err(|_| ConfigError::StartOutside)?;
    if !grid.is_free(i64::from(cx), i64::from(cy)) {
        return Err(ConfigError::StartBlocked);
    }
    Ok(())
}

/// Check a goal: inside the map, in a free cell, with a positive, finite radius.
pub fn check_goal<G: Grid + ?Sized>(grid: &G, goal: &Goal) -> Result<(), ConfigError> {
    let (cx, cy) = grid.cell_of(goal.point).map_err(|_| ConfigError::GoalOutside)?;
    if !grid.is_free(i64::from(cx), i64::from(cy)) {
        return Err(ConfigError::GoalBlocked);
    }
    if goal.radius.is_nan() || goal.radius <= 0.0 || goal.radius.is_infinite() {
        return Err(ConfigError::GoalRadiusInvalid);
    }
    Ok(())
}

/// The checks every tree planner makes before any work: target size, a fresh tree whose
/// root is a valid start, a valid goal, a valid sampling distance.
pub(crate) fn check_tree_plan<G: Grid + ?Sized, T: TreeStore + ?Sized>(
    grid: &G,
    nodes: usize,
    goal: Option<&Goal>,
    sampling: Sampling,
    tree: &T,
) -> Result<(), ConfigError> {
    if nodes == 0 || nodes > tree.capacity() {
        return Err(ConfigError::NodesOutOfRange { nodes, capacity: tree.capacity() });
    }
    if tree.len() != 1 {
        return Err(ConfigError::TreeNotFresh);
    }
    check_start(grid, tree.root())?;
    if let Some(g) = goal {
        check_goal(grid, g)?;
    }
    sampling.check()
}

/// Record an admitted `(node, parent)`; returns whether the plan is now complete.
///
/// With a goal (SPEC 1: a problem is solved when the tree holds the exact goal point, joined
/// to its parent by the oracle): once a node lands within the goal radius, the planner tries
/// the goal itself from that node, one classical oracle call (counted in `oracle_calls` and
/// `goal_attempts`, through the oracle's truthful [`Reachability::check`]). If it is
/// reachable, the goal becomes a node under it and the plan is complete; if not, the plan goes
/// on. The goal node counts toward `target`, so the attempt needs room for it; a node that is
/// the goal point itself needs no attempt.
pub(crate) fn admit<T: TreeStore + ?Sized, O: Reachability + ?Sized>(
    tree: &mut T,
    (node, parent): (Point, u16),
    target: usize,
    goal: Option<&Goal>,
    stats: &mut PlanStats,
    oracle: &mut O,
    rng: &mut Rng,
) -> Result<bool, RunError> {
    let index = tree.push(node, parent)?;
    if let Some(g) = goal {
        if node == g.point {
            stats.goal_node = Some(index);
            stats.status = Status::Complete;
            return Ok(true);
        }
        if node.dist2(g.point) <= g.radius * g.radius && tree.len() < target {
            stats.oracle_calls += 1;
            stats.goal_attempts += 1;
            if oracle.check(node, g.point, rng)? {
                stats.goal_node = Some(tree.push(g.point, index)?);
                stats.status = Status::Complete;
                return Ok(true);
            }
        }
        if tree.len() >= target {
            stats.status = Status::TreeFull;
            return Ok(true);
        }
        return Ok(false);
    }
    if tree.len() >= target {
        stats.status = Status::Complete;
        return Ok(true);
    }
    Ok(false)
}
