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
//! RRT*: an amplified search finds one marked entry, while choose-parent wants the cheapest
//! valid parent and rewiring every improving valid edge (amplified rewiring is not built).
//! Anytime, as RRT*: the run goes on after the goal joined, until its tree, its budget or
//! `keep_going` ends it.

use super::qgoal::GoalBiasDesign;
use super::qround::{fill, single_query_round, GoalWorkspace, KindStats, Opened, Outcome, Search};
use super::spatial::BucketIndex;
use super::star::{self, StarConfig, StarTree};
use super::tree::Metric;
use super::{PlanError, PlanStats, Status};
use crate::grid::Grid;
use crate::oracle::{OracleError, Reachability};
use crate::point::Point;
use crate::quantum::QaaError;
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
}

/// Grow `tree` (holding only the start) with q-RRT*. `index`, when lent, must be empty and
/// cover the tree's capacity and the map; it makes the databases' nearest-node queries
/// near-constant. Returns the counters and those of the rounds; the status is
/// [`Status::Complete`] when the goal is in the tree, else [`Status::TreeFull`] or
/// [`Status::BudgetExhausted`].
pub fn plan<O, F>(
    oracle: &mut O,
    cfg: &QstarConfig,
    ws: GoalWorkspace<'_>,
    tree: &mut StarTree<'_>,
    mut index: Option<&mut BucketIndex<'_>>,
    rng: &mut Rng,
    mut keep_going: F,
) -> Result<(PlanStats, KindStats), PlanError>
where
    O: Reachability + ?Sized,
    F: FnMut(&PlanStats) -> bool,
{
    let sc = &cfg.star;
    star::check_plan(oracle, sc, tree)?;
    let (w, h) = (oracle.grid().width(), oracle.grid().height());
    if let Some(ix) = index.as_deref_mut() {
        if ix.capacity() < sc.nodes || ix.size() != (w, h) {
            return Err(PlanError::WorkspaceTooSmall { need: sc.nodes, have: ix.capacity() });
        }
        ix.clear();
        ix.insert(0, tree.nodes().first().copied().unwrap_or_default())?;
    }
    let Opened { mut amp, entries, posteriors } = ws.open()?;
    let posterior = &mut posteriors.grow_start;
    posterior.init(amp.len());
    let mut stats = PlanStats::new();
    let mut kind = KindStats::default();
    let g = sc.goal;
    if tree.nodes().first() == Some(&g.point) {
        stats.goal_node = Some(0);
    }
    let (bias, steering) = (sc.steering.goal_bias, sc.steering);
    let nearest = |tree: &StarTree<'_>, ix: &Option<&mut BucketIndex<'_>>, p: Point| match ix {
        Some(ix) => ix.nearest(tree.nodes(), p, Metric::L2),
        None => super::tree::linear_nearest(tree.nodes(), p, Metric::L2),
    };
    let mut ended = Status::BudgetExhausted;
    for _ in 0..sc.budget.databases {
        if stats.oracle_calls >= sc.budget.oracle_calls || !keep_going(&stats) {
            break;
        }
        if tree.len() >= sc.nodes {
            ended = Status::TreeFull;
            break;
        }
        let before = tree.len();
        if cfg.design == GoalBiasDesign::Attempt && bias > 0.0 && rng.chance(bias) {
            let near = nearest(tree, &index, g.point);
            let from = tree.nodes().get(usize::from(near)).copied().ok_or(OracleError::PointOutside)?;
            let x = steering.steer(from, g.point, w, h);
            stats.samples += 1;
            if x != from {
                stats.oracle_calls += 1;
                if oracle.reachable(from, x, rng)? {
                    star::insert(oracle, sc, tree, near, x, &mut stats, rng)?;
                }
            }
        } else {
            let goal_entries = (cfg.design == GoalBiasDesign::Entries).then_some((g.point, bias));
            let near = |p: Point| nearest(tree, &index, p);
            fill(entries, tree.nodes(), near, steering, goal_entries, (w, h), rng)?;
            let edge = |i: usize| -> Result<(Point, Point), OracleError> {
                let e = entries.get(i).ok_or(OracleError::PointOutside)?;
                let from =
                    tree.nodes().get(usize::from(e.parent)).copied().ok_or(OracleError::PointOutside)?;
                Ok((from, e.point))
            };
            let budget = sc.budget.oracle_calls;
            let outcome = single_query_round(
                oracle, &mut amp, cfg.search, posterior, budget, &mut stats, &mut kind, rng, edge,
            )?;
            match outcome {
                Outcome::Found(i) => {
                    let e = *entries.get(i).ok_or(QaaError::EntryOutside)?;
                    star::insert(oracle, sc, tree, e.parent, e.point, &mut stats, rng)?;
                }
                Outcome::Missed => {}
                Outcome::OverBudget => break,
            }
        }
        // Index the nodes the insertion added (the new node, and the goal when it joined).
        if let Some(ix) = index.as_deref_mut() {
            for i in before..tree.len() {
                let p = tree.nodes().get(i).copied().unwrap_or_default();
                ix.insert(i as u16, p)?;
            }
        }
    }
    stats.status = if stats.goal_node.is_some() { Status::Complete } else { ended };
    Ok((stats, kind))
}
