//! RRT-Connect over a [`Space`] as OMPL's `RRTConnect` runs it: each iteration grows one tree
//! toward a uniform draw (one step of at most `range`), then grows the other tree greedily
//! toward the new node until it reaches it or a step fails, and the trees swap roles.
//!
//! A start-tree edge is checked parent to child; a goal-tree edge child to parent, after a
//! state check of the child where the space's motion check does not decide it (OMPL's
//! `isValid(dstate) && checkMotion(dstate, nmotion)`). When the connection reaches the new
//! node, that state is in both trees: the path is the start tree's path to it, then the goal
//! tree's from it to the goal.

use crate::planner::connect::{Connection, Step};
use crate::planner::{resolve_nodes, ConfigError, PlanError, PlanStats, Run, RunError, Status};
use crate::rng::Rng;
use crate::space::planners::{check_ends, grow, Grow, SpaceConfig};
use crate::space::{Space, SpaceTree};

/// Grow `other` greedily toward `target` (node `added` of the tree that extended) until it
/// is reached, a step fails, `other` fills or the budget is spent; each advance adds a node,
/// so `nodes` bounds the loop.
#[allow(clippy::too_many_arguments)]
pub(crate) fn connect_other<Sp: Space + ?Sized>(
    space: &mut Sp,
    other: &mut SpaceTree<'_, Sp::State>,
    forward: bool,
    added: u16,
    target: &Sp::State,
    nodes: usize,
    range: f32,
    max_calls: u64,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<Step, RunError> {
    for _ in 0..nodes {
        if other.len() >= nodes {
            return Ok(Step::Full);
        }
        if stats.oracle_calls >= max_calls {
            return Ok(Step::Budget);
        }
        match grow(space, other, forward, target, range, stats, rng)? {
            (Grow::Trapped, _) => return Ok(Step::Continue),
            (Grow::Advanced, _) => {}
            (Grow::Reached(j), _) => return Ok(Step::Joined(added, j)),
        }
    }
    Ok(Step::Full)
}

/// End the run on `step` (the trees met, a tree is full, the budget is spent): `Some` with
/// the connection, in start-tree/goal-tree order, when it ended; `None` to go on. Shared by
/// RRT-Connect and q-RRT-Connect over a space.
pub(crate) fn settle(step: Step, start_side: bool, run: &mut Run) -> Option<Option<Connection>> {
    let (status, joint) = match step {
        Step::Continue => return None,
        Step::Joined(a, b) => {
            let (start_node, goal_node) = if start_side { (a, b) } else { (b, a) };
            (Status::Complete, Some(Connection { start_node, goal_node }))
        }
        Step::Full => (Status::TreeFull, None),
        Step::Budget => (Status::BudgetExhausted, None),
    };
    run.end(status);
    Some(joint)
}

/// One iteration: extend `tree` (a start tree when `forward`) toward `r`, then connect
/// `other` to the new node.
#[allow(clippy::too_many_arguments)]
fn extend_then_connect<Sp: Space + ?Sized>(
    space: &mut Sp,
    tree: &mut SpaceTree<'_, Sp::State>,
    other: &mut SpaceTree<'_, Sp::State>,
    forward: bool,
    r: &Sp::State,
    nodes: usize,
    cfg: &SpaceConfig<Sp::State>,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<Step, RunError> {
    if tree.len() >= nodes {
        return Ok(Step::Full);
    }
    match grow(space, tree, forward, r, cfg.range, stats, rng)? {
        (Grow::Trapped, _) => Ok(Step::Continue),
        (_, added) => {
            let target = tree.node(added);
            let max = cfg.budget.oracle_calls;
            connect_other(space, other, !forward, added, &target, nodes, cfg.range, max, stats, rng)
        }
    }
}

/// Plan from `start_tree`'s root to `goal_tree`'s root (`cfg.goal` is not read; the goal bias
/// neither: RRTConnect has none). Both trees must hold only their roots. Returns the
/// counters and, when the trees met, where. `keep_going` is asked before each iteration.
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceConfig<Sp::State>,
    start_tree: &mut SpaceTree<'_, Sp::State>,
    goal_tree: &mut SpaceTree<'_, Sp::State>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, Option<Connection>), PlanError>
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
    let mut run = Run::new(cfg.budget.samples, cfg.budget.oracle_calls);
    let (start, goal) = (start_tree.node(0), goal_tree.node(0));
    check_ends(space, &start, Some(&goal), &mut run.stats, rng)?;
    if space.same(&start, &goal) {
        run.end(Status::Complete);
        return Ok((run.stats, Some(Connection { start_node: 0, goal_node: 0 })));
    }
    let mut start_side = true;
    for _ in 0..run.max_steps() {
        if !run.spent() && !keep_going(&run.stats) {
            break;
        }
        if !run.begin() {
            return Ok((run.stats, None));
        }
        let r = space.sample(rng);
        run.stats.samples += 1;
        let step = if start_side {
            extend_then_connect(space, start_tree, goal_tree, true, &r, nodes, cfg, &mut run.stats, rng)?
        } else {
            extend_then_connect(space, goal_tree, start_tree, false, &r, nodes, cfg, &mut run.stats, rng)?
        };
        if let Some(joint) = settle(step, start_side, &mut run) {
            return Ok((run.stats, joint));
        }
        start_side = !start_side;
    }
    run.stop();
    Ok((run.stats, None))
}
