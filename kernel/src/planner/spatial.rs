//! A uniform-bucket spatial index for the nearest-parent search (paper section IV-A) of large
//! trees, in caller-lent storage.
//!
//! The lattice is cut into square buckets of `side x side` cells; each bucket holds a linked
//! list of the nodes whose cell lies in it. A query scans the query's bucket, then rings of
//! buckets around it (Chebyshev distance 1, 2, ...), and stops after ring `R` once the best key
//! is below the smallest key any node outside the rings can have: such a node differs from the
//! query by more than `R * side` on some axis. The bound is exact in `f32`: bucket edges are
//! whole cells, `R * side` is an integer, and rounding is monotone, so a node beyond the
//! rings has a computed key of at least `fl((R side)^2)` (L2) or `R side` (L1). The stop is
//! strict, so a tie with a smaller index beyond the rings is still found, and the result is
//! the linear scan's exactly: the smallest index among the nodes with the least key.
//!
//! The stop uses the query's own gap to each edge of the scanned square, not only `R side`:
//! a node past the left edge `e` has `x < e <= p.x`, so its computed key is at least
//! `fl(fl(p.x - e)^2)` by the same monotone rounding, and a query near the middle of its
//! bucket usually stops after that one bucket.
//!
//! The index also keeps the box of occupied buckets. A query skips the rings that cannot
//! meet the box, scans only the part of each ring inside it, and ends at the last ring that
//! meets it: the buckets left out are empty, so the answer is the same, and a query far from
//! a compact tree (q-RRT's databases sample the whole map while the tree grows in one part
//! of it) costs the rings across the tree, not the empty area between them (issue 25).

use super::tree::{Metric, TreeError};
use crate::point::Point;

/// "No node" in the bucket heads and links.
const NONE: u32 = u32::MAX;

/// A bucket grid over a `width x height` lattice, with lent heads (one per bucket) and links
/// (one per node).
#[derive(Debug)]
pub struct BucketIndex<'a> {
    /// Bucket heads; the first `cols * rows` are in use.
    heads: &'a mut [u32],
    next: &'a mut [u32],
    width: u32,
    height: u32,
    side: u32,
    cols: u32,
    rows: u32,
    /// Occupied buckets: columns `x0..=x1`, rows `y0..=y1`; empty when `x0 > x1`.
    occupied: Occupied,
}

/// The box of buckets that hold a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Occupied {
    x0: u32,
    x1: u32,
    y0: u32,
    y1: u32,
}

impl Occupied {
    const EMPTY: Occupied = Occupied { x0: u32::MAX, x1: 0, y0: u32::MAX, y1: 0 };

    fn is_empty(&self) -> bool {
        self.x0 > self.x1 || self.y0 > self.y1
    }

    fn add(&mut self, bx: u32, by: u32) {
        self.x0 = self.x0.min(bx);
        self.x1 = self.x1.max(bx);
        self.y0 = self.y0.min(by);
        self.y1 = self.y1.max(by);
    }
}

impl<'a> BucketIndex<'a> {
    /// The bucket side (in cells) that puts about two nodes in a bucket when `nodes` nodes
    /// spread over a `width x height` lattice (at least 1).
    pub fn side_for(width: u32, height: u32, nodes: usize) -> u32 {
        let cells = f64::from(width.max(1)) * f64::from(height.max(1));
        let per_bucket = 2.0 * cells / (nodes.max(1) as f64);
        let side = crate::math::exact::sqrt(per_bucket as f32);
        (side as u32).max(1)
    }

    /// The buckets a `width x height` lattice needs at `side` cells per bucket side.
    pub fn buckets_for(width: u32, height: u32, side: u32) -> usize {
        let side = side.max(1);
        (width.div_ceil(side) as usize).saturating_mul(height.div_ceil(side) as usize)
    }

    /// An empty index over a `width x height` lattice with `side`-cell buckets. `heads` needs
    /// [`BucketIndex::buckets_for`] entries (more let [`BucketIndex::rebuild`] use finer
    /// buckets later); `next` one per node the tree can hold. Too short is
    /// [`TreeError::OutputTooShort`], a zero size [`TreeError::BadCapacity`].
    pub fn new(
        width: u32,
        height: u32,
        side: u32,
        heads: &'a mut [u32],
        next: &'a mut [u32],
    ) -> Result<Self, TreeError> {
        if width == 0 || height == 0 || side == 0 {
            return Err(TreeError::BadCapacity);
        }
        let need = Self::buckets_for(width, height, side);
        if heads.len() < need {
            return Err(TreeError::OutputTooShort { need, have: heads.len() });
        }
        let mut ix =
            BucketIndex { heads, next, width, height, side, cols: 1, rows: 1, occupied: Occupied::EMPTY };
        ix.regrid(side);
        Ok(ix)
    }

