//! The planner's tree (paper section IV-A): at most `M` nodes (a compile-time capacity) with parent indices.
//!
//! Node 0 is the root and its own parent; every other node's parent has a smaller index
//! (nodes are only ever appended), so `parents[i] < i` for `i > 0` (SPEC section 5).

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

/// A tree of at most `M` nodes.
#[derive(Debug, Clone)]
pub struct Tree<const M: usize> {
    nodes: Vec<Point, M>,
    parents: Vec<u16, M>,
}

impl<const M: usize> Tree<M> {
    /// A tree holding only `root`. `M = 0` or `M > 65536` is [`TreeError::BadCapacity`].
    pub fn new(root: Point) -> Result<Self, TreeError> {
        if M == 0 || M > 1 << 16 {
            return Err(TreeError::BadCapacity);
        }
        let mut t = Tree { nodes: Vec::new(), parents: Vec::new() };
        t.nodes.push(root).map_err(|_| TreeError::BadCapacity)?;
        t.parents.push(0).map_err(|_| TreeError::BadCapacity)?;
        Ok(t)
    }

    /// The root (node 0).
    pub fn root(&self) -> Point {
        self.nodes.first().copied().unwrap_or_default()
    }

    /// Node `i`.
    pub fn node(&self, i: u16) -> Result<Point, TreeError> {
        self.nodes.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always false: a tree has its root.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Whether no more nodes fit.
    pub fn is_full(&self) -> bool {
        self.nodes.len() == M
    }

    /// The nodes, root first.
    pub fn nodes(&self) -> &[Point] {
        &self.nodes
    }

    /// Parent index of each node (`parents[0] = 0`).
    pub fn parents(&self) -> &[u16] {
        &self.parents
    }

    /// Append `node` under `parent` ([`TreeError::UnknownNode`] for an unknown parent,
    /// [`TreeError::Full`] when full). Returns the new node's index.
    pub fn push(&mut self, node: Point, parent: u16) -> Result<u16, TreeError> {
        if usize::from(parent) >= self.nodes.len() {
            return Err(TreeError::UnknownNode);
        }
        let index = self.nodes.len() as u16;
        self.nodes.push(node).map_err(|_| TreeError::Full)?;
        self.parents.push(parent).map_err(|_| TreeError::Full)?;
        Ok(index)
    }

    /// Index of the node nearest to `p` under `metric` (ties go to the smaller index).
    pub fn nearest(&self, p: Point, metric: Metric) -> u16 {
        let mut best = 0u16;
        let mut best_key = f32::INFINITY;
        for (i, &n) in self.nodes.iter().enumerate() {
            let k = metric.key(n, p);
            if k < best_key {
                best_key = k;
                best = i as u16;
            }
        }
        best
    }

    /// Write the path root -> `node` into `out`; returns its length.
    /// [`TreeError::UnknownNode`] for an unknown node, [`TreeError::OutputTooShort`] if `out`
    /// is too short.
    pub fn path(&self, node: u16, out: &mut [Point]) -> Result<usize, TreeError> {
        if usize::from(node) >= self.nodes.len() {
            return Err(TreeError::UnknownNode);
        }
        // Count the depth first (parents strictly decrease, so at most len steps).
        let mut depth = 1usize;
        let mut i = node;
        for _ in 0..self.nodes.len() {
            if i == 0 {
                break;
            }
            i = self.parents.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
            depth += 1;
        }
        let have = out.len();
        let out = out.get_mut(..depth).ok_or(TreeError::OutputTooShort { need: depth, have })?;
        let mut i = node;
        for slot in out.iter_mut().rev() {
            *slot = self.nodes.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
            i = self.parents.get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)?;
        }
        Ok(depth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grow_nearest_path() {
        let mut t: Tree<4> = Tree::new(Point::new(10.0, 10.0)).unwrap();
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
        assert!(Tree::<0>::new(Point::default()).is_err());
    }
}
