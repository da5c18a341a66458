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
        let mut ix = BucketIndex { heads, next, width, height, side, cols: 1, rows: 1 };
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

    /// Re-bucket `nodes` (node `i` at index `i`) into `side`-cell buckets, for a tree that has
    /// grown: [`BucketIndex::side_for`] its current size keeps about two nodes per bucket.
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
    }

    /// Record node `index` at `p`. [`TreeError::Full`] when `index` is over the links lent.
    pub fn insert(&mut self, index: u16, p: Point) -> Result<(), TreeError> {
        let (bx, by) = self.bucket_of(p);
        let slot = self.slot(bx, by);
        let head = self.heads.get_mut(slot).ok_or(TreeError::UnknownNode)?;
        let link = self.next.get_mut(usize::from(index)).ok_or(TreeError::Full)?;
        *link = *head;
        *head = u32::from(index);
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
        let reach = self.cols.max(self.rows);
        for ring in 0..=reach {
            self.scan_ring(nodes, p, metric, (qx, qy), ring, &mut best);
            // Every node outside rings 0..=ring differs from p by more than ring * side on
            // some axis.
            let gap = ring.saturating_mul(self.side) as f32;
            let bound = match metric {
                Metric::L2 => gap * gap,
                Metric::L1 => gap,
            };
            if best.index.is_some() && best.key < bound {
                break;
            }
        }
        best.index.unwrap_or(0)
    }

    /// Scan the buckets at Chebyshev distance `ring` from `(qx, qy)`.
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
        let (cols, rows) = (i64::from(self.cols), i64::from(self.rows));
        let mut visit = |bx: i64, by: i64| {
            if (0..cols).contains(&bx) && (0..rows).contains(&by) {
                self.scan_bucket(nodes, p, metric, self.slot(bx as u32, by as u32), best);
            }
        };
        if ring == 0 {
            visit(qx, qy);
            return;
        }
        let (x0, x1) = ((qx - r).max(0), (qx + r).min(cols - 1));
        for bx in x0..=x1 {
            visit(bx, qy - r);
            visit(bx, qy + r);
        }
        let (y0, y1) = ((qy - r + 1).max(0), (qy + r - 1).min(rows - 1));
        for by in y0..=y1 {
            visit(qx - r, by);
            visit(qx + r, by);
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
}
