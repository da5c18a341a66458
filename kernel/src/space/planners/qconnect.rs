//! q-RRT-Connect over a [`Space`]: the lattice planner's algorithm ([`crate::planner::qconnect`])
//! on any space, with SPEC 6 and 8's accounting.
//!
//! * **Grow round** of one tree (`grow_round`): `N` uniform draws steered to at most `range`
//!   from their nearest node, marked when the edge is valid in the tree's direction. A
//!   goal-tree entry of a space whose motion check does not decide its first state is a
//!   two-query entry (the child's state check, then the motion): 3 calls an iterate, and a
//!   final check of 1 or 2.
//! * **Bridge round**: `N` uniform draws `t`, each with its nearest start-tree node `a` and its
//!   nearest goal-tree node `b`, not steered. An entry is marked when the motions `a -> t` and
//!   `t -> b` are both valid: a two-query oracle, so 3 calls an iterate and a final check of 1
//!   or 2 (it stops at the first "no"). `t` is valid once `a -> t` is, so the second query
//!   needs no state check. A found bridge joins `t` to both trees and ends the plan.
//! * **Direct connections** ([`QconnectRounds::direct`]): RRT-Connect's classical connection
//!   attempts, one motion check each: the start to the goal before the first round, and after
//!   every grow round that adds a node, that node to the other tree's nearest node (`x -> b`
//!   for a new start-tree node `x`, `a -> y` for a new goal-tree node `y`).
//! * **Interleaving** ([`Interleave`]): grow rounds alternate between the trees; bridge rounds
//!   come in between, by the call-balanced rule or on a fixed period.
//!
//! One [`Incremental::step`] is one round; [`plan`] drives the steps.

use crate::planner::adaptive::Posterior;
use crate::planner::connect::{Connection, Step};
use crate::planner::qround::{round, KindStats, Outcome, Posteriors, Search};
use crate::planner::{
    drive, resolve_nodes, ConfigError, Incremental, PlanError, PlanStats, Progress, Run, RunError, Status,
};
use crate::rng::Rng;
use crate::space::planners::connect::connect_other;
use crate::space::planners::qrrt::{grow_round, Opened, RoundEnd, SpaceWorkspace};
use crate::space::planners::{check_ends, SpaceConfig};
use crate::space::{Space, SpaceTree};

pub use crate::planner::qconnect::{DirectStats, Interleave};

/// q-RRT-Connect's own settings beside [`SpaceConfig`]: when bridge rounds run and whether
/// direct classical connections are attempted. The default is the lattice planner's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QconnectRounds {
    /// When bridge rounds run.
    pub interleave: Interleave,
    /// Direct classical connection attempts (one call each): the start to the goal, then
    /// each new node to the other tree's nearest node.
    pub direct: bool,
    /// With `direct`, RRT-Connect's greedy connection in place of each new node's single
    /// attempt: the other tree steps toward the new node, at most `range` and one call a
    /// step, each step a node, until it reaches it or a step fails.
    pub greedy: bool,
}

impl Default for QconnectRounds {
    /// [`Interleave::default`] and direct connections on, as on the lattice.
    fn default() -> Self {
        QconnectRounds { interleave: Interleave::default(), direct: true, greedy: false }
    }
}

/// The counters of q-RRT-Connect's rounds over a space, by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpaceQconnectStats {
    /// Rounds that grew the start tree.
    pub grow_start: KindStats,
    /// Rounds that grew the goal tree.
    pub grow_goal: KindStats,
    /// Bridge rounds.
    pub bridge: KindStats,
    /// Direct classical connection attempts.
    pub direct: DirectStats,
    /// Calls of the greedy connections' steps ([`QconnectRounds::greedy`]).
    pub greedy_calls: u64,
}

/// q-RRT-Connect over a space as an [`Incremental`] planner: one step is one round (a bridge
/// round, or a grow round of the tree whose turn it is, with its direct connection).
pub struct SpaceQconnect<'a, 'x, 'y, Sp: Space + ?Sized> {
    space: &'a mut Sp,
    cfg: SpaceConfig<Sp::State>,
    rounds: QconnectRounds,
    start_tree: &'a mut SpaceTree<'x, Sp::State>,
    goal_tree: &'a mut SpaceTree<'y, Sp::State>,
    ws: Opened<'a, Sp::State>,
    posteriors: &'a mut Posteriors,
    nodes: usize,
    /// Its steps are rounds, against `budget.databases`.
    run: Run,
    kinds: SpaceQconnectStats,
    joint: Option<Connection>,
    last_bridge: bool,
    grows_since: u32,
    start_side: bool,
}

