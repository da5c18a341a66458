//! Host storage for planner trees of up to 65,536 nodes: the kernel's [`LentTree`] over
//! `Vec`s, with a [`BucketIndex`] sized to the map and the capacity; and the paths of the
//! space planners' trees ([`root_path`], [`joined_path`]).

use qrrt_kernel::planner::connect::Connection;
use qrrt_kernel::planner::{BucketIndex, LentTree, TreeError};
use qrrt_kernel::space::SpaceTree;
use qrrt_kernel::Point;

/// The states from the root of `tree` to its node `i` (empty when `i` is not a node).
pub fn root_path<S: Copy>(tree: &SpaceTree<'_, S>, i: u16) -> Vec<S> {
    let mut out = vec![0u16; tree.len()];
    let n = tree.path_to_root(i, &mut out).unwrap_or(0);
    out.iter().take(n).rev().map(|&j| tree.node(j)).collect()
}

/// The path a connection of two trees gives: the start tree's root to `start_node`, then the
/// goal tree from `goal_node` to its root, the state the two share once.
pub fn joined_path<S: Copy>(start: &SpaceTree<'_, S>, goal: &SpaceTree<'_, S>, c: Connection) -> Vec<S> {
    let mut p = root_path(start, c.start_node);
    let mut back = root_path(goal, c.goal_node);
    back.reverse();
    p.extend(back.into_iter().skip(1));
    p
}

/// Most nodes a host tree holds (parent indices are `u16`).
pub const MAX_NODES: usize = 1 << 16;

/// The buffers of one host tree: nodes, parents, bucket heads and links.
#[derive(Debug)]
pub struct TreeBuffers {
    nodes: Vec<Point>,
    parents: Vec<u16>,
    heads: Vec<u32>,
    next: Vec<u32>,
    size: (u32, u32),
    side: u32,
}

impl TreeBuffers {
    /// Buffers for a tree of `capacity` nodes (at most [`MAX_NODES`]) on a `width x height`
    /// map; the index starts with buckets for about two nodes each of a full tree spread over
    /// the map, and its heads hold four buckets per node, so that the rebuilds of a crowded
    /// tree get half a node per bucket ([`BucketIndex::rebuild_for`]).
    pub fn new(capacity: usize, width: u32, height: u32) -> Self {
        let capacity = capacity.clamp(1, MAX_NODES);
        let side = BucketIndex::side_for(width, height, capacity);
        TreeBuffers {
            nodes: vec![Point::default(); capacity],
            parents: vec![0; capacity],
            heads: vec![0; BucketIndex::buckets_for(width, height, side).max(4 * capacity)],
            next: vec![0; capacity],
            size: (width, height),
            side,
        }
    }

    /// Lend them to a tree holding only `root`.
    pub fn tree(&mut self, root: Point) -> Result<LentTree<'_>, TreeError> {
        let (w, h) = self.size;
        let index = BucketIndex::new(w, h, self.side, &mut self.heads, &mut self.next)?;
        LentTree::new(root, &mut self.nodes, &mut self.parents, Some(index))
    }
}
