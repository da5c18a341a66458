//! q-RRT*: goal-biased q-RRT's amplified extension, then RRT*'s choose-parent and rewiring
//! ("through the addition of standard rewiring after line 18", the paper's section VI).
//!
//! Each round is a database of `N` candidates, uniform draws (a share `goal_bias` of them the
//! goal, [`GoalBiasDesign::Entries`]; or, [`GoalBiasDesign::Attempt`], a classical goal step
//! with probability `goal_bias` per round instead of a database) steered to at most `range`
//! from their nearest node; an entry is marked when `reach(nearest, entry)`. The measured
//! entry, once its final check passes, is inserted as RRT* inserts a new node: choose-parent
//! among the `k` nearest with the delayed check, rewiring of the neighbours through it, the
//! goal attempt within the goal radius. Those checks are classical, one call each, as in
//! RRT*; with [`QstarConfig::amplified`] they are amplified instead: choose-parent by
//! Durr-Hoyer minimum finding over the neighbours, rewiring by repeated amplified searches
//! for the neighbours a valid edge improves, each priced per SPEC 3.
//! Anytime, as RRT*: the run goes on after the goal joined, until its tree, its budget or
//! `keep_going` ends it.

use super::qinsert;
use crate::grid::Grid;
use crate::oracle::Reachability;
use crate::planner::adaptive::Posterior;
use crate::planner::qgoal::GoalBiasDesign;
use crate::planner::qround::BridgeEntry;
use crate::planner::qround::{fill, single_query_round, GoalWorkspace, KindStats, Opened, Outcome, Search};
use crate::planner::round::{Amplifier, Database};
use crate::planner::spatial::BucketIndex;
use crate::planner::star::{self, StarConfig, StarTree};
use crate::planner::tree::Metric;
use crate::planner::{
    drive, resolve_nodes, BuildError, Incremental, PlanError, PlanStats, Progress, Run, RunError, Status,
    WorkspaceError,
};
use crate::point::Point;
use crate::rng::Rng;

/// q-RRT* settings: RRT*'s, and how each round searches.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct QstarConfig {
    /// RRT*'s settings (`budget.databases` bounds the rounds; `budget.samples` is not used).
    pub star: StarConfig,
    /// How `k` is chosen.
    pub search: Search,
    /// Where the goal bias acts.
    pub design: GoalBiasDesign,
    /// Amplified choose-parent (Durr-Hoyer minimum finding) and rewiring
    /// instead of RRT*'s one-by-one checks (`qinsert`, private: see the module doc of
    /// [`crate::planner::qstar`]).
    pub amplified: bool,
}

/// q-RRT* as an [`Incremental`] planner: one step is one round (a database round and its
/// insertion, or with [`GoalBiasDesign::Attempt`] possibly RRT*'s one-call goal step).
#[derive(Debug)]
pub struct Qstar<'a, 'b, 'c, O: ?Sized> {
    oracle: &'a mut O,
    tree: &'a mut StarTree<'b>,
    index: Option<&'a mut BucketIndex<'c>>,
    cfg: QstarConfig,
    amp: Amplifier<'a>,
    entries: Database<'a, BridgeEntry>,
    posterior: &'a mut Posterior,
    /// Its steps are rounds, against `budget.databases`.
    run: Run,
    kind: KindStats,
}

impl<'a, 'b, 'c, O: Reachability + ?Sized> Qstar<'a, 'b, 'c, O> {
    /// Check the inputs (RRT*'s, and an `index` that covers the tree's capacity and the map)
    /// and set up the run; the index is cleared and holds the root.
    pub fn new(
        oracle: &'a mut O,
        cfg: &QstarConfig,
        ws: GoalWorkspace<'a>,
        tree: &'a mut StarTree<'b>,
        mut index: Option<&'a mut BucketIndex<'c>>,
    ) -> Result<Self, BuildError> {
        let star = StarConfig { nodes: resolve_nodes(cfg.star.nodes, tree.capacity()), ..cfg.star };
        let cfg = &QstarConfig { star, ..*cfg };
        let sc = &cfg.star;
        star::check_plan(oracle, sc, tree)?;
        cfg.search.check()?;
        let (w, h) = (oracle.grid().width(), oracle.grid().height());
        if let Some(ix) = index.as_deref_mut() {
            if ix.capacity() < sc.nodes || ix.size() != (w, h) {
                return Err(WorkspaceError::TooSmall { need: sc.nodes, have: ix.capacity() }.into());
            }
            ix.clear();
            ix.insert(0, tree.nodes().first().copied().unwrap_or_default()).map_err(WorkspaceError::Tree)?;
        }
        let Opened { amp, entries, posteriors } = ws.open()?;
        let posterior = &mut posteriors.grow_start;
        posterior.init(amp.len());
        let mut run = Run::new(sc.budget.databases, sc.budget.oracle_calls);
        if tree.nodes().first() == Some(&sc.goal.point) {
            run.stats.goal_node = Some(0);
        }
        let kind = KindStats::default();
        Ok(Qstar { oracle, tree, index, cfg: *cfg, amp, entries, posterior, run, kind })
    }

