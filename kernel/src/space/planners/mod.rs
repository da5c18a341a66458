//! Planners over any [`Space`] (SPEC 8): classical RRT, RRT-Connect and RRT* as OMPL
//! runs them, and q-RRT (optionally goal-biased), q-RRT-Connect and q-RRT* with the amplified
//! rounds of [`crate::planner::qround`].
//!
//! * [`rrt`]: RRT with OMPL's goal bias and range; solved when the exact goal joins the tree.
//! * [`connect`]: OMPL's `RRTConnect`, growTree for growTree.
//! * [`qrrt`]: Algorithm 2 over a space, each entry steered by `range`, with an analogue of
//!   the goal bias (an entry is the goal with probability `goal_bias`).
//! * [`qconnect`]: q-RRT-Connect over a space: amplified grow rounds that alternate between the
//!   trees, and after each new node RRT-Connect's classical connection of the other tree.
//! * [`qfps`]: q-FPS (Algorithm 1) over a space: databases of perturbed paths from start to
//!   goal, a path's oracle priced as its `K + 1` motion checks (SPEC 6).
//! * [`star`]: RRT* (OMPL's `RRTstar`) and q-RRT* (q-RRT's amplified rounds, then RRT*'s
//!   insertion) over a space, edge costs from [`Space::motion_cost`].
//!
//! Every planner counts one oracle call per motion check and per standalone state check it
//! asks (SPEC 8), and one per Grover iterate of an amplified round (`2j - 1` for a `j`-query
//! entry, SPEC 6). The start (and goal) are checked once at setup, one call each, as OMPL's
//! planners check theirs.

pub mod connect;
pub mod qconnect;
pub mod qfps;
pub mod qrrt;
pub mod rrt;
pub mod star;

use crate::planner::qround::Search;
use crate::planner::{Budget, ConfigError, PlanStats, RunError, FILL_TREE};
use crate::rng::Rng;
use crate::space::{Space, SpaceTree};

/// OMPL's default goal bias.
pub const OMPL_GOAL_BIAS: f32 = 0.05;
/// OMPL's default range, as a share of the space's maximum extent.
pub const OMPL_RANGE_SHARE: f32 = 0.2;

/// Settings shared by the space planners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceConfig<S> {
    /// The goal state (the plan is complete when it joins a tree); `None` grows a tree to
    /// `nodes` (RRT and q-RRT only).
    pub goal: Option<S>,
    /// Most nodes in a tree ([`FILL_TREE`]: the tree's capacity).
    pub nodes: usize,
    /// Probability that a draw is the goal (RRT, q-RRT; RRT-Connect has none).
    pub goal_bias: f32,
    /// Longest step (`f32::INFINITY`: none).
    pub range: f32,
    /// How the quantum planners choose `k`.
    pub search: Search,
    /// Samples (RRT, RRT-Connect) or rounds (q-RRT, q-RRT-Connect), and oracle calls.
    pub budget: Budget,
}

impl<S> SpaceConfig<S> {
    /// OMPL's defaults for `space`: goal bias 0.05, range 0.2 x the maximum extent, the
    /// adaptive search, trees to capacity, the default budget.
    pub fn ompl<Sp: Space<State = S> + ?Sized>(space: &Sp, goal: Option<S>) -> Self {
        SpaceConfig {
            goal,
            nodes: FILL_TREE,
            goal_bias: OMPL_GOAL_BIAS,
            range: OMPL_RANGE_SHARE * space.max_extent(),
            search: Search::default(),
            budget: Budget::default(),
        }
    }

    /// A goal bias outside `[0, 1]`, a range that is not positive or a counting precision
    /// out of range ([`Search::check`]) is refused.
    pub(crate) fn check(&self) -> Result<(), ConfigError> {
        self.search.check()?;
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return Err(ConfigError::GoalBiasInvalid);
        }
        if self.range.is_nan() || self.range <= 0.0 {
            return Err(ConfigError::RangeInvalid);
        }
        Ok(())
    }
}

