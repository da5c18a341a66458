//! RRT* as OMPL's `RRTstar` runs it by default (SPEC 6): goal bias and range, `k`-nearest
//! neighbours with `k = ceil(k_rrt ln(n + 1))`, `k_rrt = rewire_factor (e + e / d)`, `d = 2`,
//! the delayed collision check of choose-parent (neighbours sorted by cost through them,
//! checked until one is valid), and rewiring of the neighbours through the new node
//! ([`crate::planner::trees::rewire`], shared with the RRT* over any space). Anytime: it runs
//! until its tree, its budget or the caller's `keep_going` ends it.
//!
//! Edge costs are the real closed-loop curve lengths ([`Reachability::curve_length`]). The
//! oracle is directional, so unlike OMPL (whose motions are symmetric) a rewire
//! `new -> neighbour` asks the oracle itself instead of reusing the choose-parent check of
//! `neighbour -> new`. Choose-parent and rewiring checks skip neighbours at or beyond `range`,
//! as OMPL's do with `k`-nearest. The goal joins as in every tree planner here (SPEC 1): a
//! new node within the goal radius tries the exact goal once (one call); the goal node is then
//! improved by rewiring like any other.
//!
//! The tree, [`StarTree`], is in [`crate::planner::trees::star_tree`].

use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::planner::steer::Steering;
use crate::planner::trees::rewire::{self, Insertion, Rewiring};
use crate::planner::{
    check_goal, check_start, drive, resolve_nodes, Budget, BuildError, ConfigError, Goal, Incremental,
    PlanError, PlanStats, Progress, Run, RunError, Status,
};
use crate::point::Point;
use crate::rng::Rng;
use heapless::Vec;

pub use crate::planner::trees::star_tree::{StarBuffers, StarTree};

pub use crate::planner::trees::rewire::{MAX_NEIGHBOURS, REWIRE_FACTOR};

/// RRT* settings.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StarConfig {
    /// Most nodes (the run ends when the tree is full).
    pub nodes: usize,
    /// Goal bias and range.
    pub steering: Steering,
    /// OMPL's `rewire_factor` (1.1).
    pub rewire_factor: f32,
    /// The goal (required).
    pub goal: Goal,
    /// Samples and oracle calls.
    pub budget: Budget,
}

/// The `k` of OMPL's `k`-nearest rewiring for a tree of `n` nodes in the plane (`d = 2`),
/// at most [`MAX_NEIGHBOURS`].
pub fn neighbours_for(n: usize, rewire_factor: f32) -> usize {
    rewire::neighbours_in(n, rewire_factor, 2)
}

/// The `k` nearest nodes to `p` (Euclidean), nearest first, ties to the smaller index.
pub(crate) fn k_nearest(tree: &StarTree<'_>, p: Point, k: usize) -> Vec<(f32, u16), MAX_NEIGHBOURS> {
    rewire::k_nearest_by(tree.nodes(), k, |n| n.dist2(p))
}

/// The plane's oracle as RRT*'s insertion sees it: squared distances, closed-loop curve
/// lengths as edge costs, one reachability query per check.
struct OnLattice<'a, O: ?Sized>(&'a mut O);

impl<O: Reachability + ?Sized> Rewiring for OnLattice<'_, O> {
    type State = Point;

    #[inline]
    fn dimension(&self) -> usize {
        2
    }

    #[inline]
    fn nearness(&self, node: &Point, q: &Point) -> f32 {
        node.dist2(*q)
    }

    #[inline]
    fn within(&self, a: &Point, b: &Point, range: f32) -> bool {
        a.dist2(*b) < range * range
    }

    #[inline]
    fn cost(&self, a: &Point, b: &Point) -> Result<f32, RunError> {
        Ok(self.0.curve_length(*a, *b)?)
    }

    #[inline]
    fn valid(&mut self, a: &Point, b: &Point, rng: &mut Rng) -> Result<bool, RunError> {
        Ok(self.0.reachable(*a, *b, rng)?)
    }
}

/// RRT* as an [`Incremental`] planner: one step is one sample (steer, one call, and the
/// insertion with its choose-parent and rewiring).
#[derive(Debug)]
pub struct Star<'a, 'b, O: ?Sized> {
    oracle: &'a mut O,
    tree: &'a mut StarTree<'b>,
    cfg: StarConfig,
    run: Run,
}

impl<'a, 'b, O: Reachability + ?Sized> Star<'a, 'b, O> {
    /// Check the inputs (the tree size, a fresh tree whose root is a valid start, the goal,
    /// the steering, the rewire factor, curve lengths) and set up the run.
    pub fn new(oracle: &'a mut O, cfg: &StarConfig, tree: &'a mut StarTree<'b>) -> Result<Self, BuildError> {
        let cfg = &StarConfig { nodes: resolve_nodes(cfg.nodes, tree.capacity()), ..*cfg };
        check_plan(oracle, cfg, tree)?;
        let start = tree.nodes().first().copied().unwrap_or_default();
        let mut run = Run::new(cfg.budget.samples, cfg.budget.oracle_calls);
        if start == cfg.goal.point {
            run.stats.goal_node = Some(0);
        }
        Ok(Star { oracle, tree, cfg: *cfg, run })
    }

