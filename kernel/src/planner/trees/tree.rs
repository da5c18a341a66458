//! The planner's tree (paper section IV-A): nodes with parent indices, inline ([`Tree`], a
//! compile-time capacity `M`) or in lent slices ([`LentTree`], optionally indexed).
//!
//! Node 0 is the root and its own parent; every other node's parent has a smaller index
//! (nodes are only ever appended), so `parents[i] < i` for `i > 0` (SPEC section 5).

use crate::planner::spatial::BucketIndex;
use crate::point::Point;
use core::fmt;
use heapless::Vec;

/// Why the tree refused an operation.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TreeError {
    /// The capacity `M` is 0 or over 65536 (parent indices are `u16`).
    BadCapacity,
    /// No more nodes fit.
    Full,
    /// A node (or parent) index that is not in the tree.
    UnknownNode,
    /// A lent index is smaller than it must be: too few links for the tree's capacity, or
    /// too few bucket heads for the map.
    IndexTooSmall {
        /// Entries needed.
        need: usize,
        /// Entries lent.
        have: usize,
    },
    /// The output slice is shorter than the path.
    OutputTooShort {
        /// Path length.
        need: usize,
        /// Slice length.
        have: usize,
    },
}

impl fmt::Display for TreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TreeError::BadCapacity => f.write_str("tree capacity must be between 1 and 65536"),
            TreeError::Full => f.write_str("the tree is full"),
            TreeError::UnknownNode => f.write_str("no such node in the tree"),
            TreeError::IndexTooSmall { need, have } => {
                write!(f, "the index needs {need} entries, {have} lent")
            }
            TreeError::OutputTooShort { need, have } => {
                write!(f, "path of {need} nodes does not fit in {have}")
            }
        }
    }
}

impl core::error::Error for TreeError {}

/// Nearest-parent metric (paper section IV-A uses Euclidean; the authors' code used L1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Metric {
    /// Euclidean distance (default).
    #[default]
    L2,
    /// Manhattan distance.
    L1,
}

impl Metric {
    /// A monotone stand-in for the distance (squared for L2), for comparisons.
    #[inline]
    pub fn key(self, a: Point, b: Point) -> f32 {
        match self {
            Metric::L2 => a.dist2(b),
            Metric::L1 => a.dist_l1(b),
        }
    }
}

/// The nearest node to `p` by a linear scan: the smallest index among the nodes with the least
/// key, 0 when no key is finite (paper section IV-A's nearest parent).
pub fn linear_nearest(nodes: &[Point], p: Point, metric: Metric) -> u16 {
    let mut best = 0u16;
    let mut best_key = f32::INFINITY;
    for (i, &n) in nodes.iter().enumerate() {
        let k = metric.key(n, p);
        if k < best_key {
            best_key = k;
            best = i as u16;
        }
    }
    best
}

/// What a planner needs of its tree: append-only nodes with parent indices, and the nearest
/// parent. [`Tree`] holds its nodes inline (firmware); [`LentTree`] in caller-lent slices, with
/// an optional [`BucketIndex`] for large trees (host). Both give the same nearest parent.
pub trait TreeStore {
    /// The nodes, root first.
    fn nodes(&self) -> &[Point];

    /// Parent index of each node (`parents[0] = 0`).
    fn parents(&self) -> &[u16];

    /// Most nodes the tree can hold.
    fn capacity(&self) -> usize;

    /// Append `node` under `parent` ([`TreeError::UnknownNode`] for an unknown parent,
    /// [`TreeError::Full`] when full). Returns the new node's index.
    fn push(&mut self, node: Point, parent: u16) -> Result<u16, TreeError>;

    /// Index of the node nearest to `p` under `metric` (ties go to the smaller index); the
    /// same answer as [`linear_nearest`].
    fn nearest(&self, p: Point, metric: Metric) -> u16 {
        linear_nearest(self.nodes(), p, metric)
    }

    /// The root (node 0).
    fn root(&self) -> Point {
        self.nodes().first().copied().unwrap_or_default()
    }