    /// Use `side`-cell buckets (or the finest coarser side the lent heads hold) and empty
    /// them.
    fn regrid(&mut self, side: u32) {
        let mut side = side.max(1);
        // A side of max(W, H) needs 1 bucket, which `new` checked the heads hold, so this
        // stops within max(W, H) steps.
        let top = self.width.max(self.height);
        while side < top && Self::buckets_for(self.width, self.height, side) > self.heads.len() {
            side += 1;
        }
        self.side = side;
        self.cols = self.width.div_ceil(side);
        self.rows = self.height.div_ceil(side);
        self.clear();
    }

    /// The bucket side that puts about half of one of `nodes` in a bucket of the cells they
    /// span (their bounding box of cells, clamped to the lattice): [`BucketIndex::side_for`]
    /// of that box for four times the nodes. A tree that grows in one part of a large map
    /// gets buckets sized for that part, not for the whole map. With the edge-gap stop, half
    /// a node per bucket ran q-RRT's scenarios 8-11 % faster than two (Berlin_1_256 and den520d,
    /// `qrrt scen --shard 1/32`: 8.99 and 2.39 s against 8.31 and 2.12 s; eight per bucket:
    /// 8.36 and 2.03 s).
    pub fn side_for_nodes(&self, nodes: &[Point]) -> u32 {
        let mut span = Occupied::EMPTY;
        for &n in nodes {
            let cx = (crate::math::floor(n.x).max(0.0) as u32).min(self.width - 1);
            let cy = (crate::math::floor(n.y).max(0.0) as u32).min(self.height - 1);
            span.add(cx, cy);
        }
        if span.is_empty() {
            return Self::side_for(self.width, self.height, nodes.len());
        }
        Self::side_for(span.x1 - span.x0 + 1, span.y1 - span.y0 + 1, nodes.len().saturating_mul(4))
    }

    /// Re-bucket `nodes` (node `i` at index `i`) into `side`-cell buckets, for a tree that has
    /// grown: [`BucketIndex::side_for_nodes`] keeps about half a node per bucket.
    pub fn rebuild(&mut self, side: u32, nodes: &[Point]) -> Result<(), TreeError> {
        self.regrid(side);
        for (i, &n) in nodes.iter().enumerate() {
            self.insert(i as u16, n)?;
        }
        Ok(())
    }

    /// The lattice size `(W, H)` the index covers.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The bucket side in cells.
    pub fn side(&self) -> u32 {
        self.side
    }

    /// Buckets in use.
    pub fn buckets(&self) -> usize {
        self.cols as usize * self.rows as usize
    }

    /// Node capacity (links lent).
    pub fn capacity(&self) -> usize {
        self.next.len()
    }

    /// The bucket of `p`, clamped into the grid (a point off the map, or not finite, goes to
    /// the nearest edge bucket; the search bound still holds for it, see the module doc).
    fn bucket_of(&self, p: Point) -> (u32, u32) {
        // `as` saturates (NaN -> 0), and floor keeps cell edges whole.
        let cx = crate::math::floor(p.x).max(0.0) as u32;
        let cy = crate::math::floor(p.y).max(0.0) as u32;
        ((cx / self.side).min(self.cols - 1), (cy / self.side).min(self.rows - 1))
    }

    fn slot(&self, bx: u32, by: u32) -> usize {
        by as usize * self.cols as usize + bx as usize
    }

    /// Remove every node (the buckets stay).
    pub fn clear(&mut self) {
        let used = self.buckets();
        if let Some(h) = self.heads.get_mut(..used) {
            h.fill(NONE);
        }
        self.occupied = Occupied::EMPTY;
    }

    /// Record node `index` at `p`. [`TreeError::Full`] when `index` is over the links lent.
    pub fn insert(&mut self, index: u16, p: Point) -> Result<(), TreeError> {
        let (bx, by) = self.bucket_of(p);
        let slot = self.slot(bx, by);
        let head = self.heads.get_mut(slot).ok_or(TreeError::UnknownNode)?;
        let link = self.next.get_mut(usize::from(index)).ok_or(TreeError::Full)?;
        *link = *head;
        *head = u32::from(index);
        self.occupied.add(bx, by);
        Ok(())
    }

