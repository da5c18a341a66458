//! q-RRT-Connect: a start tree and a goal tree, each grown by amplified rounds, joined by
//! amplified bridge rounds (the paper's future work, "q-RRT on disjoint trees", with SPEC 6's
//! accounting).
//!
//! * **Grow round** of one tree: `N` uniform draws, each steered to at most `range` from its
//!   nearest node. An entry is marked when the edge is valid in the tree's direction:
//!   `reach(parent, t)` for the start tree, `reach(t, parent)` for the goal tree (SPEC 6).
//!   Iterates and the final check cost 1 call each.
//! * **Bridge round**: `N` uniform draws `t`, each with its nearest start-tree node `a` and
//!   nearest goal-tree node `b`. An entry is marked when `reach(a, t)` and `reach(t, b)`: a
//!   two-query oracle, so every iterate costs 3 calls (compute `reach(a, t)` into an
//!   ancilla, the phase of `reach(t, b)` controlled on it, uncompute) and the final check 1 or
//!   2 (it stops at the first "no"; SPEC 6). A found
//!   bridge joins `t` to both trees, and the plan is complete: start tree to `t`, goal tree
//!   from `t` to the exact goal ([`crate::planner::connect::join_path`]).
//! * **Direct connections** ([`QconnectConfig::direct`]): the classical connection
//!   attempts RRT-Connect makes, one call each: `reach(start, goal)` before the first round,
//!   and after every grow round that adds a node, from it to the other tree's nearest node
//!   (`reach(x, b)` for a new start-tree node `x`, `reach(a, y)` for a new goal-tree node
//!   `y`). Where classical search is cheap (an open map) they end the plan before amplitude
//!   amplification's fixed cost is paid; where it is not they cost one call per node.
//! * **Interleaving** ([`Interleave`]): grow rounds alternate between the trees; bridge rounds
//!   come in between, by a call-balanced rule or on a fixed period.
//! * **`k`**: one prior-free posterior per kind of round (start grow, goal grow, bridge), or
//!   the exact-`m` bound ([`Search`]).

use crate::grid::sample::uniform_point;
use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::planner::connect::{check_trees, Connection};
use crate::planner::pround::shared_round;
use crate::planner::qround::Posteriors;
use crate::planner::qround::{
    fill, round, single_query_round, BridgeEntry, GoalWorkspace, KindStats, Opened, Outcome, Search,
};
use crate::planner::round::{Amplifier, Database};
use crate::planner::steer::Steering;
use crate::planner::tree::{Metric, TreeStore};
use crate::planner::{
    drive, resolve_nodes, Budget, BuildError, Incremental, PlanError, PlanStats, Progress, Run, RunError,
    Status,
};
use crate::rng::Rng;

mod rounds;
use rounds::{direct, grow_round, grow_shared};

/// When bridge rounds run between grow rounds (never two bridge rounds in a row).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Interleave {
    /// A bridge round whenever the bridge rounds have spent at most `percent` % of the calls
    /// of the grow rounds (the first round is a bridge round).
    Balanced {
        /// Bridge calls over grow calls to keep to, in percent.
        percent: u16,
    },
    /// A bridge round after every `grows` grow rounds (at least 1), and one first.
    Every {
        /// Grow rounds between bridge rounds.
        grows: u32,
    },
}

impl Default for Interleave {
    /// `Balanced { percent: 10 }`: of 10 to 200 % and fixed periods of 2 and 4 grow rounds,
    /// the lowest geometric mean over the tuning set's eight maps of the median calls against
    /// RRT-Connect's, with 3-call bridges and direct connections (`bench/quantum-goal/run`,
    /// `docs/results/quantum-goal.md`; 25 % was the choice when bridges cost 2 calls and no
    /// direct connection was made).
    fn default() -> Self {
        Interleave::Balanced { percent: 10 }
    }
}

/// q-RRT-Connect settings.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QconnectConfig {
    /// Most nodes in each tree (a bridge adds one to each, a direct connection one to the
    /// start tree); the run ends `tree_full` when a
    /// tree fills first.
    pub nodes: usize,
    /// Nearest-node metric.
    pub metric: Metric,
    /// Longest grow step (`f32::INFINITY`: none); bridges are not steered.
    pub range: f32,
    /// How `k` is chosen.
    pub search: Search,
    /// When bridge rounds run.
    pub interleave: Interleave,
    /// Direct classical connection attempts (one call each): start to goal before the first
    /// round, and from every node a grow round adds to the other tree's nearest node.
    pub direct: bool,
    /// Rounds (`databases`) and oracle calls (a hard bound: no round starts whose iterates
    /// and check would cross it).
    pub budget: Budget,
}

