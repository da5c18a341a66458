//! RRT*'s tree (OMPL's `RRTstar` keeps the same): nodes with their costs from the root and
//! the cost of their edge, and child lists so that a rewiring updates its subtree's costs
//! without a stack. Generic over the node type: the plane's [`Point`] (the default) or any
//! space's state ([`crate::space::planners::star`]).
//!
//! Rewiring changes parents, so a [`StarTree`]'s parent indices need not be smaller than
//! their children's; the host reorders the tree for SPEC 5 output.

use crate::planner::tree::TreeError;
use crate::point::Point;

/// No node (a child or sibling link).
pub(crate) const NONE: u16 = u16::MAX;

/// RRT*'s tree in caller-lent slices: nodes (the plane's points, or any space's states `S`),
/// parents, costs from the root, the cost of each node's edge, and child lists (first child,
/// next sibling) for cost updates after rewiring.
#[derive(Debug)]
pub struct StarTree<'a, S = Point> {
    root: S,
    nodes: &'a mut [S],
    parents: &'a mut [u16],
    cost: &'a mut [f32],
    inc: &'a mut [f32],
    first_child: &'a mut [u16],
    next_sibling: &'a mut [u16],
    len: usize,
    /// The shortest slice's length, checked at construction.
    cap: usize,
}

/// The slices a [`StarTree`] of capacity `M` borrows: `M` nodes, then `M` of each of the
/// others.
pub struct StarBuffers<'a, S = Point> {
    /// Node points (states).
    pub nodes: &'a mut [S],
    /// Parent indices.
    pub parents: &'a mut [u16],
    /// Costs from the root.
    pub cost: &'a mut [f32],
    /// Edge costs.
    pub inc: &'a mut [f32],
    /// First child links.
    pub first_child: &'a mut [u16],
    /// Next sibling links.
    pub next_sibling: &'a mut [u16],
}

impl<'a, S: Copy> StarTree<'a, S> {
    /// A tree holding only `root`; its capacity is the shortest slice, at most 65,535 (0 is
    /// [`TreeError::BadCapacity`]).
    pub fn new(root: S, b: StarBuffers<'a, S>) -> Result<Self, TreeError> {
        let cap = [
            b.nodes.len(),
            b.parents.len(),
            b.cost.len(),
            b.inc.len(),
            b.first_child.len(),
            b.next_sibling.len(),
        ]
        .into_iter()
        .min()
        .unwrap_or(0);
        if cap == 0 || cap > usize::from(NONE) {
            return Err(TreeError::BadCapacity);
        }
        let mut t = StarTree {
            root,
            nodes: b.nodes,
            parents: b.parents,
            cost: b.cost,
            inc: b.inc,
            first_child: b.first_child,
            next_sibling: b.next_sibling,
            len: 0,
            cap,
        };
        t.set(0, root, 0, 0.0, 0.0);
        t.len = 1;
        Ok(t)
    }

    /// Write slot `i` of every list (`i` below the capacity, the shortest list: every write
    /// lands).
    fn set(&mut self, i: usize, p: S, parent: u16, cost: f32, inc: f32) {
        let slots = (
            self.nodes.get_mut(i),
            self.parents.get_mut(i),
            self.cost.get_mut(i),
            self.inc.get_mut(i),
            self.first_child.get_mut(i),
            self.next_sibling.get_mut(i),
        );
        if let (Some(n), Some(pa), Some(c), Some(dc), Some(fc), Some(ns)) = slots {
            (*n, *pa, *c, *dc, *fc, *ns) = (p, parent, cost, inc, NONE, NONE);
        }
    }

    /// Link `i` of list `v`; no link ([`NONE`]) past the end. The lists only ever hold node
    /// indices, so the walks below are total.
    fn link(v: &[u16], i: u16) -> u16 {
        v.get(usize::from(i)).copied().unwrap_or(NONE)
    }

    /// Set link `i` of list `v` (a no-op past the end, which the indices never reach).
    fn set_link(v: &mut [u16], i: u16, to: u16) {
        if let Some(slot) = v.get_mut(usize::from(i)) {
            *slot = to;
        }
    }

    /// The nodes, root first.
    pub fn nodes(&self) -> &[S] {
        self.nodes.get(..self.len).unwrap_or(&[])
    }

    /// Each node's parent (the root's is 0); not ordered (rewiring).
    pub fn parents(&self) -> &[u16] {
        self.parents.get(..self.len).unwrap_or(&[])
    }

