//! RRT*'s insertion as OMPL's `RRTstar` makes it, for the plane's RRT* and q-RRT*
//! ([`crate::planner::star`], [`crate::planner::qstar`]) and for those over any space
//! ([`crate::space::planners::star`]): the `k` nearest nodes with
//! `k = ceil(k_rrt ln(n + 1))`, `k_rrt = rewire_factor (e + e / d)`; choose-parent with the
//! delayed collision check (neighbours sorted by cost through them, checked until one is
//! valid); and rewiring of the neighbours through the new node, each rewire's motion checked
//! in its own direction (the oracles are directional, so unlike OMPL the choose-parent answer
//! of `neighbour -> new` is not reused for `new -> neighbour`). Checks skip neighbours at or
//! beyond `range`, as OMPL's do with `k`-nearest.
//!
//! The world is seen through `Rewiring`: distances, edge costs and motion checks.

use crate::math;
use crate::planner::star_tree::StarTree;
use crate::planner::{PlanStats, RunError};
use crate::rng::Rng;
use heapless::Vec;

/// Most neighbours one iteration looks at (`k` at 65,535 nodes is 50 in the plane).
pub const MAX_NEIGHBOURS: usize = 64;
/// OMPL's default `rewire_factor`.
pub const REWIRE_FACTOR: f32 = 1.1;

/// What RRT*'s insertion asks of the space it plans in.
pub(crate) trait Rewiring {
    /// A node.
    type State: Copy;
    /// The space's dimension `d` (OMPL's `getDimension`).
    fn dimension(&self) -> usize;
    /// A monotone stand-in for the distance from tree node `node` to `q`, for the `k`
    /// nearest.
    fn nearness(&self, node: &Self::State, q: &Self::State) -> f32;
    /// The `k` nodes nearest to `x`, nearest first, ties to the smaller index (the default:
    /// a linear scan by [`Rewiring::nearness`]).
    #[inline]
    fn neighbours(
        &self,
        nodes: &[Self::State],
        x: &Self::State,
        k: usize,
    ) -> Vec<(f32, u16), MAX_NEIGHBOURS> {
        k_nearest_by(nodes, k, |n| self.nearness(n, x))
    }
    /// Whether `a` and `b` lie closer than `range`.
    fn within(&self, a: &Self::State, b: &Self::State, range: f32) -> bool;
    /// The cost of the edge `a -> b`.
    fn cost(&self, a: &Self::State, b: &Self::State) -> Result<f32, RunError>;
    /// One counted motion check `a -> b` (the caller counts it).
    fn valid(&mut self, a: &Self::State, b: &Self::State, rng: &mut Rng) -> Result<bool, RunError>;
}

/// The `k` of OMPL's `k`-nearest rewiring for a tree of `n` nodes in `d` dimensions, at
/// least 1 and at most [`MAX_NEIGHBOURS`].
pub fn neighbours_in(n: usize, rewire_factor: f32, d: usize) -> usize {
    let e = core::f32::consts::E;
    let k_rrt = rewire_factor * (e + e / d.max(1) as f32);
    let k = math::exact::ln(n as f32 + 1.0) * k_rrt;
    let k = math::to_u32_sat(-math::floor(-k)) as usize;
    k.clamp(1, MAX_NEIGHBOURS)
}

/// Insert `item` into `list` (ordered by `before`, at most `cap` long) after every item it
/// does not come before, shifting by hand (heapless's `insert` and the slice sorts carry panic
/// branches the firmware's panic-never link refuses). Drops the last item when full.
pub(crate) fn insert_sorted<T: Copy, const N: usize>(
    list: &mut Vec<T, N>,
    cap: usize,
    item: T,
    before: impl Fn(&T, &T) -> bool,
) {
    if list.len() >= cap.min(N) {
        if !list.last().is_some_and(|last| before(&item, last)) {
            return;
        }
        list.pop();
    }
    if list.push(item).is_err() {
        return;
    }
    // Move the new item down to its place (the push made the list non-empty).
    let mut i = list.len().saturating_sub(1);
    while i > 0 {
        let (Some(&a), Some(&b)) = (list.get(i - 1), list.get(i)) else { break };
        if !before(&b, &a) {
            break;
        }
        if let Some(slot) = list.get_mut(i - 1) {
            *slot = b;
        }
        if let Some(slot) = list.get_mut(i) {
            *slot = a;
        }
        i -= 1;
    }
}