    /// The node of `nodes` nearest to `p` under `metric`: the smallest index among those with
    /// the least key, 0 when no key is finite (exactly [`super::tree::linear_nearest`]).
    /// `nodes` must be the nodes inserted, by index.
    pub fn nearest(&self, nodes: &[Point], p: Point, metric: Metric) -> u16 {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return super::tree::linear_nearest(nodes, p, metric);
        }
        let (qx, qy) = self.bucket_of(p);
        let mut best = Best { key: f32::INFINITY, index: None };
        let o = self.occupied;
        if o.is_empty() {
            return 0;
        }
        // Rings closer than `first` miss the occupied box, rings past `last` lie outside it.
        let first =
            o.x0.saturating_sub(qx)
                .max(qx.saturating_sub(o.x1))
                .max(o.y0.saturating_sub(qy))
                .max(qy.saturating_sub(o.y1));
        let last = qx
            .saturating_sub(o.x0)
            .max(o.x1.saturating_sub(qx))
            .max(qy.saturating_sub(o.y0))
            .max(o.y1.saturating_sub(qy));
        for ring in first..=last {
            self.scan_ring(nodes, p, metric, (qx, qy), ring, &mut best);
            if best.index.is_some() && best.key < self.bound_beyond(p, metric, (qx, qy), ring) {
                break;
            }
        }
        best.index.unwrap_or(0)
    }

    /// The least key a node outside rings `0..=ring` around bucket `q` can have (`+inf` when
    /// the rings cover every occupied bucket). Such a node lies past one of the square's
    /// edges that still has occupied buckets beyond it; past the left edge `e = (qx - ring)
    /// side`, its `x < e <= p.x`, so its computed `|dx|` is at least `fl(p.x - e)` (rounding
    /// is monotone), and its key at least `fl(g^2)` (L2) or `g` (L1), where `g` is the
    /// smallest such edge gap. Edges are whole cells, so `e` is exact in `f32`.
    fn bound_beyond(&self, p: Point, metric: Metric, q: (u32, u32), ring: u32) -> f32 {
        let o = self.occupied;
        let side = self.side as f32;
        let mut gap = f32::INFINITY;
        let mut edge = |beyond: bool, g: f32| {
            if beyond && g < gap {
                gap = g;
            }
        };
        let (x0, y0) = (q.0.saturating_sub(ring), q.1.saturating_sub(ring));
        let (x1, y1) = (q.0.saturating_add(ring), q.1.saturating_add(ring));
        edge(x0 > o.x0, p.x - x0 as f32 * side);
        edge(y0 > o.y0, p.y - y0 as f32 * side);
        edge(x1 < o.x1, (x1 as f32 + 1.0) * side - p.x);
        edge(y1 < o.y1, (y1 as f32 + 1.0) * side - p.y);
        let gap = if gap > 0.0 { gap } else { 0.0 };
        match metric {
            Metric::L2 => gap * gap,
            Metric::L1 => gap,
        }
    }

    /// Scan the occupied buckets at Chebyshev distance `ring` from `(qx, qy)`.
    fn scan_ring(
        &self,
        nodes: &[Point],
        p: Point,
        metric: Metric,
        q: (u32, u32),
        ring: u32,
        best: &mut Best,
    ) {
        let (qx, qy) = (i64::from(q.0), i64::from(q.1));
        let r = i64::from(ring);
        let o = self.occupied;
        let (ox0, ox1, oy0, oy1) = (i64::from(o.x0), i64::from(o.x1), i64::from(o.y0), i64::from(o.y1));
        let mut visit = |bx: i64, by: i64| {
            if (ox0..=ox1).contains(&bx) && (oy0..=oy1).contains(&by) {
                self.scan_bucket(nodes, p, metric, self.slot(bx as u32, by as u32), best);
            }
        };
        if ring == 0 {
            visit(qx, qy);
            return;
        }
        let (x0, x1) = ((qx - r).max(ox0), (qx + r).min(ox1));
        for (row, on) in
            [(qy - r, (oy0..=oy1).contains(&(qy - r))), (qy + r, (oy0..=oy1).contains(&(qy + r)))]
        {
            if on {
                for bx in x0..=x1 {
                    visit(bx, row);
                }
            }
        }
        let (y0, y1) = ((qy - r + 1).max(oy0), (qy + r - 1).min(oy1));
        for (col, on) in
            [(qx - r, (ox0..=ox1).contains(&(qx - r))), (qx + r, (ox0..=ox1).contains(&(qx + r)))]
        {
            if on {
                for by in y0..=y1 {
                    visit(col, by);
                }
            }
        }
    }

    fn scan_bucket(&self, nodes: &[Point], p: Point, metric: Metric, slot: usize, best: &mut Best) {
        let mut i = self.heads.get(slot).copied().unwrap_or(NONE);
        // Each node is in one list once, so a list is at most `next.len()` long.
        for _ in 0..self.next.len() {
            if i == NONE {
                break;
            }
            if let Some(&n) = nodes.get(i as usize) {
                best.offer(metric.key(n, p), i as u16);
            }
            i = self.next.get(i as usize).copied().unwrap_or(NONE);
        }
    }
}