/// The counters of each kind of round.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QconnectStats {
    /// Rounds that grew the start tree.
    pub grow_start: KindStats,
    /// Rounds that grew the goal tree.
    pub grow_goal: KindStats,
    /// Bridge rounds.
    pub bridge: KindStats,
    /// Direct classical connection attempts.
    pub direct: DirectStats,
    /// Parallel depth (Pq-RRT-Connect, [`Qconnect::with_workers`]): the calls on the longest
    /// worker's path, summed over rounds; with one worker, the calls.
    pub parallel_depth: u64,
}

/// Counters of q-RRT-Connect's direct classical connection attempts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DirectStats {
    /// Attempts made (one oracle call each).
    pub attempts: u64,
    /// Attempts that joined the trees (at most one: it ends the plan).
    pub found: u64,
}

/// q-RRT-Connect as an [`Incremental`] planner: one step is one round (a bridge round, or a
/// grow round of the tree whose turn it is). `SHARED` is Pq-RRT-Connect's
/// ([`Qconnect::with_workers`]); without it the workers' code is not compiled in, so firmware
/// that runs q-RRT-Connect pays nothing for it.
#[derive(Debug)]
pub struct Qconnect<'a, O: ?Sized, A: ?Sized, B: ?Sized, const SHARED: bool = false> {
    oracle: &'a mut O,
    start_tree: &'a mut A,
    goal_tree: &'a mut B,
    cfg: QconnectConfig,
    amp: Amplifier<'a>,
    entries: Database<'a, BridgeEntry>,
    posteriors: &'a mut Posteriors,
    /// Its steps are rounds, against `budget.databases`.
    run: Run,
    kinds: QconnectStats,
    joint: Option<Connection>,
    last_bridge: bool,
    grows_since: u32,
    start_side: bool,
    /// Workers sharing each database ([`Qconnect::with_workers`]; 1: q-RRT-Connect).
    workers: usize,
    /// Parallel depth so far (workers > 1).
    depth: u64,
}

impl<'a, O, A, B> Qconnect<'a, O, A, B>
where
    O: Reachability + ?Sized,
    A: TreeStore + ?Sized,
    B: TreeStore + ?Sized,
{
    /// Check the inputs (the cap, two fresh trees whose roots are a valid start and goal, the
    /// range, the workspace) and set up the run.
    pub fn new(
        oracle: &'a mut O,
        cfg: &QconnectConfig,
        ws: GoalWorkspace<'a>,
        start_tree: &'a mut A,
        goal_tree: &'a mut B,
    ) -> Result<Self, BuildError> {
        let capacity = start_tree.capacity().min(goal_tree.capacity());
        let cfg = &QconnectConfig { nodes: resolve_nodes(cfg.nodes, capacity), ..*cfg };
        check_trees(oracle.grid(), cfg.nodes, cfg.range, &*start_tree, &*goal_tree)?;
        cfg.search.check()?;
        let Opened { amp, entries, posteriors } = ws.open()?;
        let n = amp.len();
        posteriors.grow_start.init(n);
        posteriors.grow_goal.init(n);
        posteriors.bridge.init(n);
        let (mut run, mut joint) = (Run::new(cfg.budget.databases, cfg.budget.oracle_calls), None);
        if start_tree.root() == goal_tree.root() {
            run = run.ended_as(Status::Complete);
            joint = Some(Connection { start_node: 0, goal_node: 0 });
        }
        Ok(Qconnect {
            oracle,
            start_tree,
            goal_tree,
            cfg: *cfg,
            amp,
            entries,
            posteriors,
            run,
            kinds: QconnectStats::default(),
            joint,
            last_bridge: false,
            grows_since: 0,
            start_side: true,
            workers: 1,
            depth: 0,
        })
    }

    /// Pq-RRT-Connect: `workers` workers (1 to
    /// [`crate::theory::workers::MAX_WORKERS`]) share every grow and bridge database. Each
    /// iterate costs `P (2j - 1)` calls and each distinct pick's check the queries it asked
    /// (see [`crate::planner::pqrrt`]); every passing grow pick joins its tree and makes its
    /// direct connection attempt (side by side, depth 1), and a passing bridge pick ends the
    /// plan. With one worker it is q-RRT-Connect, bit for bit.
    pub fn with_workers(self, workers: usize) -> Result<Qconnect<'a, O, A, B, true>, BuildError> {
        crate::planner::pqrrt::check_workers(workers)?;
        if workers > 1 && self.cfg.search == Search::Bbht {
            return Err(crate::planner::ConfigError::StrategyNotParallel.into());
        }
        let Qconnect {
            oracle,
            start_tree,
            goal_tree,
            cfg,
            amp,
            entries,
            posteriors,
            run,
            kinds,
            joint,
            last_bridge,
            grows_since,
            start_side,
            depth,
            ..
        } = self;
        Ok(Qconnect {
            oracle,
            start_tree,
            goal_tree,
            cfg,
            amp,
            entries,
            posteriors,
            run,
            kinds,
            joint,
            last_bridge,
            grows_since,
            start_side,
            workers,
            depth,
        })
    }
}