/// Check the start (the tree's root) and the goal once, one counted state check each, as
/// OMPL's planners do: an invalid one is [`ConfigError::StartBlocked`] or
/// [`ConfigError::GoalBlocked`].
pub(crate) fn check_ends<Sp: Space + ?Sized>(
    space: &mut Sp,
    start: &Sp::State,
    goal: Option<&Sp::State>,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(), crate::planner::PlanError> {
    stats.oracle_calls += 1;
    if !space.check_state(start, rng).map_err(RunError::from)? {
        return Err(ConfigError::StartBlocked.into());
    }
    if let Some(g) = goal {
        stats.oracle_calls += 1;
        if !space.check_state(g, rng).map_err(RunError::from)? {
            return Err(ConfigError::GoalBlocked.into());
        }
    }
    Ok(())
}

/// A tree's new edge from node `parent`'s state `from` to `to`, checked in the tree's
/// direction: `from -> to` for a start tree; for a goal tree `to -> from`, with a state check
/// of `to` first where the motion check does not decide it ([`Space::motion_checks_start`]).
/// Returns the answer and the calls asked (1 or 2; a failed state check stops at 1).
pub(crate) fn edge_valid<Sp: Space + ?Sized>(
    space: &mut Sp,
    from: &Sp::State,
    to: &Sp::State,
    forward: bool,
    rng: &mut Rng,
) -> Result<(bool, u64), crate::oracle::OracleError> {
    if forward {
        return Ok((space.check_motion(from, to, rng)?, 1));
    }
    if !space.motion_checks_start() && !space.check_state(to, rng)? {
        return Ok((false, 1));
    }
    Ok((space.check_motion(to, from, rng)?, queries(space, forward)))
}

/// The queries one edge check asks at most: 1, or 2 for a goal-tree edge of a space whose
/// motion check does not decide its first state.
pub(crate) fn queries<Sp: Space + ?Sized>(space: &Sp, forward: bool) -> u64 {
    if forward || space.motion_checks_start() {
        1
    } else {
        2
    }
}

/// How one growth step ended (OMPL's `GrowState`).
pub(crate) enum Grow {
    /// The step's motion was invalid, or no progress was possible.
    Trapped,
    /// A node was added short of the target.
    Advanced,
    /// The target itself was added (its index).
    Reached(u16),
}

/// One step of `tree` toward `target` (OMPL's `growTree`): from the nearest node, at most
/// `range`, checked in the tree's direction ([`edge_valid`]). The caller checks room and
/// budget. Returns how it ended and the new node (or the nearest one when trapped).
pub(crate) fn grow<Sp: Space + ?Sized>(
    space: &mut Sp,
    tree: &mut SpaceTree<'_, Sp::State>,
    forward: bool,
    target: &Sp::State,
    range: f32,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(Grow, u16), RunError> {
    let near = tree.nearest(&*space, target);
    let from = tree.node(near);
    let to = space.steer(&from, target, range);
    // No progress is a trapped step, as OMPL's own `equalStates` check makes it: a step that
    // did not move, or (in a space whose interpolation is not a geodesic of its distance, the
    // chain's) one whose state is no nearer the target than where it started. Such a step
    // would leave the same node nearest, and the connection would add the same state again
    // and again until the tree is full (measured: a d = 20 chain run added 65,536 nodes).
    let reached = space.same(&to, target);
    if space.same(&to, &from) || (!reached && space.nearness(&to, target) >= space.nearness(&from, target)) {
        return Ok((Grow::Trapped, near));
    }
    let (valid, asked) = edge_valid(space, &from, &to, forward, rng).map_err(RunError::from)?;
    stats.oracle_calls += asked;
    if !valid {
        return Ok((Grow::Trapped, near));
    }
    let index = tree.push_keyed(&*space, to, near)?;
    Ok((if reached { Grow::Reached(index) } else { Grow::Advanced }, index))
}
