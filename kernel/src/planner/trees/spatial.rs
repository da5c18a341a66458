//! A uniform-bucket spatial index for the nearest-parent search (paper section IV-A) of large
//! trees, in caller-lent storage.
//!
//! The lattice is cut into square buckets; each bucket holds a linked list of the nodes that
//! lie in it. Bucket sides are whole multiples of 1/256 cell ([`SUB`]), so a tree whose nodes
//! crowd into a few cells (a one-cell component) still gets about half a node per bucket; a
//! crowded tree's buckets cover only the region around it, and nodes beyond that region go to
//! the edge buckets (the bounds below hold for them: they lie beyond those buckets' inner
//! edges). A query scans the query's bucket, then rings of
//! buckets around it (Chebyshev distance 1, 2, ...), and stops after ring `R` once the best key
//! is below the smallest key any node outside the rings can have: such a node differs from the
//! query by more than `R * side` on some axis. The bound is exact in `f32`: bucket edges are
//! multiples of 1/256 below `2^16` cells, exact in `f32`, and rounding is monotone, so a node beyond the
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
//! of it) costs the rings across the tree, not the empty area between them.

use crate::planner::tree::{Metric, TreeError};
use crate::point::Point;

/// "No node" in the bucket heads and links.
const NONE: u32 = u32::MAX;

/// Sub-cell units per cell: bucket sides and origins are whole units.
pub const SUB: u32 = 256;

