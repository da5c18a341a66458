//! Nodes kept sorted by a space's [`Space::sort_key`], for nearest-node searches that prune
//! exactly: a node whose key differs from the query's by more than `sqrt(best)` cannot be
//! nearer, since `(key(a) - key(b))^2 <= nearness(a, b)`. The answers are the linear scan's,
//! ties to the smaller index. [`crate::space::SpaceTree`] keeps one, and so does the RRT* over
//! a space beside its [`crate::planner::star_tree::StarTree`] (rewiring moves no node).

use crate::planner::rewire::{insert_sorted, k_nearest_by, MAX_NEIGHBOURS};
use crate::space::Space;
use heapless::Vec;

/// Node indices sorted by sort key in a lent slice; in use only while it holds every node.
#[derive(Debug)]
pub struct KeyOrder<'a> {
    order: &'a mut [u16],
    /// How many nodes `order` holds.
    sorted: usize,
}

impl<'a> KeyOrder<'a> {
    /// An order that holds nothing and never will (the linear scan).
    pub fn none() -> KeyOrder<'a> {
        KeyOrder { order: &mut [], sorted: 0 }
    }

    /// An order in `order` holding node 0 when `space` has a key for `root`.
    pub fn new<Sp: Space + ?Sized>(space: &Sp, order: &'a mut [u16], root: &Sp::State) -> KeyOrder<'a> {
        let mut o = KeyOrder { order, sorted: 0 };
        if space.sort_key(root).is_some() {
            if let Some(first) = o.order.first_mut() {
                *first = 0;
                o.sorted = 1;
            }
        }
        o
    }

    /// How many indices the slice can hold.
    pub fn capacity(&self) -> usize {
        self.order.len()
    }

    /// Whether it holds all of `len` nodes (and so answers for them).
    fn covers(&self, len: usize) -> bool {
        self.sorted == len && len > 0
    }

    /// Take node `i`, just appended to `states` (so `i + 1 == states.len()`), into the order;
    /// an order that did not hold every earlier node, a full slice or a state without a key
    /// stops being used.
    pub fn insert<Sp: Space + ?Sized>(&mut self, space: &Sp, states: &[Sp::State], i: u16) {
        let n = self.sorted;
        if n + 1 != states.len() || usize::from(i) != n {
            return;
        }
        let key = |j: u16| states.get(usize::from(j)).and_then(|s| space.sort_key(s));
        let Some(k) = key(i) else { return };
        let Some(pos) = self.order.get(..n).map(|o| o.partition_point(|&j| key(j).is_some_and(|kj| kj <= k)))
        else {
            return;
        };
        if let Some(tail) = self.order.get_mut(pos..=n) {
            if let Some(last) = tail.last_mut() {
                *last = i;
            }
            tail.rotate_right(1);
            self.sorted = n + 1;
        }
    }

    /// The node of `states` nearest to `q` by [`Space::nearness`], the smallest index among
    /// the nearest; `None` when the order does not hold every node or `q` has no key.
    pub fn nearest<Sp: Space + ?Sized>(
        &self,
        space: &Sp,
        states: &[Sp::State],
        q: &Sp::State,
    ) -> Option<u16> {
        self.k_nearest(space, states, q, 1).and_then(|v| v.first().map(|&(_, i)| i))
    }

    /// The node of `states` nearest to `q` by [`Space::nearness`], the smallest index among
    /// the nearest: [`KeyOrder::nearest`] when the order answers, else a linear scan (node 0
    /// when none is nearer than infinity). Both give the same node.
    pub fn nearest_or_scan<Sp: Space + ?Sized>(
        &self,
        space: &Sp,
        states: &[Sp::State],
        q: &Sp::State,
    ) -> u16 {
        if let Some(i) = self.nearest(space, states, q) {
            return i;
        }
        let mut best = (0u16, f32::INFINITY);
        for (i, s) in states.iter().enumerate() {
            let key = space.nearness(s, q);
            if key < best.1 {
                best = (i as u16, key);
            }
        }
        best.0
    }

    /// The `k` nodes nearest to `q`: [`KeyOrder::k_nearest`] when the order answers, else
    /// the linear scan ([`k_nearest_by`]). Both give the same nodes.
    pub(crate) fn k_nearest_or_scan<Sp: Space + ?Sized>(
        &self,
        space: &Sp,
        states: &[Sp::State],
        q: &Sp::State,
        k: usize,
    ) -> Vec<(f32, u16), MAX_NEIGHBOURS> {
        self.k_nearest(space, states, q, k)
            .unwrap_or_else(|| k_nearest_by(states, k, |n| space.nearness(n, q)))
    }

    /// The `k` nodes nearest to `q` (at most [`MAX_NEIGHBOURS`]), nearest first, ties to the
    /// smaller index: the linear scan's answer, found outward from `q`'s key, each direction
    /// stopping at the first node whose key difference squared exceeds the `k`-th best.
    /// `None` when the order does not hold every node or `q` has no key.
    pub fn k_nearest<Sp: Space + ?Sized>(
        &self,
        space: &Sp,
        states: &[Sp::State],
        q: &Sp::State,
        k: usize,
    ) -> Option<Vec<(f32, u16), MAX_NEIGHBOURS>> {
        if !self.covers(states.len()) {
            return None;
        }
        let kq = space.sort_key(q)?;
        let order = self.order.get(..self.sorted)?;
        let key = |j: u16| states.get(usize::from(j)).and_then(|s| space.sort_key(s)).unwrap_or(f32::NAN);
        let pos = order.partition_point(|&j| key(j) < kq);
        let k = k.clamp(1, MAX_NEIGHBOURS);
        let mut best: Vec<(f32, u16), MAX_NEIGHBOURS> = Vec::new();
        let before = |a: &(f32, u16), b: &(f32, u16)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
        let consider = |j: u16, best: &mut Vec<(f32, u16), MAX_NEIGHBOURS>| -> bool {
            let d = key(j) - kq;
            if best.len() >= k && best.last().is_some_and(|w| d * d > w.0) {
                return false;
            }
            if let Some(s) = states.get(usize::from(j)) {
                insert_sorted(best, k, (space.nearness(s, q), j), before);
            }
            true
        };
        for &j in order.get(pos..).unwrap_or(&[]) {
            if !consider(j, &mut best) {
                break;
            }
        }
        for &j in order.get(..pos).unwrap_or(&[]).iter().rev() {
            if !consider(j, &mut best) {
                break;
            }
        }
        Some(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use crate::voxel::oracle::Rates;
    use crate::voxel::{VoxelGrid, VoxelOracle, VoxelSpace};

    #[test]
    #[allow(clippy::unwrap_used)]
    fn the_pruned_k_nearest_are_the_linear_scans() {
        let grid = VoxelGrid::blank([0u32; 64], [16, 16, 8]).unwrap();
        let mut oracle = VoxelOracle::new(&grid, Rates::spec());
        let space = VoxelSpace::new(&mut oracle);
        let mut rng = Rng::seed_from_u64(4);
        let mut states = [[0.0f32; 3]; 600];
        let mut slots = [0u16; 600];
        let mut order = KeyOrder::new(&space, &mut slots, &states[0]);
        for n in 1..600 {
            // Repeated keys and repeated states: ties must go to the smaller index.
            states[n] = match n % 4 {
                0 => [states[n / 2][0], space.sample(&mut rng)[1], 1.0],
                1 => states[n / 3],
                _ => space.sample(&mut rng),
            };
            order.insert(&space, &states[..=n], n as u16);
            let q = if n % 7 == 0 { states[n / 5] } else { space.sample(&mut rng) };
            for k in [1, 5, 40, 64] {
                let linear = k_nearest_by(&states[..=n], k, |s| space.nearness(s, &q));
                assert_eq!(order.k_nearest(&space, &states[..=n], &q, k), Some(linear), "n {n}, k {k}");
            }
        }
        // An order that missed a node is not used.
        assert_eq!(order.nearest(&space, &states[..599], &states[3]), None);
    }
}
