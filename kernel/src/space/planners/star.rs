//! RRT* and q-RRT* over a [`Space`] (SPEC 6 and 8), as the plane's
//! ([`crate::planner::star`], [`crate::planner::qstar`]) run them: OMPL's `RRTstar` with its
//! goal bias, range and `k`-nearest rewiring in the space's dimension `d`, edge costs from
//! [`Space::motion_cost`] (a lattice's closed-loop curve length), and the insertion of
//! [`crate::planner::trees::rewire`], shared with the plane. q-RRT* draws each new node by
//! an amplified round (goal-biased q-RRT's, [`super::qrrt`]) and inserts it as RRT* does, with
//! classical choose-parent and rewiring checks.
//!
//! The goal joins as in the other space planners: when a new node is the exact goal (a goal
//! draw that was reachable). Anytime: the run goes on after the goal joined, and its path is
//! improved by rewiring, until the tree is full, a budget is spent or `keep_going` says stop.
//! Without a goal the run grows the tree to `nodes` nodes.
//!
//! Each motion check and state check is one call, each Grover iterate `2j - 1` (SPEC 6); the
//! start and goal are checked once at setup, as in every space planner.

use crate::planner::qround::KindStats;
use crate::planner::rewire::{self, Insertion, Rewiring, REWIRE_FACTOR};
use crate::planner::star_tree::StarTree;
use crate::planner::{resolve_nodes, ConfigError, PlanError, PlanStats, Run, RunError, Status};
use crate::rng::Rng;
use crate::space::order::KeyOrder;
use crate::space::planners::qrrt::{amplified_round, Draws, Searching, SpaceWorkspace};
use crate::space::planners::{check_ends, SpaceConfig};
use crate::space::Space;

/// RRT*'s and q-RRT*'s settings over a space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceStarConfig<S> {
    /// The shared settings (`budget.samples` bounds RRT*'s samples, `budget.databases`
    /// q-RRT*'s rounds).
    pub base: SpaceConfig<S>,
    /// OMPL's `rewire_factor` (positive and finite; 1.1 by default).
    pub rewire_factor: f32,
}

impl<S> SpaceStarConfig<S> {
    /// OMPL's defaults ([`SpaceConfig::ompl`]) and its rewire factor, 1.1.
    pub fn ompl<Sp: Space<State = S> + ?Sized>(space: &Sp, goal: Option<S>) -> Self {
        SpaceStarConfig { base: SpaceConfig::ompl(space, goal), rewire_factor: REWIRE_FACTOR }
    }

    /// [`SpaceConfig`]'s checks, and a rewire factor that is not positive and finite
    /// ([`ConfigError::RangeInvalid`], as the plane's RRT* refuses it).
    fn check(&self) -> Result<(), ConfigError> {
        self.base.check()?;
        if !(self.rewire_factor > 0.0 && self.rewire_factor.is_finite()) {
            return Err(ConfigError::RangeInvalid);
        }
        Ok(())
    }
}