    /// Each node's cost from the root (the sum of its path's curve lengths).
    pub fn costs(&self) -> &[f32] {
        self.cost.get(..self.len).unwrap_or(&[])
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a tree has its root.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Most nodes it can hold.
    pub fn capacity(&self) -> usize {
        self.cap
    }

    /// Node `i` (the planner's indices are the tree's; the root stands in past the end).
    pub(crate) fn node(&self, i: u16) -> S {
        self.nodes().get(usize::from(i)).copied().unwrap_or(self.root)
    }

    /// The cost of node `i` (0, the root's, past the end).
    pub(crate) fn cost_of(&self, i: u16) -> f32 {
        self.costs().get(usize::from(i)).copied().unwrap_or(0.0)
    }

    /// Append `p` under `parent` with edge cost `inc`.
    pub(crate) fn add(&mut self, p: S, parent: u16, inc: f32) -> Result<u16, TreeError> {
        if self.len >= self.capacity() {
            return Err(TreeError::Full);
        }
        if usize::from(parent) >= self.len {
            return Err(TreeError::UnknownNode);
        }
        let cost = self.cost_of(parent) + inc;
        let i = self.len;
        self.set(i, p, parent, cost, inc);
        self.len += 1;
        let index = i as u16;
        self.attach(index, parent);
        Ok(index)
    }

    fn attach(&mut self, child: u16, parent: u16) {
        let head = Self::link(self.first_child, parent);
        Self::set_link(self.next_sibling, child, head);
        Self::set_link(self.first_child, parent, child);
    }

    /// Unlink `child` from its parent's child list (found within `len` steps).
    fn detach(&mut self, child: u16) {
        let parent = Self::link(self.parents, child);
        let after = Self::link(self.next_sibling, child);
        let mut cur = Self::link(self.first_child, parent);
        if cur == child {
            Self::set_link(self.first_child, parent, after);
            return;
        }
        for _ in 0..self.len {
            let next = Self::link(self.next_sibling, cur);
            if next == child {
                Self::set_link(self.next_sibling, cur, after);
                return;
            }
            if next == NONE {
                return;
            }
            cur = next;
        }
    }

    /// Whether `a` is `b` or one of its ancestors.
    pub(crate) fn is_ancestor(&self, a: u16, mut b: u16) -> bool {
        for _ in 0..=self.len {
            if a == b {
                return true;
            }
            if b == 0 || b == NONE {
                return false;
            }
            b = Self::link(self.parents, b);
        }
        false
    }

    /// Give `child` the parent `parent` with edge cost `inc`, and update the costs of its
    /// subtree (OMPL's `updateChildCosts`), walking the child lists without a stack.
    pub(crate) fn rewire(&mut self, child: u16, parent: u16, inc: f32) {
        self.detach(child);
        Self::set_link(self.parents, child, parent);
        if let Some(slot) = self.inc.get_mut(usize::from(child)) {
            *slot = inc;
        }
        self.attach(child, parent);
        let mut cur = child;
        for _ in 0..self.len {
            let p = Self::link(self.parents, cur);
            let c = self.cost_of(p) + self.inc.get(usize::from(cur)).copied().unwrap_or(0.0);
            if let Some(slot) = self.cost.get_mut(usize::from(cur)) {
                *slot = c;
            }
            // Next in depth-first order within child's subtree.
            let fc = Self::link(self.first_child, cur);
            if fc != NONE {
                cur = fc;
                continue;
            }
            let mut up = cur;
            let mut next = NONE;
            for _ in 0..self.len {
                if up == child {
                    break;
                }
                let ns = Self::link(self.next_sibling, up);
                if ns != NONE {
                    next = ns;
                    break;
                }
                up = Self::link(self.parents, up);
            }
            if next == NONE {
                return;
            }
            cur = next;
        }
    }

    /// Write the path root -> `node` into `out`; returns its length.
    pub fn path(&self, node: u16, out: &mut [S]) -> Result<usize, TreeError> {
        let mut depth = 1usize;
        let mut i = node;
        if usize::from(node) >= self.len {
            return Err(TreeError::UnknownNode);
        }
        for _ in 0..self.len {
            if i == 0 {
                break;
            }
            i = Self::link(self.parents, i);
            depth += 1;
        }
        let have = out.len();
        let out = out.get_mut(..depth).ok_or(TreeError::OutputTooShort { need: depth, have })?;
        let mut i = node;
        for slot in out.iter_mut().rev() {
            *slot = self.node(i);
            i = Self::link(self.parents, i);
        }
        Ok(depth)
    }
}