/// The best node so far: least key, then smallest index.
struct Best {
    key: f32,
    index: Option<u16>,
}

impl Best {
    fn offer(&mut self, key: f32, index: u16) {
        let better = match self.index {
            None => key < self.key,
            Some(b) => key < self.key || (key == self.key && index < b),
        };
        if better {
            self.key = key;
            self.index = Some(index);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::tree::linear_nearest;

    #[test]
    fn matches_the_scan_on_ties_and_edges() {
        let mut heads = [0u32; 64];
        let mut next = [0u32; 16];
        let mut idx = BucketIndex::new(10, 10, 3, &mut heads, &mut next).unwrap();
        // Two nodes at the same distance from (5, 5) in different buckets: the smaller index wins.
        let nodes = [Point::new(9.5, 9.5), Point::new(2.0, 5.0), Point::new(8.0, 5.0), Point::new(0.0, 0.0)];
        for (i, &n) in nodes.iter().enumerate() {
            idx.insert(i as u16, n).unwrap();
        }
        for metric in [Metric::L2, Metric::L1] {
            for q in [
                Point::new(5.0, 5.0),
                Point::new(9.99, 0.0),
                Point::new(0.0, 9.99),
                Point::new(f32::NAN, 1.0),
            ] {
                assert_eq!(
                    idx.nearest(&nodes, q, metric),
                    linear_nearest(&nodes, q, metric),
                    "{q:?} {metric:?}"
                );
            }
        }
        assert_eq!(idx.nearest(&nodes, Point::new(5.0, 5.0), Metric::L2), 1);
        assert_eq!(idx.insert(16, Point::new(1.0, 1.0)), Err(TreeError::Full));
        assert!(BucketIndex::new(10, 10, 3, &mut [0u32; 15], &mut [0u32; 4]).is_err());
    }

    #[test]
    fn a_compact_tree_on_a_large_map_matches_the_scan() {
        use crate::planner::tree::{LentTree, TreeStore, INDEX_FROM};
        use crate::rng::Rng;
        let (w, h) = (400u32, 300u32);
        let cap = 1200;
        let side = BucketIndex::side_for(w, h, cap);
        let mut heads = [0u32; 4096];
        let mut next = [0u32; 1200];
        let mut nodes = [Point::default(); 1200];
        let mut parents = [0u16; 1200];
        let ix = BucketIndex::new(w, h, side, &mut heads, &mut next).unwrap();
        let mut tree = LentTree::new(Point::new(300.5, 40.5), &mut nodes, &mut parents, Some(ix)).unwrap();
        let mut rng = Rng::seed_from_u64(25);
        let unit = |rng: &mut Rng| rng.unit_f32();
        // A tree in a 30 x 20 corner of the map, with nodes on bucket edges and repeated points.
        for i in 1..cap {
            let p = if i % 7 == 0 {
                Point::new(290.0 + (i % 30) as f32, 30.0 + (i % 20) as f32)
            } else {
                Point::new(290.0 + 30.0 * unit(&mut rng), 30.0 + 20.0 * unit(&mut rng))
            };
            tree.push(p, (i / 2) as u16).unwrap();
            if i + 1 >= INDEX_FROM && i % 97 == 0 {
                for _ in 0..40 {
                    let q = Point::new(w as f32 * unit(&mut rng), h as f32 * unit(&mut rng));
                    for metric in [Metric::L2, Metric::L1] {
                        assert_eq!(tree.nearest(q, metric), linear_nearest(tree.nodes(), q, metric), "{q:?}");
                    }
                }
            }
        }
        assert!(tree.indexed());
    }
}
