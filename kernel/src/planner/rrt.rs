//! Classical RRT, the paper's baseline (section V-B): sample a point, take its nearest node,
//! one oracle call, admit the point if reachable. With [`Steering`] it is RRT as OMPL runs it
//! (SPEC 6): goal bias and range.

use super::candidate::Sampling;
use super::steer::Steering;
use super::tree::{Metric, TreeStore};
use super::{admit, check_tree_plan, Budget, Goal, PlanError, PlanStats, Status};
use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::rng::Rng;

/// Classical RRT settings.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RrtConfig {
    /// Stop when the tree has this many nodes (the paper's experiments use 11).
    pub nodes: usize,
    /// Nearest-parent metric.
    pub metric: Metric,
    /// Candidate sampling.
    pub sampling: Sampling,
    /// Goal bias and range (SPEC 6); [`Steering::NONE`] is the paper's RRT.
    pub steering: Steering,
    /// Optional goal (then `nodes` only caps the tree).
    pub goal: Option<Goal>,
    /// Budget (samples and oracle calls).
    pub budget: Budget,
}

impl RrtConfig {
    /// The paper's baseline (section V-B): an 11-node tree, Euclidean parent, uniform samples.
    pub fn paper() -> Self {
        RrtConfig {
            nodes: 11,
            metric: Metric::L2,
            sampling: Sampling::Uniform,
            steering: Steering::NONE,
            goal: None,
            budget: Budget::default(),
        }
    }
}

impl Default for RrtConfig {
    /// [`RrtConfig::paper`].
    fn default() -> Self {
        RrtConfig::paper()
    }
}

/// Grow `tree` (holding only the root) with classical RRT on `oracle`'s grid. One
/// iteration: a candidate ([`Steering::candidate`]: the goal with probability `goal_bias`,
/// else a draw of `sampling`; then at most `range` from its nearest node), one oracle call
/// from that node, and the admission (SPEC 1's goal attempt within the goal radius). Input errors
/// (root outside or blocked, target over capacity, bad goal) are reported before any work;
/// running out of budget is [`Status::BudgetExhausted`] with the partial tree.
pub fn plan<O: Reachability + ?Sized, T: TreeStore + ?Sized>(
    oracle: &mut O,
    cfg: &RrtConfig,
    tree: &mut T,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    plan_until(oracle, cfg, tree, rng, |_| true)
}

/// [`plan`], asking `keep_going` before each sample (a host's time limit); false ends the run
/// as [`Status::BudgetExhausted`].
pub fn plan_until<O: Reachability + ?Sized, T: TreeStore + ?Sized, F: FnMut(&PlanStats) -> bool>(
    oracle: &mut O,
    cfg: &RrtConfig,
    tree: &mut T,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<PlanStats, PlanError> {
    let (width, height) = (oracle.grid().width(), oracle.grid().height());
    check_tree_plan(oracle.grid(), cfg.nodes, cfg.goal.as_ref(), cfg.sampling, tree)?;
    cfg.steering.check()?;
    if cfg!(not(feature = "steering")) && cfg.steering != Steering::NONE {
        return Err(PlanError::SteeringNotBuilt);
    }
    let goal = cfg.goal.map(|g| g.point);
    let mut stats = PlanStats::new();
    if tree.len() >= cfg.nodes && cfg.goal.is_none() {
        stats.status = Status::Complete;
        return Ok(stats);
    }
    for _ in 0..cfg.budget.samples {
        if stats.oracle_calls >= cfg.budget.oracle_calls || !keep_going(&stats) {
            break;
        }
        let (t, parent) = cfg.steering.candidate(tree, cfg.metric, cfg.sampling, goal, width, height, rng)?;
        stats.samples += 1;
        stats.oracle_calls += 1;
        let from = tree.node(parent)?;
        if oracle.reachable(from, t, rng)?
            && admit(tree, (t, parent), cfg.nodes, cfg.goal.as_ref(), &mut stats, oracle, rng)?
        {
            return Ok(stats);
        }
    }
    stats.status = Status::BudgetExhausted;
    Ok(stats)
}
