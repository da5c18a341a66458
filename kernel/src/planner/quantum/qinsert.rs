//! q-RRT*'s amplified insertion: RRT*'s choose-parent and rewiring, each
//! searched by amplitude amplification over the node's `k` nearest neighbours instead of
//! checked one by one.
//!
//! * **Choose-parent by Durr-Hoyer minimum finding.** The extension's own parent `near` is a
//!   valid parent known for free, so the threshold starts at the cost through it. Each search
//!   marks the neighbours whose cost through them lies below the threshold *and* whose edge is
//!   valid (one reachability query per iterate: the cost comparison is classical), runs BBHT
//!   on them, and lowers the threshold to the cost of what it found. The first search that
//!   finds nothing ends it.
//! * **Rewiring by repeated amplified search.** The candidates are the neighbours whose cost
//!   would fall through the new node (a classical test, free). Each search marks those whose
//!   edge from the new node is valid, and a found one is rewired. Then the candidates are
//!   recomputed, and the first search that finds nothing ends it.
//!
//! Every search is BBHT (`crate::quantum::bbht`), which prices its iterates and its checks of
//! what it measures at one call each, within `(9/2) sqrt(N) + 1` calls for an `N`-entry
//! register ([`per_search`]). That is the figure for one marked entry. A search that runs out
//! is read as "none left": it may miss an improvement. The phase masks are classical
//! evaluations (`oracle_evaluations`), as in every simulated round here.

use crate::math;
use crate::oracle::Reachability;
use crate::planner::star::{goal_attempt, k_nearest, neighbours_for, StarConfig, StarTree, MAX_NEIGHBOURS};
use crate::planner::{PlanStats, RunError};
use crate::point::Point;
use crate::quantum::bbht::{self, SearchStatus};
use crate::quantum::{words_for, Amp, MarkedSet, StateVector};
use crate::rng::Rng;
use heapless::Vec;

/// Calls one search may spend on an `n`-entry register: `(9/2) sqrt(n) + 1`, BBHT's expected
/// bound for one marked entry.
pub(crate) fn per_search(n: usize) -> u64 {
    (4.5 * math::sqrt(n as f32)) as u64 + 1
}

/// The register of one insertion's searches: up to [`MAX_NEIGHBOURS`] entries.
struct Register {
    amps: [Amp; MAX_NEIGHBOURS],
    words: [u32; words_for(MAX_NEIGHBOURS)],
}

/// Amplified search over `len` candidates, entry `j` marked iff `tag(j)` (one classical
/// evaluation each): BBHT within [`per_search`] calls and the budget left. Returns the found
/// entry.
fn search<F>(
    reg: &mut Register,
    len: usize,
    budget: u64,
    stats: &mut PlanStats,
    rng: &mut Rng,
    tag: F,
) -> Result<Option<usize>, RunError>
where
    F: FnMut(usize, &mut Rng) -> Result<bool, crate::oracle::OracleError>,
{
    let n = len.max(1).next_power_of_two().min(MAX_NEIGHBOURS);
    let (Some(amps), Some(words)) = (reg.amps.get_mut(..n), reg.words.get_mut(..words_for(n))) else {
        return Ok(None);
    };
    let mut state = StateVector::new(amps, n.trailing_zeros())?;
    let mut marked = MarkedSet::new(words, n)?;
    let mut tag = tag;
    stats.oracle_evaluations += marked.fill_from(|j| if j < len { tag(j, &mut *rng) } else { Ok(false) })?;
    let left = budget.saturating_sub(stats.oracle_calls);
    let out = bbht::search(&mut state, &marked, left.min(per_search(n)), rng)?;
    stats.oracle_calls += out.oracle_calls;
    stats.grover_iterations += out.grover_iterations;
    Ok(match out.status {
        SearchStatus::Found(j) => Some(j),
        SearchStatus::BudgetExhausted => None,
    })
}

/// [`crate::planner::star::insert`] with the choose-parent and the rewiring amplified (the
/// module doc): node `x`, reachable from `near` (that check made and counted), joins the tree
/// under the cheapest valid parent found, the neighbours it improves are rewired through it,
/// and it tries the goal within the goal radius.
pub(crate) fn insert_amplified<O: Reachability + ?Sized>(
    oracle: &mut O,
    cfg: &StarConfig,
    tree: &mut StarTree<'_>,
    near: u16,
    x: Point,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<(), RunError> {
    let range2 = cfg.steering.range * cfg.steering.range;
    let budget = cfg.budget.oracle_calls;
    let k = neighbours_for(tree.len(), cfg.rewire_factor);
    let nbh = k_nearest(tree, x, k);
    let mut reg =
        Register { amps: [Amp::new(0.0, 0.0); MAX_NEIGHBOURS], words: [0; words_for(MAX_NEIGHBOURS)] };
    // Choose-parent: (cost through, edge cost, index) of the neighbours within range.
    let mut cands: Vec<(f32, f32, u16), MAX_NEIGHBOURS> = Vec::new();
    for &(_, i) in nbh.iter() {
        let p = tree.node(i);
        if i != near && p.dist2(x) < range2 {
            let inc = oracle.curve_length(p, x)?;
            let _ = cands.push((tree.cost_of(i) + inc, inc, i));
        }
    }
    let inc_near = oracle.curve_length(tree.node(near), x)?;
    let mut best = (tree.cost_of(near) + inc_near, inc_near, near);
    // Each found parent is strictly cheaper than the last: at most one search per candidate.
    for _ in 0..=cands.len() {
        let threshold = best.0;
        let found = search(&mut reg, cands.len(), budget, stats, rng, |j, rng| match cands.get(j) {
            Some(&(c, _, i)) if c < threshold => oracle.reachable(tree.node(i), x, rng),
            _ => Ok(false),
        })?;
        match found.and_then(|j| cands.get(j).copied()) {
            Some(c) => best = c,
            None => break,
        }
    }
    let (_, inc, parent) = best;
    let xi = tree.add(x, parent, inc)?;
    // Rewiring: recompute the candidates after each rewire; each rewired node leaves them.
    for _ in 0..=nbh.len() {
        let mut improve: Vec<(u16, f32), MAX_NEIGHBOURS> = Vec::new();
        for &(_, i) in nbh.iter() {
            let q = tree.node(i);
            if i == parent || q.dist2(x) >= range2 {
                continue;
            }
            let inc = oracle.curve_length(x, q)?;
            let better =
                (tree.cost_of(xi) + inc).partial_cmp(&tree.cost_of(i)) == Some(core::cmp::Ordering::Less);
            if better && !tree.is_ancestor(i, xi) {
                let _ = improve.push((i, inc));
            }
        }
        if improve.is_empty() {
            break;
        }
        let found = search(&mut reg, improve.len(), budget, stats, rng, |j, rng| match improve.get(j) {
            Some(&(i, _)) => oracle.reachable(x, tree.node(i), rng),
            None => Ok(false),
        })?;
        match found.and_then(|j| improve.get(j).copied()) {
            Some((i, inc)) => tree.rewire(i, xi, inc),
            None => break,
        }
    }
    goal_attempt(oracle, cfg, tree, xi, stats, rng)
}