    /// The run's result so far.
    fn output(&self) -> PlanStats {
        self.run.stats
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<PlanStats> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

impl<O: Reachability + ?Sized> Incremental for Star<'_, '_, O> {
    type Output = PlanStats;

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<PlanStats>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        let Star { oracle, tree, cfg, run, .. } = self;
        let stats = &mut run.stats;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        if tree.len() >= cfg.nodes {
            return Ok(self.end(Status::TreeFull));
        }
        let (w, h) = (oracle.grid().width(), oracle.grid().height());
        let r = cfg.steering.draw(Some(cfg.goal.point), w, h, rng);
        stats.samples += 1;
        let near = k_nearest(tree, r, 1).first().map_or(0, |&(_, i)| i);
        let from = tree.node(near);
        let x = cfg.steering.steer(from, r, w, h);
        if x == from {
            return Ok(Progress::Running);
        }
        stats.oracle_calls += 1;
        if oracle.reachable(from, x, rng)? {
            insert(oracle, cfg, tree, near, x, stats, rng)?;
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> PlanStats {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Grow `tree` (holding only the start) with RRT*: [`drive`] over [`Star`]. Returns the
/// counters; `goal_node` is the goal's index once it joined. The run ends when the tree is
/// full, a budget is spent or `keep_going` says stop; its status is [`Status::Complete`]
/// when the goal is in the tree, else [`Status::TreeFull`] or [`Status::BudgetExhausted`].
pub fn plan<O, F>(
    oracle: &mut O,
    cfg: &StarConfig,
    tree: &mut StarTree<'_>,
    rng: &mut Rng,
    keep_going: F,
) -> Result<PlanStats, PlanError>
where
    O: Reachability + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    Ok(drive(Star::new(oracle, cfg, tree)?, rng, keep_going)?)
}

/// The checks RRT* and q-RRT* make before any work: the tree size, a fresh tree whose root is
/// a valid start, the goal, the steering, the rewire factor, and curve lengths.
pub(crate) fn check_plan<O: Reachability + ?Sized>(
    oracle: &O,
    cfg: &StarConfig,
    tree: &StarTree<'_>,
) -> Result<(), ConfigError> {
    if cfg.nodes == 0 || cfg.nodes > tree.capacity() {
        return Err(ConfigError::NodesOutOfRange { nodes: cfg.nodes, capacity: tree.capacity() });
    }
    if tree.len() != 1 {
        return Err(ConfigError::TreeNotFresh);
    }
    let start = tree.nodes().first().copied().unwrap_or_default();
    check_start(oracle.grid(), start)?;
    check_goal(oracle.grid(), &cfg.goal)?;
    cfg.steering.check()?;
    if !(cfg.rewire_factor > 0.0 && cfg.rewire_factor.is_finite()) {
        return Err(ConfigError::RangeInvalid);
    }
    // The curve length must be available before any work.
    oracle.curve_length(start, cfg.goal.point).map_err(ConfigError::Oracle)?;
    Ok(())
}

/// RRT*'s insertion of a node `x` that is reachable from its nearest node `near` (the check
/// already made and counted; [`rewire::insert`]: choose-parent, insertion, rewiring), and,
/// while the goal is not in the tree, the goal attempt from `x` when it lies within the goal
/// radius. q-RRT* inserts its measured entries with the same function.
pub(crate) fn insert<O: Reachability + ?Sized>(
    oracle: &mut O,
    cfg: &StarConfig,
    tree: &mut StarTree<'_>,
    near: u16,
    x: Point,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(), RunError> {
    let how = Insertion {
        range: cfg.steering.range,
        rewire_factor: cfg.rewire_factor,
        max_calls: cfg.budget.oracle_calls,
    };
    let xi = rewire::insert(&mut OnLattice(&mut *oracle), how, tree, near, x, stats, rng)?;
    goal_attempt(oracle, cfg, tree, xi, stats, rng)
}

/// While the goal is not in the tree: new node `xi` is the goal, or, within the goal radius,
/// it tries the goal (one call; SPEC 1).
#[inline(always)]
pub(crate) fn goal_attempt<O: Reachability + ?Sized>(
    oracle: &mut O,
    cfg: &StarConfig,
    tree: &mut StarTree<'_>,
    xi: u16,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(), RunError> {
    let (g, x) = (cfg.goal, tree.node(xi));
    if stats.goal_node.is_none() {
        if x == g.point {
            stats.goal_node = Some(xi);
        } else if x.dist2(g.point) <= g.radius * g.radius
            && tree.len() < cfg.nodes
            && stats.oracle_calls < cfg.budget.oracle_calls
        {
            stats.oracle_calls += 1;
            stats.goal_attempts += 1;
            if oracle.check(x, g.point, rng)? {
                let inc = oracle.curve_length(x, g.point)?;
                stats.goal_node = Some(tree.add(g.point, xi, inc)?);
            }
        }
    }
    Ok(())
}