impl<'a, 'x, 'y, Sp: Space + ?Sized> SpaceQconnect<'a, 'x, 'y, Sp> {
    /// Check the inputs (the config, two fresh trees, the workspace) and the start and goal
    /// states (one counted state check each, as OMPL's planners check theirs), and set up
    /// the run. A start equal to the goal is a complete run of no round.
    pub fn new(
        space: &'a mut Sp,
        cfg: &SpaceConfig<Sp::State>,
        rounds: QconnectRounds,
        start_tree: &'a mut SpaceTree<'x, Sp::State>,
        goal_tree: &'a mut SpaceTree<'y, Sp::State>,
        ws: SpaceWorkspace<'a, Sp::State>,
        rng: &mut Rng,
    ) -> Result<Self, PlanError> {
        cfg.check()?;
        if start_tree.len() != 1 || goal_tree.len() != 1 {
            return Err(ConfigError::TreeNotFresh.into());
        }
        let capacity = start_tree.capacity().min(goal_tree.capacity());
        let nodes = resolve_nodes(cfg.nodes, capacity).min(capacity);
        let (ws, posteriors) = ws.open()?;
        let mut run = Run::new(cfg.budget.databases, cfg.budget.oracle_calls);
        let (start, goal) = (start_tree.node(0), goal_tree.node(0));
        check_ends(&mut *space, &start, Some(&goal), &mut run.stats, rng)?;
        let mut joint = None;
        if space.same(&start, &goal) {
            run.end(Status::Complete);
            joint = Some(Connection { start_node: 0, goal_node: 0 });
        }
        Ok(SpaceQconnect {
            space,
            cfg: *cfg,
            rounds,
            start_tree,
            goal_tree,
            ws,
            posteriors,
            nodes,
            run,
            kinds: SpaceQconnectStats::default(),
            joint,
            last_bridge: false,
            grows_since: 0,
            start_side: true,
        })
    }