impl<O, A, B, const SHARED: bool> Qconnect<'_, O, A, B, SHARED>
where
    O: Reachability + ?Sized,
    A: TreeStore + ?Sized,
    B: TreeStore + ?Sized,
{
    /// The run's result so far.
    fn output(&self) -> (PlanStats, QconnectStats, Option<Connection>) {
        let depth = if self.workers > 1 { self.depth } else { self.run.stats.oracle_calls };
        (self.run.stats, QconnectStats { parallel_depth: depth, ..self.kinds }, self.joint)
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<(PlanStats, QconnectStats, Option<Connection>)> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

impl<O, A, B, const SHARED: bool> Incremental for Qconnect<'_, O, A, B, SHARED>
where
    O: Reachability + ?Sized,
    A: TreeStore + ?Sized,
    B: TreeStore + ?Sized,
{
    type Output = (PlanStats, QconnectStats, Option<Connection>);

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<Self::Output>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        if self.start_tree.len() >= self.cfg.nodes || self.goal_tree.len() >= self.cfg.nodes {
            return Ok(self.end(Status::TreeFull));
        }
        let Qconnect {
            oracle,
            start_tree,
            goal_tree,
            cfg,
            amp,
            entries,
            posteriors,
            run,
            kinds,
            workers,
            depth,
            ..
        } = self;
        // Without SHARED the workers' branches below are dead code, and compiled out.
        let workers = if SHARED { *workers } else { 1 };
        let stats = &mut run.stats;
        let (oracle, start_tree, goal_tree) = (&mut **oracle, &mut **start_tree, &mut **goal_tree);
        if cfg.direct && stats.databases == 0 && kinds.direct.attempts == 0 {
            // RRT-Connect's first connection: the start straight to the goal.
            let budget = cfg.budget.oracle_calls;
            let attempts = kinds.direct.attempts;
            let found = direct(oracle, start_tree, goal_tree, 0, 0, budget, stats, kinds, rng)?;
            *depth += kinds.direct.attempts - attempts;
            if let Some(joint) = found {
                self.joint = Some(joint);
                return Ok(self.end(Status::Complete));
            }
        }
        let steering = Steering { goal_bias: 0.0, range: cfg.range };
        let n = amp.len();
        let (w, h) = (oracle.grid().width(), oracle.grid().height());
        let budget = cfg.budget.oracle_calls;
        let bridge = !self.last_bridge
            && match cfg.interleave {
                Interleave::Balanced { percent } => {
                    let grow = kinds.grow_start.calls + kinds.grow_goal.calls;
                    kinds.bridge.calls.saturating_mul(100) <= u64::from(percent).saturating_mul(grow)
                }
                Interleave::Every { grows } => self.grows_since >= grows.max(1) || stats.databases == 0,
            };
        if bridge {
            self.last_bridge = true;
            self.grows_since = 0;
            for e in entries.iter_mut() {
                let point = uniform_point(w, h, rng);
                let parent = start_tree.nearest(point, cfg.metric);
                let goal_parent = goal_tree.nearest(point, cfg.metric);
                *e = BridgeEntry { point, parent, goal_parent };
            }
            stats.samples += n as u64;
            let entries = &*entries;
            let legs = |e: &BridgeEntry| {
                (start_tree.node_or_root(e.parent), e.point, goal_tree.node_or_root(e.goal_parent))
            };
            // Each entry's first query is counted by the mask; its second, asked only when the
            // first passes, here.
            let mut second = 0u64;
            let m = amp.mark_each(stats, entries.iter(), |e| {
                let (a, t, b) = legs(e);
                if !oracle.reachable(a, t, rng)? {
                    return Ok(false);
                }
                second += 1;
                oracle.reachable(t, b, rng)
            })?;
            stats.oracle_evaluations += second;
            let post = &mut posteriors.bridge;
            let mut check = |i: usize, rng: &mut Rng| -> Result<(bool, u64), RunError> {
                let (a, t, b) = legs(entries.get(i));
                // The check asks the queries in order and stops at the first "no" (SPEC 6).
                if !oracle.check(a, t, rng)? {
                    return Ok((false, 1));
                }
                Ok((oracle.check(t, b, rng)?, 2))
            };
            let outcome = if workers > 1 {
                let kind = &mut kinds.bridge;
                match shared_round(
                    amp,
                    (n, m),
                    cfg.search,
                    post,
                    (2, workers),
                    budget,
                    stats,
                    kind,
                    depth,
                    rng,
                    check,
                )? {
                    Some(picks) => picks.passing().next().map_or(Outcome::Missed, Outcome::Found),
                    None => Outcome::OverBudget,
                }
            } else {
                round(amp, n, m, cfg.search, post, 2, budget, stats, &mut kinds.bridge, rng, &mut check)?
            };
            return match outcome {
                Outcome::Found(i) => {
                    let e = *entries.get(i);
                    let start_node = start_tree.push(e.point, e.parent)?;
                    let goal_node = goal_tree.push(e.point, e.goal_parent)?;
                    self.joint = Some(Connection { start_node, goal_node });
                    Ok(self.end(Status::Complete))
                }
                Outcome::Missed => Ok(Progress::Running),
                Outcome::OverBudget => Ok(self.end(Status::BudgetExhausted)),
            };
        }
        self.last_bridge = false;
        self.grows_since += 1;
        let forward = self.start_side;
        self.start_side = !self.start_side;
        if workers > 1 {
            let added = if forward {
                let (post, kind) = (&mut posteriors.grow_start, &mut kinds.grow_start);
                let shared = (workers, &mut *depth);
                grow_shared(
                    oracle, start_tree, true, entries, amp, steering, cfg, post, kind, shared, stats, rng,
                )?
            } else {
                let (post, kind) = (&mut posteriors.grow_goal, &mut kinds.grow_goal);
                let shared = (workers, &mut *depth);
                grow_shared(
                    oracle, goal_tree, false, entries, amp, steering, cfg, post, kind, shared, stats, rng,
                )?
            };
            let Some((first, count)) = added else { return Ok(self.end(Status::BudgetExhausted)) };
            if cfg.direct && count > 0 {
                // Each new node's connection to the other tree's nearest node, side by side.
                let attempts = kinds.direct.attempts;
                for x in first..first + count {
                    let (a, b) = if forward {
                        (x, usize::from(goal_tree.nearest(start_tree.node_or_root(x as u16), cfg.metric)))
                    } else {
                        (usize::from(start_tree.nearest(goal_tree.node_or_root(x as u16), cfg.metric)), x)
                    };
                    let budget = cfg.budget.oracle_calls;
                    if let Some(joint) =
                        direct(oracle, start_tree, goal_tree, a, b, budget, stats, kinds, rng)?
                    {
                        self.depth += 1;
                        self.joint = Some(joint);
                        return Ok(self.end(Status::Complete));
                    }
                }
                *depth += u64::from(kinds.direct.attempts > attempts);
            }
            return Ok(Progress::Running);
        }
        let outcome = if forward {
            let (post, kind) = (&mut posteriors.grow_start, &mut kinds.grow_start);
            grow_round(oracle, start_tree, true, entries, amp, steering, cfg, post, kind, stats, rng)?
        } else {
            let (post, kind) = (&mut posteriors.grow_goal, &mut kinds.grow_goal);
            grow_round(oracle, goal_tree, false, entries, amp, steering, cfg, post, kind, stats, rng)?
        };
        match outcome {
            Outcome::OverBudget => return Ok(self.end(Status::BudgetExhausted)),
            Outcome::Found(_) if cfg.direct => {
                // RRT-Connect's connection: the new node to the other tree's nearest node.
                let (a, b) = if forward {
                    let x = start_tree.len().saturating_sub(1);
                    (x, usize::from(goal_tree.nearest(start_tree.node_or_root(x as u16), cfg.metric)))
                } else {
                    let y = goal_tree.len().saturating_sub(1);
                    (usize::from(start_tree.nearest(goal_tree.node_or_root(y as u16), cfg.metric)), y)
                };
                let budget = cfg.budget.oracle_calls;
                if let Some(joint) = direct(oracle, start_tree, goal_tree, a, b, budget, stats, kinds, rng)? {
                    self.joint = Some(joint);
                    return Ok(self.end(Status::Complete));
                }
            }
            Outcome::Found(_) | Outcome::Missed => {}
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> (PlanStats, QconnectStats, Option<Connection>) {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Plan from `start_tree`'s root to `goal_tree`'s root (the exact goal): [`drive`] over
/// [`Qconnect`]. Both trees must hold only their roots. Returns the counters, those of each
/// kind of round, and the [`Connection`] when the trees met. Input errors come before any
/// work; a full tree is [`Status::TreeFull`], a spent budget (or `keep_going` returning
/// false before a round) [`Status::BudgetExhausted`], both with the partial trees.
pub fn plan<O, A, B, F>(
    oracle: &mut O,
    cfg: &QconnectConfig,
    ws: GoalWorkspace<'_>,
    start_tree: &mut A,
    goal_tree: &mut B,
    rng: &mut Rng,
    keep_going: F,
) -> Result<(PlanStats, QconnectStats, Option<Connection>), PlanError>
where
    O: Reachability + ?Sized,
    A: TreeStore + ?Sized,
    B: TreeStore + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    Ok(drive(Qconnect::new(oracle, cfg, ws, start_tree, goal_tree)?, rng, keep_going)?)
}