    /// The run's result so far.
    fn output(&self) -> (PlanStats, KindStats) {
        (self.run.stats, self.kind)
    }

    /// End the run with `status`; its result.
    fn end(&mut self, status: Status) -> Progress<(PlanStats, KindStats)> {
        self.run.end(status);
        Progress::Done(self.output())
    }
}

impl<O: Reachability + ?Sized> Incremental for Qstar<'_, '_, '_, O> {
    type Output = (PlanStats, KindStats);

    fn step(&mut self, rng: &mut Rng) -> Result<Progress<Self::Output>, RunError> {
        if !self.run.begin() {
            return Ok(Progress::Done(self.output()));
        }
        if self.tree.len() >= self.cfg.star.nodes {
            return Ok(self.end(Status::TreeFull));
        }
        let Qstar { oracle, tree, index, cfg, amp, entries, posterior, run, kind, .. } = self;
        let stats = &mut run.stats;
        let (oracle, tree) = (&mut **oracle, &mut **tree);
        let sc = &cfg.star;
        let (w, h) = (oracle.grid().width(), oracle.grid().height());
        let g = sc.goal;
        let (bias, steering) = (sc.steering.goal_bias, sc.steering);
        let nearest = |tree: &StarTree<'_>, ix: &Option<&mut BucketIndex<'_>>, p: Point| match ix {
            Some(ix) => ix.nearest(tree.nodes(), p, Metric::L2),
            None => crate::planner::tree::linear_nearest(tree.nodes(), p, Metric::L2),
        };
        let before = tree.len();
        if cfg.design == GoalBiasDesign::Attempt && bias > 0.0 && rng.chance(bias) {
            let near = nearest(tree, index, g.point);
            let from =
                tree.nodes().get(usize::from(near)).or(tree.nodes().first()).copied().unwrap_or_default();
            let x = steering.steer(from, g.point, w, h);
            stats.samples += 1;
            if x != from {
                stats.oracle_calls += 1;
                if oracle.reachable(from, x, rng)? {
                    if cfg.amplified {
                        qinsert::insert_amplified(oracle, sc, tree, near, x, stats, rng)?;
                    } else {
                        star::insert(oracle, sc, tree, near, x, stats, rng)?;
                    }
                }
            }
        } else {
            let goal_entries = (cfg.design == GoalBiasDesign::Entries).then_some((g.point, bias));
            let near = |p: Point| nearest(tree, index, p);
            fill(entries, tree.nodes(), near, steering, goal_entries, (w, h), rng)?;
            let entries = &*entries;
            let edge = |e: &BridgeEntry| {
                let nodes = tree.nodes();
                (nodes.get(usize::from(e.parent)).or(nodes.first()).copied().unwrap_or_default(), e.point)
            };
            let budget = sc.budget.oracle_calls;
            let outcome = single_query_round(
                oracle, amp, cfg.search, posterior, budget, stats, kind, rng, entries, edge,
            )?;
            match outcome {
                Outcome::Found(i) => {
                    let e = *entries.get(i);
                    if cfg.amplified {
                        qinsert::insert_amplified(oracle, sc, tree, e.parent, e.point, stats, rng)?;
                    } else {
                        star::insert(oracle, sc, tree, e.parent, e.point, stats, rng)?;
                    }
                }
                Outcome::Missed => {}
                Outcome::OverBudget => return Ok(self.end(Status::BudgetExhausted)),
            }
        }
        // Index the nodes the insertion added (the new node, and the goal when it joined).
        if let Some(ix) = index.as_deref_mut() {
            for (i, &p) in tree.nodes().iter().enumerate().skip(before) {
                ix.insert(i as u16, p)?;
            }
        }
        Ok(Progress::Running)
    }

    fn stats(&self) -> &PlanStats {
        &self.run.stats
    }

    fn spent(&self) -> bool {
        self.run.spent()
    }

    fn stop(&mut self) -> (PlanStats, KindStats) {
        self.run.stop();
        self.output()
    }

    fn max_steps(&self) -> u64 {
        self.run.max_steps()
    }
}

/// Grow `tree` (holding only the start) with q-RRT*: [`drive`] over [`Qstar`]. `index`, when
/// lent, must be empty and cover the tree's capacity and the map; it makes the databases'
/// nearest-node queries near-constant. Returns the counters and those of the rounds; the
/// status is [`Status::Complete`] when the goal is in the tree, else [`Status::TreeFull`] or
/// [`Status::BudgetExhausted`].
pub fn plan<O, F>(
    oracle: &mut O,
    cfg: &QstarConfig,
    ws: GoalWorkspace<'_>,
    tree: &mut StarTree<'_>,
    index: Option<&mut BucketIndex<'_>>,
    rng: &mut Rng,
    keep_going: F,
) -> Result<(PlanStats, KindStats), PlanError>
where
    O: Reachability + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    Ok(drive(Qstar::new(oracle, cfg, ws, tree, index)?, rng, keep_going)?)
}