/// A space as RRT*'s insertion sees it, with the tree's key order for its neighbours.
struct InSpace<'a, 'o, Sp: ?Sized>(&'a mut Sp, &'a KeyOrder<'o>);

impl<Sp: Space + ?Sized> Rewiring for InSpace<'_, '_, Sp> {
    type State = Sp::State;

    /// The order's pruned search, else the linear scan ([`KeyOrder::k_nearest_or_scan`]): the
    /// same neighbours.
    #[inline]
    fn neighbours(
        &self,
        nodes: &[Sp::State],
        x: &Sp::State,
        k: usize,
    ) -> heapless::Vec<(f32, u16), { rewire::MAX_NEIGHBOURS }> {
        self.1.k_nearest_or_scan(&*self.0, nodes, x, k)
    }

    #[inline]
    fn dimension(&self) -> usize {
        self.0.dimension()
    }

    #[inline]
    fn nearness(&self, node: &Sp::State, q: &Sp::State) -> f32 {
        self.0.nearness(node, q)
    }

    #[inline]
    fn within(&self, a: &Sp::State, b: &Sp::State, range: f32) -> bool {
        self.0.distance(a, b) < range
    }

    #[inline]
    fn cost(&self, a: &Sp::State, b: &Sp::State) -> Result<f32, RunError> {
        Ok(self.0.motion_cost(a, b)?)
    }

    #[inline]
    fn valid(&mut self, a: &Sp::State, b: &Sp::State, rng: &mut Rng) -> Result<bool, RunError> {
        Ok(self.0.check_motion(a, b, rng)?)
    }
}

/// What both planners set up: the checked settings, the tree's size, the run and the ends.
struct Setup<S> {
    nodes: usize,
    run: Run,
    goal: Option<S>,
}

fn set_up<Sp: Space + ?Sized>(
    space: &mut Sp,
    cfg: &SpaceStarConfig<Sp::State>,
    tree: &StarTree<'_, Sp::State>,
    units: u64,
    rng: &mut Rng,
) -> Result<Setup<Sp::State>, PlanError> {
    cfg.check()?;
    if tree.len() != 1 {
        return Err(ConfigError::TreeNotFresh.into());
    }
    let nodes = resolve_nodes(cfg.base.nodes, tree.capacity()).min(tree.capacity());
    let mut run = Run::new(units, cfg.base.budget.oracle_calls);
    let start = tree.node(0);
    check_ends(space, &start, cfg.base.goal.as_ref(), &mut run.stats, rng)?;
    let goal = cfg.base.goal;
    if goal.as_ref().is_some_and(|g| space.same(&start, g)) {
        run.stats.goal_node = Some(0);
    }
    Ok(Setup { nodes, run, goal })
}

/// After node `xi` joined: the goal when it is the goal. Returns whether a goal-free run is
/// complete (the tree holds `nodes` nodes).
fn joined<Sp: Space + ?Sized>(
    space: &Sp,
    tree: &StarTree<'_, Sp::State>,
    xi: u16,
    s: &mut Setup<Sp::State>,
) -> bool {
    match &s.goal {
        Some(g) => {
            if s.run.stats.goal_node.is_none() && space.same(&tree.node(xi), g) {
                s.run.stats.goal_node = Some(xi);
            }
            false
        }
        None => tree.len() >= s.nodes,
    }
}

/// Insert `x`, valid from node `near` (that check counted), as RRT* does; keep `order`.
#[allow(clippy::too_many_arguments)]
fn insert<Sp: Space + ?Sized>(
    space: &mut Sp,
    cfg: &SpaceStarConfig<Sp::State>,
    tree: &mut StarTree<'_, Sp::State>,
    order: &mut KeyOrder<'_>,
    near: u16,
    x: Sp::State,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<u16, RunError> {
    let how = Insertion {
        range: cfg.base.range,
        rewire_factor: cfg.rewire_factor,
        max_calls: cfg.base.budget.oracle_calls,
    };
    let xi = rewire::insert(&mut InSpace(&mut *space, order), how, tree, near, x, stats, rng)?;
    order.insert(&*space, tree.nodes(), xi);
    Ok(xi)
}

/// Grow `tree` (holding only the start) with RRT*. `order`, when it is
/// [`KeyOrder::new`] over a slice of at least the tree's capacity, prunes the nearest-node
/// search (the same nodes as without it). One step is one sample: a draw (the goal with
/// probability `goal_bias`), its nearest node, a step of at most `range`, one motion check,
/// and on success the insertion. At most `budget.samples` samples; none starts at
/// `budget.oracle_calls` calls. Its status is [`Status::Complete`] once the goal is in the
/// tree (or, without a goal, the tree holds `nodes`), else [`Status::TreeFull`] or
/// [`Status::BudgetExhausted`].
pub fn plan<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceStarConfig<Sp::State>,
    tree: &mut StarTree<'_, Sp::State>,
    mut order: KeyOrder<'_>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<PlanStats, PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    let mut s = set_up(space, cfg, tree, cfg.base.budget.samples, rng)?;
    let c = &cfg.base;
    for _ in 0..s.run.max_steps() {
        if !s.run.spent() && !keep_going(&s.run.stats) {
            break;
        }
        if !s.run.begin() {
            return Ok(s.run.stats);
        }
        if tree.len() >= s.nodes {
            s.run.end(if c.goal.is_none() { Status::Complete } else { Status::TreeFull });
            return Ok(s.run.stats);
        }
        let target = match &c.goal {
            Some(g) if c.goal_bias > 0.0 && rng.chance(c.goal_bias) => *g,
            _ => space.sample(rng),
        };
        s.run.stats.samples += 1;
        let near = order.nearest_or_scan(&*space, tree.nodes(), &target);
        let from = tree.node(near);
        let x = space.steer(&from, &target, c.range);
        if space.same(&x, &from) {
            continue;
        }
        s.run.stats.oracle_calls += 1;
        if !space.check_motion(&from, &x, rng).map_err(RunError::from)? {
            continue;
        }
        let xi = insert(space, cfg, tree, &mut order, near, x, &mut s.run.stats, rng)?;
        if joined(&*space, tree, xi, &mut s) {
            s.run.end(Status::Complete);
            return Ok(s.run.stats);
        }
    }
    s.run.stop();
    Ok(s.run.stats)
}

/// Grow `tree` (holding only the start) with q-RRT*: each round is goal-biased q-RRT's
/// amplified round over the tree's nodes (`amplified_round`), and the measured entry, once
/// its final check passed, is inserted as RRT* inserts a node. `order` as in [`plan`]. At
/// most `budget.databases` rounds; no round starts whose iterates and check would cross
/// `budget.oracle_calls`. Returns the counters and those of the rounds.
pub fn plan_quantum<Sp, F>(
    space: &mut Sp,
    cfg: &SpaceStarConfig<Sp::State>,
    tree: &mut StarTree<'_, Sp::State>,
    mut order: KeyOrder<'_>,
    ws: SpaceWorkspace<'_, Sp::State>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, KindStats), PlanError>
where
    Sp: Space + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    let (mut ws, posteriors) = ws.open()?;
    let mut s = set_up(space, cfg, tree, cfg.base.budget.databases, rng)?;
    let mut kind = KindStats::default();
    let c = &cfg.base;
    for _ in 0..s.run.max_steps() {
        if !s.run.spent() && !keep_going(&s.run.stats) {
            break;
        }
        if !s.run.begin() {
            return Ok((s.run.stats, kind));
        }
        if tree.len() >= s.nodes {
            s.run.end(if c.goal.is_none() { Status::Complete } else { Status::TreeFull });
            return Ok((s.run.stats, kind));
        }
        let (t, o) = (&*tree, &order);
        let draws = Draws {
            nearest: |sp: &Sp, q: &Sp::State| o.nearest_or_scan(sp, t.nodes(), q),
            node: |i| t.node(i),
            forward: true,
            goal: c.goal.as_ref().map(|g| (g, c.goal_bias)),
            range: c.range,
        };
        let how = Searching {
            search: c.search,
            posterior: &mut posteriors.grow_start,
            max_calls: c.budget.oracle_calls,
        };
        let out = amplified_round(space, &draws, &mut ws, how, &mut s.run.stats, &mut kind, rng)?;
        match out {
            crate::planner::qround::Outcome::Found(i) => {
                let e = *ws.db.get(i);
                let xi = insert(space, cfg, tree, &mut order, e.parent, e.state, &mut s.run.stats, rng)?;
                if joined(&*space, tree, xi, &mut s) {
                    s.run.end(Status::Complete);
                    return Ok((s.run.stats, kind));
                }
            }
            crate::planner::qround::Outcome::Missed => {}
            crate::planner::qround::Outcome::OverBudget => {
                s.run.end(Status::BudgetExhausted);
                return Ok((s.run.stats, kind));
            }
        }
    }
    s.run.stop();
    Ok((s.run.stats, kind))
}