    /// Node `i`.
    fn node(&self, i: u16) -> Result<Point, TreeError> {
        self.nodes().get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)
    }

    /// Node `i`, or the root for an index the tree does not hold: a total lookup for the
    /// planners' own indices (which come from [`TreeStore::nearest`], always in the tree).
    /// Whatever edge it yields is still the oracle's to judge, and [`TreeStore::push`] still
    /// refuses an unknown parent.
    fn node_or_root(&self, i: u16) -> Point {
        self.nodes().get(usize::from(i)).copied().unwrap_or_else(|| self.root())
    }

    /// Number of nodes.
    fn len(&self) -> usize {
        self.nodes().len()
    }

    /// Always false: a tree has its root.
    fn is_empty(&self) -> bool {
        self.nodes().is_empty()
    }

    /// Whether no more nodes fit.
    fn is_full(&self) -> bool {
        self.len() >= self.capacity()
    }

    /// Write the path root -> `node` into `out`; returns its length.
    /// [`TreeError::UnknownNode`] for an unknown node, [`TreeError::OutputTooShort`] if `out`
    /// is too short.
    fn path(&self, node: u16, out: &mut [Point]) -> Result<usize, TreeError> {
        let (nodes, parents) = (self.nodes(), self.parents());
        if usize::from(node) >= nodes.len() {
            return Err(TreeError::UnknownNode);
        }
        // Count the depth first (parents strictly decrease, so at most len steps).
        let mut depth = 1usize;
        let mut i = node;
        for _ in 0..nodes.len() {
            if i == 0 {
                break;
            }
            i = parents.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
            depth += 1;
        }
        let have = out.len();
        let out = out.get_mut(..depth).ok_or(TreeError::OutputTooShort { need: depth, have })?;
        let mut i = node;
        for slot in out.iter_mut().rev() {
            *slot = nodes.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
            i = parents.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
        }
        Ok(depth)
    }
}

/// A tree of at most `M` nodes, held inline (`1 <= M <= 65536`, checked at compile time).
#[derive(Debug, Clone)]
pub struct Tree<const M: usize> {
    nodes: Vec<Point, M>,
    parents: Vec<u16, M>,
}

impl<const M: usize> Tree<M> {
    const CAPACITY_OK: () = assert!(M <= 1 << 16, "Tree<M>: M must be between 1 and 65536");

    /// A tree holding only `root`. Infallible: a capacity of 0 or over 65,536 (parent indices
    /// are `u16`) does not compile.
    ///
    /// ```compile_fail
    /// let t = qrrt_kernel::planner::Tree::<0>::new(qrrt_kernel::Point::new(0.5, 0.5));
    /// ```
    pub const fn new(root: Point) -> Self {
        let () = Self::CAPACITY_OK;
        // `from_array` refuses M = 0 at compile time.
        Tree { nodes: Vec::from_array([root]), parents: Vec::from_array([0]) }
    }
}

impl<const M: usize> TreeStore for Tree<M> {
    fn nodes(&self) -> &[Point] {
        &self.nodes
    }

    fn parents(&self) -> &[u16] {
        &self.parents
    }

    fn capacity(&self) -> usize {
        M
    }

    fn push(&mut self, node: Point, parent: u16) -> Result<u16, TreeError> {
        if usize::from(parent) >= self.nodes.len() {
            return Err(TreeError::UnknownNode);
        }
        let index = self.nodes.len() as u16;
        self.nodes.push(node).map_err(|_| TreeError::Full)?;
        self.parents.push(parent).map_err(|_| TreeError::Full)?;
        Ok(index)
    }
}

/// Trees smaller than this use the linear scan even with an index (a scan of a few nodes is
/// faster than a bucket search; `qrrt bench nearest` measured the crossover between 64 and
/// 256 nodes at two nodes per bucket).
pub const INDEX_FROM: usize = 128;

/// A tree in caller-lent slices (up to 65,536 nodes), with an optional [`BucketIndex`].
///
/// The index is built when the tree reaches [`INDEX_FROM`] nodes and rebuilt each time the
/// tree doubles, with buckets sized for about half a node each in the cells the tree spans
/// ([`BucketIndex::rebuild_for`]), so a
/// query visits a few buckets whatever the tree's capacity; the rebuilds cost `O(1)` per node
/// amortised.
#[derive(Debug)]
pub struct LentTree<'a> {
    nodes: &'a mut [Point],
    parents: &'a mut [u16],
    len: usize,
    index: Option<BucketIndex<'a>>,
    /// The tree size at which the index is (re)built next.
    rebuild_at: usize,
}