/// The `k` nodes with the smallest `key`, smallest first, ties to the smaller index.
pub(crate) fn k_nearest_by<S>(
    nodes: &[S],
    k: usize,
    key: impl Fn(&S) -> f32,
) -> Vec<(f32, u16), MAX_NEIGHBOURS> {
    let mut best: Vec<(f32, u16), MAX_NEIGHBOURS> = Vec::new();
    for (i, n) in nodes.iter().enumerate() {
        insert_sorted(&mut best, k, (key(n), i as u16), |a, b| a.0 < b.0);
    }
    best
}

/// The insertion's settings.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Insertion {
    /// Longest edge checked (`f32::INFINITY`: none).
    pub(crate) range: f32,
    /// OMPL's `rewire_factor`.
    pub(crate) rewire_factor: f32,
    /// No check starts at this many calls.
    pub(crate) max_calls: u64,
}

/// Insert a node `x` that is valid from its nearest node `near` (that check already made and
/// counted): choose-parent among the `k` nearest with the delayed check, the insertion, and
/// rewiring of the neighbours through `x`, one counted call per check. Returns `x`'s index.
pub(crate) fn insert<W: Rewiring + ?Sized>(
    w: &mut W,
    cfg: Insertion,
    tree: &mut StarTree<'_, W::State>,
    near: u16,
    x: W::State,
    stats: &mut PlanStats,
    rng: &mut Rng,
) -> Result<u16, RunError> {
    let range = cfg.range;
    let from = tree.node(near);
    let k = neighbours_in(tree.len(), cfg.rewire_factor, w.dimension());
    let nbh = w.neighbours(tree.nodes(), &x, k);
    // Choose-parent with the delayed check: neighbours by cost through them, ties to the
    // smaller index.
    let mut through: Vec<(f32, f32, u16), MAX_NEIGHBOURS> = Vec::new();
    for &(_, i) in nbh.iter() {
        let inc = w.cost(&tree.node(i), &x)?;
        let before = |a: &(f32, f32, u16), b: &(f32, f32, u16)| a.0 < b.0 || (a.0 == b.0 && a.2 < b.2);
        insert_sorted(&mut through, MAX_NEIGHBOURS, (tree.cost_of(i) + inc, inc, i), before);
    }
    let mut parent = None;
    for &(_, inc, i) in through.iter() {
        if i == near {
            parent = Some((i, inc));
            break;
        }
        let p = tree.node(i);
        if !w.within(&p, &x, range) {
            continue;
        }
        if stats.oracle_calls >= cfg.max_calls {
            break;
        }
        stats.oracle_calls += 1;
        if w.valid(&p, &x, rng)? {
            parent = Some((i, inc));
            break;
        }
    }
    let (p_index, inc) = match parent {
        Some(v) => v,
        None => (near, w.cost(&from, &x)?),
    };
    let xi = tree.add(x, p_index, inc)?;
    // Rewire the neighbours through x.
    for &(_, i) in nbh.iter() {
        if i == p_index {
            continue;
        }
        let q = tree.node(i);
        if !w.within(&q, &x, range) {
            continue;
        }
        let inc = w.cost(&x, &q)?;
        let better =
            (tree.cost_of(xi) + inc).partial_cmp(&tree.cost_of(i)) == Some(core::cmp::Ordering::Less);
        if !better || tree.is_ancestor(i, xi) {
            continue;
        }
        if stats.oracle_calls >= cfg.max_calls {
            break;
        }
        stats.oracle_calls += 1;
        if w.valid(&x, &q, rng)? {
            tree.rewire(i, xi, inc);
        }
    }
    Ok(xi)
}