    /// The run's result so far.
    fn output(&self) -> (PlanStats, Option<Connection>, SpaceQconnectStats) {
        (self.run.stats, self.joint, self.kinds)
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<(PlanStats, Option<Connection>, SpaceQconnectStats)> {
        self.run.end(status);
        Progress::Done(self.output())
    }

    /// End the run complete at `joint`.
    fn joined(&mut self, joint: Connection) -> Progress<(PlanStats, Option<Connection>, SpaceQconnectStats)> {
        self.joint = Some(joint);
        self.end(Status::Complete)
    }

    /// Whether this round is a bridge round (never two in a row; the first round is one
    /// under both rules).
    fn bridge_turn(&self) -> bool {
        if self.last_bridge {
            return false;
        }
        let k = &self.kinds;
        match self.rounds.interleave {
            Interleave::Balanced { percent } => {
                let grow = k.grow_start.calls + k.grow_goal.calls;
                k.bridge.calls.saturating_mul(100) <= u64::from(percent).saturating_mul(grow)
            }
            Interleave::Every { grows } => self.grows_since >= grows.max(1) || self.run.stats.databases == 0,
        }
    }
}

/// One direct classical connection attempt from start-tree node `a` to goal-tree node `b`:
/// the motion `a -> b` at one call, made when the call fits `max_calls` and the start tree has
/// room. A passing attempt adds `b`'s state to the start tree as `a`'s child, and the trees
/// meet there; equal states meet at no call.
#[allow(clippy::too_many_arguments)]
fn direct<Sp: Space + ?Sized>(
    space: &mut Sp,
    start_tree: &mut SpaceTree<'_, Sp::State>,
    goal_tree: &SpaceTree<'_, Sp::State>,
    (a, b): (u16, u16),
    max_calls: u64,
    stats: &mut PlanStats,
    counts: &mut DirectStats,
    rng: &mut Rng,
) -> Result<Option<Connection>, RunError> {
    if stats.oracle_calls >= max_calls || start_tree.is_full() {
        return Ok(None);
    }
    let (from, to) = (start_tree.node(a), goal_tree.node(b));
    if space.same(&from, &to) {
        return Ok(Some(Connection { start_node: a, goal_node: b }));
    }
    stats.oracle_calls += 1;
    counts.attempts += 1;
    if !space.check_motion(&from, &to, rng)? {
        return Ok(None);
    }
    counts.found += 1;
    let start_node = start_tree.push_keyed(&*space, to, a)?;
    Ok(Some(Connection { start_node, goal_node: b }))
}

/// One bridge round between the trees (see the module's text): the round's [`Outcome`]. The
/// caller joins a found entry to both trees.
#[allow(clippy::too_many_arguments)]
fn bridge_round<Sp: Space + ?Sized>(
    space: &mut Sp,
    start_tree: &mut SpaceTree<'_, Sp::State>,
    goal_tree: &mut SpaceTree<'_, Sp::State>,
    ws: &mut Opened<'_, Sp::State>,
    (search, posterior, max_calls): (Search, &mut Posterior, u64),
    stats: &mut PlanStats,
    kind: &mut KindStats,
    rng: &mut Rng,
) -> Result<Outcome, RunError> {
    for e in ws.db.iter_mut() {
        let t = space.sample(rng);
        e.parent = start_tree.nearest(&*space, &t);
        e.state = t;
    }
    stats.samples += ws.n as u64;
    let (a_tree, b_tree) = (&*start_tree, &*goal_tree);
    // Each entry's first query is counted by the mask; its second, asked only when the first
    // passes, here.
    let mut second = 0u64;
    let m = ws.amp.mark_each(stats, ws.db.iter(), |e| {
        if !space.check_motion(&a_tree.node(e.parent), &e.state, rng)? {
            return Ok(false);
        }
        second += 1;
        let b = b_tree.node(b_tree.nearest(&*space, &e.state));
        space.check_motion(&e.state, &b, rng)
    })?;
    stats.oracle_evaluations += second;
    let db = &ws.db;
    round(&mut ws.amp, ws.n, m, search, posterior, 2, max_calls, stats, kind, rng, |i, rng| {
        let e = db.get(i);
        // The check asks the queries in order and stops at the first "no" (SPEC 6).
        if !space.check_motion(&a_tree.node(e.parent), &e.state, rng)? {
            return Ok((false, 1));
        }
        let b = b_tree.node(b_tree.nearest(&*space, &e.state));
        Ok((space.check_motion(&e.state, &b, rng)?, 2))
    })
}

impl<Sp: Space + ?Sized> Incremental for SpaceQconnect<'_, '_, '_, Sp> {
    type Output = (PlanStats, Option<Connection>, SpaceQconnectStats);

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<Self::Output>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        if self.start_tree.len() >= self.nodes || self.goal_tree.len() >= self.nodes {
            return Ok(self.end(Status::TreeFull));
        }
        let max = self.cfg.budget.oracle_calls;
        if self.rounds.direct && self.run.stats.databases == 0 && self.kinds.direct.attempts == 0 {
            // RRT-Connect's first connection: the start straight to the goal.
            let SpaceQconnect { space, start_tree, goal_tree, run, kinds, .. } = self;
            let found = direct(
                &mut **space,
                start_tree,
                goal_tree,
                (0, 0),
                max,
                &mut run.stats,
                &mut kinds.direct,
                rng,
            )?;
            if let Some(joint) = found {
                return Ok(self.joined(joint));
            }
        }
        let search = self.cfg.search;
        if self.bridge_turn() {
            self.last_bridge = true;
            self.grows_since = 0;
            let SpaceQconnect { space, start_tree, goal_tree, ws, posteriors, run, kinds, .. } = self;
            let how = (search, &mut posteriors.bridge, max);
            let outcome = bridge_round(
                &mut **space,
                start_tree,
                goal_tree,
                ws,
                how,
                &mut run.stats,
                &mut kinds.bridge,
                rng,
            )?;
            return Ok(match outcome {
                Outcome::Found(i) => {
                    let e = *self.ws.db.get(i);
                    let b = self.goal_tree.nearest(&*self.space, &e.state);
                    let start_node = self.start_tree.push_keyed(&*self.space, e.state, e.parent)?;
                    let goal_node = self.goal_tree.push_keyed(&*self.space, e.state, b)?;
                    self.joined(Connection { start_node, goal_node })
                }
                Outcome::Missed => Progress::Running,
                Outcome::OverBudget => self.end(Status::BudgetExhausted),
            });
        }
        self.last_bridge = false;
        self.grows_since = self.grows_since.saturating_add(1);
        let forward = self.start_side;
        self.start_side = !forward;
        let SpaceQconnect {
            space,
            start_tree,
            goal_tree,
            ws,
            posteriors,
            run,
            kinds,
            cfg,
            rounds,
            nodes,
            ..
        } = self;
        let space = &mut **space;
        let (post, kind) = if forward {
            (&mut posteriors.grow_start, &mut kinds.grow_start)
        } else {
            (&mut posteriors.grow_goal, &mut kinds.grow_goal)
        };
        let end = if forward {
            grow_round(
                space,
                start_tree,
                true,
                None,
                cfg.range,
                ws,
                search,
                post,
                max,
                &mut run.stats,
                kind,
                rng,
            )?
        } else {
            grow_round(
                space,
                goal_tree,
                false,
                None,
                cfg.range,
                ws,
                search,
                post,
                max,
                &mut run.stats,
                kind,
                rng,
            )?
        };
        let added = match end {
            RoundEnd::Added(added) => added,
            RoundEnd::Missed => return Ok(Progress::Running),
            RoundEnd::OverBudget => return Ok(self.end(Status::BudgetExhausted)),
            RoundEnd::Full => return Ok(self.end(Status::TreeFull)),
        };
        if !rounds.direct {
            return Ok(Progress::Running);
        }
        if rounds.greedy {
            let before = run.stats.oracle_calls;
            let (n, range, stats) = (*nodes, cfg.range, &mut run.stats);
            let step = if forward {
                let target = start_tree.node(added);
                connect_other(space, goal_tree, false, added, &target, n, range, max, stats, rng)?
            } else {
                let target = goal_tree.node(added);
                connect_other(space, start_tree, true, added, &target, n, range, max, stats, rng)?
            };
            kinds.greedy_calls += run.stats.oracle_calls - before;
            return Ok(match step {
                Step::Continue => Progress::Running,
                Step::Joined(a, b) => {
                    let (start_node, goal_node) = if forward { (a, b) } else { (b, a) };
                    self.joined(Connection { start_node, goal_node })
                }
                Step::Full => self.end(Status::TreeFull),
                Step::Budget => self.end(Status::BudgetExhausted),
            });
        }
        // RRT-Connect's connection: the new node to the other tree's nearest node.
        let ends = if forward {
            (added, goal_tree.nearest(&*space, &start_tree.node(added)))
        } else {
            (start_tree.nearest(&*space, &goal_tree.node(added)), added)
        };
        let found = direct(space, start_tree, goal_tree, ends, max, &mut run.stats, &mut kinds.direct, rng)?;
        Ok(match found {
            Some(joint) => self.joined(joint),
            None => Progress::Running,
        })
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> Self::Output {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Plan from `start_tree`'s root to `goal_tree`'s root (both holding only their roots):
/// [`drive`] over [`SpaceQconnect`]. At most `budget.databases` rounds; no round starts whose
/// iterates and check would cross `budget.oracle_calls`, and no direct attempt at it.
/// `keep_going` is asked before each round.
#[allow(clippy::too_many_arguments)]
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceConfig<Sp::State>,
    rounds: QconnectRounds,
    start_tree: &mut SpaceTree<'_, Sp::State>,
    goal_tree: &mut SpaceTree<'_, Sp::State>,
    ws: SpaceWorkspace<'_, Sp::State>,
    rng: &mut Rng,
    keep_going: F,
) -> Result<(PlanStats, Option<Connection>, SpaceQconnectStats), PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    let planner = SpaceQconnect::new(space, cfg, rounds, start_tree, goal_tree, ws, rng)?;
    Ok(drive(planner, rng, keep_going)?)
}
