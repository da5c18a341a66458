//! RRT over a [`Space`] as OMPL's `RRT` runs it: a draw (the goal with probability
//! `goal_bias`, else uniform), its nearest node, a step of at most `range` toward it, one
//! motion check, and the new node joins. With a goal the plan is complete when the exact goal
//! joins the tree (OMPL's `GoalState` with its default threshold); without one, when the tree
//! holds `nodes` nodes.

use crate::planner::{resolve_nodes, PlanError, PlanStats, Run, Status};
use crate::rng::Rng;
use crate::space::planners::{check_ends, SpaceConfig};
use crate::space::{Space, SpaceTree};

/// Grow `tree` (holding only the start) with RRT. `keep_going` is asked before each sample
/// (a host's time limit; false ends the run as [`Status::BudgetExhausted`]). At most
/// `budget.samples` samples; none starts at `budget.oracle_calls` calls.
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceConfig<Sp::State>,
    tree: &mut SpaceTree<'_, Sp::State>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<PlanStats, PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    cfg.check()?;
    let nodes = resolve_nodes(cfg.nodes, tree.capacity()).min(tree.capacity());
    let mut run = Run::new(cfg.budget.samples, cfg.budget.oracle_calls);
    let start = tree.node(0);
    check_ends(space, &start, cfg.goal.as_ref(), &mut run.stats, rng)?;
    if cfg.goal.is_none() && tree.len() >= nodes {
        run.end(Status::Complete);
        return Ok(run.stats);
    }
    for _ in 0..run.max_steps() {
        if !run.spent() && !keep_going(&run.stats) {
            break;
        }
        if !run.begin() {
            return Ok(run.stats);
        }
        let target = match cfg.goal {
            Some(g) if cfg.goal_bias > 0.0 && rng.chance(cfg.goal_bias) => g,
            _ => space.sample(rng),
        };
        let near = tree.nearest(&*space, &target);
        let from = tree.node(near);
        let to = space.steer(&from, &target, cfg.range);
        let stats = &mut run.stats;
        stats.samples += 1;
        stats.oracle_calls += 1;
        if !space.check_motion(&from, &to, rng).map_err(crate::planner::RunError::from)? {
            continue;
        }
        if tree.is_full() {
            run.end(Status::TreeFull);
            return Ok(run.stats);
        }
        let index = tree.push_keyed(&*space, to, near).map_err(crate::planner::RunError::from)?;
        if let Some(g) = &cfg.goal {
            if space.same(&to, g) {
                run.stats.goal_node = Some(index);
                run.end(Status::Complete);
                return Ok(run.stats);
            }
        } else if tree.len() >= nodes {
            run.end(Status::Complete);
            return Ok(run.stats);
        }
    }
    run.stop();
    Ok(run.stats)
}
