//! q-RRT-Connect over a [`Space`]: a start tree and a goal tree, grown in turn by amplified
//! rounds (`grow_round`: `N` uniform draws steered to at most `range` from their nearest
//! node, marked when the edge is valid in the tree's direction), and after each round that
//! adds a node, RRT-Connect's classical connection of the other tree toward it (steps of at
//! most `range`, one call each, until it is reached or a step fails).
//!
//! A goal-tree entry of a space whose motion check does not decide its first state is a
//! two-query entry (the child's state check, then the motion), so its iterates cost 3 calls
//! and its final check 1 or 2 (SPEC 6). The lattice planners' bridge rounds
//! ([`crate::planner::qconnect`]) are not built here: the classical connection plays their
//! part, as in RRT-Connect.

use crate::planner::adaptive::Posterior;
use crate::planner::connect::Connection;
use crate::planner::connect::Step;
use crate::planner::qround::{KindStats, Posteriors};
use crate::planner::{resolve_nodes, ConfigError, PlanError, PlanStats, Run, RunError, Status};
use crate::rng::Rng;
use crate::space::planners::connect::{connect_other, settle};
use crate::space::planners::qrrt::{grow_round, Opened, RoundEnd, SpaceWorkspace};
use crate::space::planners::{check_ends, SpaceConfig};
use crate::space::{Space, SpaceTree};

/// The counters of q-RRT-Connect's rounds over a space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SpaceQconnectStats {
    /// Rounds that grew the start tree.
    pub grow_start: KindStats,
    /// Rounds that grew the goal tree.
    pub grow_goal: KindStats,
    /// Calls of the classical connection steps.
    pub connect_calls: u64,
}

/// The tree a round grows (a start tree when `forward`) and the one that connects to it.
struct Sides<'t, 'x, 'y, S> {
    tree: &'t mut SpaceTree<'x, S>,
    other: &'t mut SpaceTree<'y, S>,
    forward: bool,
}

/// One round: an amplified grow round of `sides.tree` (with its side's posterior and
/// counters), then, when it added a node, the classical connection of `sides.other` toward
/// it (its calls added to `qs.connect_calls`).
#[allow(clippy::too_many_arguments)]
fn quantum_iteration<Sp: Space + ?Sized>(
    space: &mut Sp,
    sides: Sides<'_, '_, '_, Sp::State>,
    nodes: usize,
    cfg: &SpaceConfig<Sp::State>,
    ws: &mut Opened<'_, Sp::State>,
    posteriors: &mut Posteriors,
    qs: &mut SpaceQconnectStats,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<Step, RunError> {
    let Sides { tree, other, forward } = sides;
    let (post, kind): (&mut Posterior, &mut KindStats) = if forward {
        (&mut posteriors.grow_start, &mut qs.grow_start)
    } else {
        (&mut posteriors.grow_goal, &mut qs.grow_goal)
    };
    if tree.len() >= nodes {
        return Ok(Step::Full);
    }
    let max = cfg.budget.oracle_calls;
    let end = grow_round(space, tree, forward, None, cfg.range, ws, cfg.search, post, max, stats, kind, rng)?;
    Ok(match end {
        RoundEnd::Added(added) => {
            let target = tree.node(added);
            let before = stats.oracle_calls;
            let step =
                connect_other(space, other, !forward, added, &target, nodes, cfg.range, max, stats, rng)?;
            qs.connect_calls += stats.oracle_calls - before;
            step
        }
        RoundEnd::Missed => Step::Continue,
        RoundEnd::OverBudget => Step::Budget,
        RoundEnd::Full => Step::Full,
    })
}

/// Plan from `start_tree`'s root to `goal_tree`'s root (both holding only their roots).
/// At most `budget.databases` rounds; no round starts whose iterates and check would cross
/// `budget.oracle_calls`, and no connection step starts at it. `keep_going` is asked before
/// each round.
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceConfig<Sp::State>,
    start_tree: &mut SpaceTree<'_, Sp::State>,
    goal_tree: &mut SpaceTree<'_, Sp::State>,
    ws: SpaceWorkspace<'_, Sp::State>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, Option<Connection>, SpaceQconnectStats), PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    cfg.check()?;
    if start_tree.len() != 1 || goal_tree.len() != 1 {
        return Err(ConfigError::TreeNotFresh.into());
    }
    let capacity = start_tree.capacity().min(goal_tree.capacity());
    let nodes = resolve_nodes(cfg.nodes, capacity).min(capacity);
    let (mut ws, posteriors) = ws.open()?;
    let mut run = Run::new(cfg.budget.databases, cfg.budget.oracle_calls);
    let mut qs = SpaceQconnectStats::default();
    let (start, goal) = (start_tree.node(0), goal_tree.node(0));
    check_ends(space, &start, Some(&goal), &mut run.stats, rng)?;
    if space.same(&start, &goal) {
        run.end(Status::Complete);
        return Ok((run.stats, Some(Connection { start_node: 0, goal_node: 0 }), qs));
    }
    let mut start_side = true;
    for _ in 0..run.max_steps() {
        if !run.spent() && !keep_going(&run.stats) {
            break;
        }
        if !run.begin() {
            return Ok((run.stats, None, qs));
        }
        let step = if start_side {
            let sides = Sides { tree: &mut *start_tree, other: &mut *goal_tree, forward: true };
            quantum_iteration(space, sides, nodes, cfg, &mut ws, posteriors, &mut qs, &mut run.stats, rng)?
        } else {
            let sides = Sides { tree: &mut *goal_tree, other: &mut *start_tree, forward: false };
            quantum_iteration(space, sides, nodes, cfg, &mut ws, posteriors, &mut qs, &mut run.stats, rng)?
        };
        if let Some(joint) = settle(step, start_side, &mut run) {
            return Ok((run.stats, joint, qs));
        }
        start_side = !start_side;
    }
    run.stop();
    Ok((run.stats, None, qs))
}