impl<'a> LentTree<'a> {
    /// A tree holding only `root`, in `nodes` and `parents` (capacity: the shorter, at most
    /// 65,536; 0 is [`TreeError::BadCapacity`]). With `index`, whose links must cover the
    /// capacity, nearest-parent queries go through it from [`INDEX_FROM`] nodes on.
    pub fn new(
        root: Point,
        nodes: &'a mut [Point],
        parents: &'a mut [u16],
        index: Option<BucketIndex<'a>>,
    ) -> Result<Self, TreeError> {
        let cap = nodes.len().min(parents.len());
        if cap == 0 || cap > 1 << 16 {
            return Err(TreeError::BadCapacity);
        }
        if let Some(ix) = index.as_ref() {
            if ix.capacity() < cap {
                return Err(TreeError::IndexTooSmall { need: cap, have: ix.capacity() });
            }
        }
        let (Some(n0), Some(p0)) = (nodes.first_mut(), parents.first_mut()) else {
            return Err(TreeError::BadCapacity);
        };
        *n0 = root;
        *p0 = 0;
        Ok(LentTree { nodes, parents, len: 1, index, rebuild_at: INDEX_FROM })
    }

    /// Whether nearest-parent queries go through the index now.
    pub fn indexed(&self) -> bool {
        self.index.is_some() && self.len >= INDEX_FROM
    }
}

impl TreeStore for LentTree<'_> {
    fn nodes(&self) -> &[Point] {
        self.nodes.get(..self.len).unwrap_or(&[])
    }

    fn parents(&self) -> &[u16] {
        self.parents.get(..self.len).unwrap_or(&[])
    }

    fn capacity(&self) -> usize {
        self.nodes.len().min(self.parents.len()).min(1 << 16)
    }

    fn push(&mut self, node: Point, parent: u16) -> Result<u16, TreeError> {
        if usize::from(parent) >= self.len {
            return Err(TreeError::UnknownNode);
        }
        if self.len >= self.capacity() {
            return Err(TreeError::Full);
        }
        let index = self.len as u16;
        let (Some(n), Some(p)) = (self.nodes.get_mut(self.len), self.parents.get_mut(self.len)) else {
            return Err(TreeError::Full);
        };
        *n = node;
        *p = parent;
        self.len += 1;
        if let Some(ix) = self.index.as_mut() {
            let nodes = self.nodes.get(..self.len).unwrap_or(&[]);
            if self.len >= self.rebuild_at {
                ix.rebuild_for(nodes)?;
                self.rebuild_at = self.len.saturating_mul(2);
            } else if self.len > INDEX_FROM {
                ix.insert(index, node)?;
            }
        }
        Ok(index)
    }

    fn nearest(&self, p: Point, metric: Metric) -> u16 {
        match &self.index {
            Some(ix) if self.len >= INDEX_FROM => ix.nearest(self.nodes(), p, metric),
            _ => linear_nearest(self.nodes(), p, metric),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grow_nearest_path() {
        let mut t: Tree<4> = Tree::new(Point::new(10.0, 10.0));
        let a = t.push(Point::new(3.0, 0.0), 0).unwrap();
        let b = t.push(Point::new(2.0, 2.0), a).unwrap();
        // From (0, 0): b is nearer in L2 (2.83 < 3) but farther in L1 (4 > 3).
        assert_eq!(t.nearest(Point::new(0.0, 0.0), Metric::L2), b);
        assert_eq!(t.nearest(Point::new(0.0, 0.0), Metric::L1), a);
        assert_eq!(t.push(Point::new(1.0, 1.0), 9), Err(TreeError::UnknownNode));
        t.push(Point::new(1.0, 1.0), 0).unwrap();
        assert!(t.is_full());
        assert_eq!(t.push(Point::new(1.0, 1.0), 0), Err(TreeError::Full));
        let mut out = [Point::default(); 4];
        assert_eq!(t.path(b, &mut out).unwrap(), 3);
        assert_eq!(&out[..3], &[Point::new(10.0, 10.0), Point::new(3.0, 0.0), Point::new(2.0, 2.0)]);
        let mut short = [Point::default(); 2];
        assert_eq!(t.path(b, &mut short), Err(TreeError::OutputTooShort { need: 3, have: 2 }));
    }
}