/// A bucket grid over a `width x height` lattice, with lent heads (one per bucket) and links
/// (one per node).
#[derive(Debug)]
pub struct BucketIndex<'a> {
    /// Bucket heads; the first `cols * rows` are in use.
    heads: &'a mut [u32],
    next: &'a mut [u32],
    width: u32,
    height: u32,
    /// Bucket side, in 1/[`SUB`] cells.
    side: u32,
    /// The grid's lower corner, in 1/[`SUB`] cells.
    origin: (u32, u32),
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
    /// [`TreeError::IndexTooSmall`], a zero size [`TreeError::BadCapacity`].
    pub fn new(
        width: u32,
        height: u32,
        side: u32,
        heads: &'a mut [u32],
        next: &'a mut [u32],
    ) -> Result<Self, TreeError> {
        if width == 0
            || height == 0
            || side == 0
            || width > u32::from(u16::MAX)
            || height > u32::from(u16::MAX)
        {
            return Err(TreeError::BadCapacity);
        }
        let need = Self::buckets_for(width, height, side);
        if heads.len() < need {
            return Err(TreeError::IndexTooSmall { need, have: heads.len() });
        }
        let mut ix = BucketIndex {
            heads,
            next,
            width,
            height,
            side: 1,
            origin: (0, 0),
            cols: 1,
            rows: 1,
            occupied: Occupied::EMPTY,
        };
        ix.regrid(side.saturating_mul(SUB), (0, 0), (width * SUB, height * SUB));
        Ok(ix)
    }

    /// Cover the region at `origin` of `extent` (both in 1/[`SUB`] cells) with buckets of
    /// `side` units, or of the finest coarser side the lent heads hold, and empty them.
    fn regrid(&mut self, side: u32, origin: (u32, u32), extent: (u32, u32)) {
        let (ew, eh) = (extent.0.max(1), extent.1.max(1));
        let buckets = |s: u32| (ew.div_ceil(s) as usize).saturating_mul(eh.div_ceil(s) as usize);
        let mut side = side.max(1);
        // A side of max(extent) needs 1 bucket, which `new` checked the heads hold; the side
        // grows by at least an eighth a step, so this ends within a few hundred steps.
        let top = ew.max(eh);
        while side < top && buckets(side) > self.heads.len() {
            side = side.saturating_add((side / 8).max(1));
        }
        self.side = side;
        self.origin = origin;
        self.cols = ew.div_ceil(side);
        self.rows = eh.div_ceil(side);
        self.clear();
    }

    /// Re-bucket `nodes` (node `i` at index `i`) into `side`-cell buckets over the whole
    /// lattice.
    pub fn rebuild(&mut self, side: u32, nodes: &[Point]) -> Result<(), TreeError> {
        self.regrid(side.saturating_mul(SUB), (0, 0), (self.width * SUB, self.height * SUB));
        self.insert_all(nodes)
    }

    /// Re-bucket `nodes` (node `i` at index `i`) for a tree that has grown: about half a node
    /// per bucket of the box the nodes span (in 1/[`SUB`] cells), over the whole lattice when
    /// the lent heads hold that many buckets, else over the box widened by half its size on
    /// each side. With the edge-gap stop, half a node per bucket ran q-RRT's scenarios 8-11 %
    /// faster than two (Berlin_1_256 and den520d, `qrrt scen --shard 1/32`: 8.99 and 2.39 s
    /// against 8.31 and 2.12 s; eight per bucket: 8.36 and 2.03 s). Nodes that crowd into one
    /// cell get sub-cell buckets, so a query's cost stays near constant.
    pub fn rebuild_for(&mut self, nodes: &[Point]) -> Result<(), TreeError> {
        let (wu, hu) = (self.width * SUB, self.height * SUB);
        let mut span = Occupied::EMPTY;
        for &n in nodes {
            let (ux, uy) = (Self::unit(n.x).min(wu - 1), Self::unit(n.y).min(hu - 1));
            span.add(ux, uy);
        }
        if span.is_empty() {
            return self.rebuild(Self::side_for(self.width, self.height, nodes.len()), nodes);
        }
        let (sw, sh) = (span.x1 - span.x0 + 1, span.y1 - span.y0 + 1);
        let per_bucket = f64::from(sw) * f64::from(sh) / (2.0 * nodes.len().max(1) as f64);
        let side = (crate::math::exact::sqrt(per_bucket as f32) as u32).max(1);
        let whole = (wu.div_ceil(side) as usize).saturating_mul(hu.div_ceil(side) as usize);
        if whole <= self.heads.len() {
            self.regrid(side, (0, 0), (wu, hu));
        } else {
            let (mx, my) = (sw / 2 + 1, sh / 2 + 1);
            let (x0, y0) = (span.x0.saturating_sub(mx), span.y0.saturating_sub(my));
            let (x1, y1) = (span.x1.saturating_add(mx).min(wu - 1), span.y1.saturating_add(my).min(hu - 1));
            self.regrid(side, (x0, y0), (x1 - x0 + 1, y1 - y0 + 1));
        }
        self.insert_all(nodes)
    }

    fn insert_all(&mut self, nodes: &[Point]) -> Result<(), TreeError> {
        for (i, &n) in nodes.iter().enumerate() {
            self.insert(i as u16, n)?;
        }
        Ok(())
    }

    /// `floor(x * SUB)` as a unit index, 0 below the map (and for NaN: `as` saturates).
    fn unit(x: f32) -> u32 {
        crate::math::floor(x * SUB as f32).max(0.0) as u32
    }

    /// The position in cells of unit `u` (exact: `u < 2^24`, and 1/[`SUB`] is a power of two).
    fn cells(u: u32) -> f32 {
        u as f32 * (1.0 / SUB as f32)
    }

    /// The lattice size `(W, H)` the index covers.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The bucket side in 1/[`SUB`] cells.
    pub fn side_units(&self) -> u32 {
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
        // `as` saturates (NaN -> 0), and floor keeps bucket edges whole units.
        let ux = Self::unit(p.x).saturating_sub(self.origin.0);
        let uy = Self::unit(p.y).saturating_sub(self.origin.1);
        ((ux / self.side).min(self.cols - 1), (uy / self.side).min(self.rows - 1))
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
        let have = self.heads.len();
        let head = self.heads.get_mut(slot).ok_or(TreeError::IndexTooSmall { need: slot + 1, have })?;
        let link = self.next.get_mut(usize::from(index)).ok_or(TreeError::Full)?;
        *link = *head;
        *head = u32::from(index);
        self.occupied.add(bx, by);
        Ok(())
    }

    /// The node of `nodes` nearest to `p` under `metric`: the smallest index among those with
    /// the least key, 0 when no key is finite (exactly [`crate::planner::tree::linear_nearest`]).
    /// `nodes` must be the nodes inserted, by index.
    pub fn nearest(&self, nodes: &[Point], p: Point, metric: Metric) -> u16 {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return crate::planner::tree::linear_nearest(nodes, p, metric);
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
            // The cheap bound first (the nearest square edge with occupied buckets beyond it);
            // the rectangles' bound is at least as large, so asking it only when the cheap one
            // does not stop the search stops at the same ring.
            if best.index.is_some()
                && (best.key < self.edge_bound(p, metric, (qx, qy), ring)
                    || best.key < self.bound_beyond(p, metric, (qx, qy), ring))
            {
                break;
            }
        }
        best.index.unwrap_or(0)
    }

    /// The lower edge, in cells, of bucket column or row `b` on an axis whose grid starts at
    /// unit `origin` (exact: below 2^24 units).
    #[inline]
    fn edge(&self, origin: u32, b: u32) -> f32 {
        Self::cells(origin + b * self.side)
    }

    /// A lower bound on the key of a node outside rings `0..=ring` around bucket `q`: the
    /// query's gap to the nearest edge of the scanned square that has occupied buckets beyond
    /// it (such a node lies past that edge, so its `|dx|` or `|dy|` is at least the gap;
    /// monotone rounding makes the bound exact in `f32`). Never above
    /// [`BucketIndex::bound_beyond`].
    fn edge_bound(&self, p: Point, metric: Metric, q: (u32, u32), ring: u32) -> f32 {
        let o = self.occupied;
        let (sx0, sx1, sy0, sy1) = square(q, ring);
        let mut gap = f32::INFINITY;
        if sx0 > o.x0 {
            gap = gap.min(p.x - self.edge(self.origin.0, sx0));
        }
        if sy0 > o.y0 {
            gap = gap.min(p.y - self.edge(self.origin.1, sy0));
        }
        if sx1 < o.x1 {
            gap = gap.min(self.edge(self.origin.0, sx1 + 1) - p.x);
        }
        if sy1 < o.y1 {
            gap = gap.min(self.edge(self.origin.1, sy1 + 1) - p.y);
        }
        let gap = if gap > 0.0 { gap } else { 0.0 };
        match metric {
            Metric::L2 => gap * gap,
            Metric::L1 => gap,
        }
    }

    /// The least key a node outside rings `0..=ring` around bucket `q` can have (`+inf` when
    /// the rings cover every occupied bucket). The occupied box minus the scanned square is at
    /// most four rectangles of buckets (left, right, below, above); a node in one lies in that
    /// rectangle's span of cells (an edge bucket's span is open toward the map's edge: nodes
    /// beyond the covered region go there), so its computed `|dx|` and `|dy|` are at least
    /// `fl` of the point's gaps to the span (rounding is monotone), and its key at least
    /// `fl(dx^2 + dy^2)` (L2) or `fl(dx + dy)` (L1) of those gaps. Span edges are whole units
    /// below `2^24`, exact in `f32`.
    fn bound_beyond(&self, p: Point, metric: Metric, q: (u32, u32), ring: u32) -> f32 {
        let o = self.occupied;
        // The square's columns inside the box (for the rectangles below and above it).
        let (x0, x1) = (q.0.saturating_sub(ring).max(o.x0), q.0.saturating_add(ring).min(o.x1));
        let (sx0, sx1, sy0, sy1) = square(q, ring);
        // The gap from `v` to the cells of buckets `a..=b` on one axis.
        let gap = |v: f32, a: u32, b: u32, origin: u32, last: u32| -> f32 {
            let lo = if a == 0 { f32::NEG_INFINITY } else { self.edge(origin, a) };
            let hi = if b >= last { f32::INFINITY } else { self.edge(origin, b + 1) };
            if v < lo {
                lo - v
            } else if v > hi {
                v - hi
            } else {
                0.0
            }
        };
        let gx = |a: u32, b: u32| gap(p.x, a, b, self.origin.0, self.cols - 1);
        let gy = |a: u32, b: u32| gap(p.y, a, b, self.origin.1, self.rows - 1);
        let key = |dx: f32, dy: f32| match metric {
            Metric::L2 => dx * dx + dy * dy,
            Metric::L1 => dx + dy,
        };
        let mut bound = f32::INFINITY;
        let mut offer = |k: f32| {
            if k < bound {
                bound = k;
            }
        };
        if sx0 > o.x0 {
            offer(key(gx(o.x0, sx0 - 1), gy(o.y0, o.y1)));
        }
        if sx1 < o.x1 {
            offer(key(gx(sx1 + 1, o.x1), gy(o.y0, o.y1)));
        }
        if x0 <= x1 {
            if sy0 > o.y0 {
                offer(key(gx(x0, x1), gy(o.y0, sy0 - 1)));
            }
            if sy1 < o.y1 {
                offer(key(gx(x0, x1), gy(sy1 + 1, o.y1)));
            }
        }
        bound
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

/// The bucket columns `x0..=x1` and rows `y0..=y1` of the square of rings `0..=ring` around
/// bucket `q` (unclipped, saturating).
fn square(q: (u32, u32), ring: u32) -> (u32, u32, u32, u32) {
    (q.0.saturating_sub(ring), q.0.saturating_add(ring), q.1.saturating_sub(ring), q.1.saturating_add(ring))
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
    fn a_tree_crowded_into_one_cell_gets_sub_cell_buckets_and_matches_the_scan() {
        use crate::planner::tree::{LentTree, TreeStore, INDEX_FROM};
        use crate::rng::Rng;
        let (w, h) = (9u32, 9u32);
        let cap = 3000;
        let mut heads = [0u32; 8192];
        let mut next = [0u32; 3000];
        let mut nodes = [Point::default(); 3000];
        let mut parents = [0u16; 3000];
        let ix = BucketIndex::new(w, h, 1, &mut heads, &mut next).unwrap();
        let mut tree = LentTree::new(Point::new(4.5, 3.5), &mut nodes, &mut parents, Some(ix)).unwrap();
        let mut rng = Rng::seed_from_u64(27);
        for i in 1..cap {
            // All in cell (4, 3); every 5th node repeats an earlier point, every 7th sits on a
            // 1/64 grid (bucket edges); the last hundred stray into cell (5, 3), beyond the
            // region the index covered at its last rebuild.
            let p = if i % 5 == 0 {
                tree.nodes()[i / 2]
            } else if i % 7 == 0 {
                Point::new(4.0 + (i % 64) as f32 / 64.0, 3.0 + ((i / 64) % 64) as f32 / 64.0)
            } else if i > cap - 100 {
                Point::new(5.0 + rng.unit_f32(), 3.0 + rng.unit_f32())
            } else {
                Point::new(4.0 + rng.unit_f32(), 3.0 + rng.unit_f32())
            };
            tree.push(p, 0).unwrap();
            if i + 1 >= INDEX_FROM && i % 61 == 0 {
                for _ in 0..30 {
                    let near = Point::new(4.0 + rng.unit_f32(), 3.0 + rng.unit_f32());
                    let far = Point::new(9.0 * rng.unit_f32(), 9.0 * rng.unit_f32());
                    for q in [near, far] {
                        for metric in [Metric::L2, Metric::L1] {
                            assert_eq!(
                                tree.nearest(q, metric),
                                linear_nearest(tree.nodes(), q, metric),
                                "{q:?}"
                            );
                        }
                    }
                }
            }
        }
        assert!(tree.indexed());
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
