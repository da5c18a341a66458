//! A planner's tree over any [`Space`]'s states, in lent slices (paper section IV-A, SPEC 5):
//! node 0 is the root and its own parent, every other node's parent has a smaller index.

use crate::planner::TreeError;
use crate::space::order::KeyOrder;
use crate::space::Space;

/// A tree of states in two lent slices (states and parent indices); its capacity is the
/// shorter slice's length, at most 65,536 (parents are `u16`). An optional third slice holds
/// the nodes sorted by [`Space::sort_key`] for a pruned nearest-node search.
#[derive(Debug)]
pub struct SpaceTree<'a, S> {
    root: S,
    states: &'a mut [S],
    parents: &'a mut [u16],
    len: usize,
    /// The nodes sorted by sort key (used only while it holds all of them).
    order: KeyOrder<'a>,
}

impl<'a, S: Copy> SpaceTree<'a, S> {
    /// A tree holding only `root`. An empty slice or a capacity over 65,536 is
    /// [`TreeError::BadCapacity`].
    pub fn new(states: &'a mut [S], parents: &'a mut [u16], root: S) -> Result<Self, TreeError> {
        let cap = states.len().min(parents.len());
        if cap == 0 || cap > 1 << 16 {
            return Err(TreeError::BadCapacity);
        }
        let (Some(s), Some(p)) = (states.first_mut(), parents.first_mut()) else {
            return Err(TreeError::BadCapacity);
        };
        (*s, *p) = (root, 0);
        Ok(SpaceTree { root, states, parents, len: 1, order: KeyOrder::none() })
    }

    /// A tree holding only `root` whose nodes are also kept sorted by `space`'s
    /// [`Space::sort_key`] in `order` (at least the capacity long, else
    /// [`TreeError::BadCapacity`]), for [`SpaceTree::nearest`]'s pruned search. Nodes must then
    /// be added with [`SpaceTree::push_keyed`]; a plain [`SpaceTree::push`] (or a space
    /// without a key) falls back to the linear scan, with the same answers.
    pub fn with_order<Sp: Space<State = S> + ?Sized>(
        space: &Sp,
        states: &'a mut [S],
        parents: &'a mut [u16],
        order: &'a mut [u16],
        root: S,
    ) -> Result<Self, TreeError> {
        let mut t = Self::new(states, parents, root)?;
        if order.len() < t.capacity() {
            return Err(TreeError::BadCapacity);
        }
        t.order = KeyOrder::new(space, order, &root);
        Ok(t)
    }

    /// Nodes in the tree (at least 1).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a tree holds its root.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Most nodes the tree can hold.
    pub fn capacity(&self) -> usize {
        self.states.len().min(self.parents.len())
    }

    /// Whether no node fits any more.
    pub fn is_full(&self) -> bool {
        self.len >= self.capacity()
    }

    /// The nodes' states, root first.
    pub fn states(&self) -> &[S] {
        self.states.get(..self.len).unwrap_or(&[])
    }

    /// The nodes' parents (`parents[0] = 0`).
    pub fn parents(&self) -> &[u16] {
        self.parents.get(..self.len).unwrap_or(&[])
    }

    /// Node `i`'s state.
    pub fn state(&self, i: u16) -> Result<S, TreeError> {
        self.states().get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)
    }

    /// Node `i`'s state, or the root's for an index past the end (a total lookup for indices
    /// the planners took from the tree itself).
    pub fn node(&self, i: u16) -> S {
        self.states().get(usize::from(i)).copied().unwrap_or(self.root)
    }

    /// Node `i`'s parent.
    pub fn parent(&self, i: u16) -> Result<u16, TreeError> {
        self.parents().get(usize::from(i)).copied().ok_or(TreeError::UnknownNode)
    }

    /// Append `state` as a child of `parent`; its index.
    pub fn push(&mut self, state: S, parent: u16) -> Result<u16, TreeError> {
        if usize::from(parent) >= self.len {
            return Err(TreeError::UnknownNode);
        }
        let i = self.len;
        let (Some(s), Some(p)) = (self.states.get_mut(i), self.parents.get_mut(i)) else {
            return Err(TreeError::Full);
        };
        (*s, *p) = (state, parent);
        self.len += 1;
        // `new` capped the capacity at 65,536, so `i` fits.
        Ok(i as u16)
    }

    /// [`SpaceTree::push`], keeping the sorted order when the tree has one.
    pub fn push_keyed<Sp: Space<State = S> + ?Sized>(
        &mut self,
        space: &Sp,
        state: S,
        parent: u16,
    ) -> Result<u16, TreeError> {
        let i = self.push(state, parent)?;
        let states = self.states.get(..self.len).unwrap_or(&[]);
        self.order.insert(space, states, i);
        Ok(i)
    }

    /// The node nearest to `q` by [`Space::nearness`], the smallest index among the nearest:
    /// the order's pruned search when the tree keeps one, else a linear scan
    /// ([`KeyOrder::nearest_or_scan`]). Both give the same node.
    pub fn nearest<Sp: Space<State = S> + ?Sized>(&self, space: &Sp, q: &S) -> u16 {
        self.order.nearest_or_scan(space, self.states(), q)
    }

    /// Node `i`'s ancestors from `i` back to the root, written into `out`; how many.
    /// [`TreeError::OutputTooShort`] when they do not fit.
    pub fn path_to_root(&self, i: u16, out: &mut [u16]) -> Result<usize, TreeError> {
        let mut n = 0;
        let mut at = i;
        // Parents have smaller indices, so the walk ends within len steps.
        for _ in 0..self.len {
            let slot = out.get_mut(n).ok_or(TreeError::OutputTooShort { need: n + 1, have: n })?;
            *slot = at;
            n += 1;
            if at == 0 {
                return Ok(n);
            }
            at = self.parent(at)?;
        }
        Err(TreeError::UnknownNode)
    }
}
