//! `2D`-connected components of the free cells (SPEC 7: cells sharing a face), by union-find
//! over caller-lent buffers.
//!
//! [`Components::label`] writes, for every cell, a root index (`BLOCKED` for a blocked cell)
//! with union by size and path halving; every `find` is bounded by the cell count, so no loop
//! runs unbounded. The largest component's share is the paper's "reachable share" of a random
//! lattice (section III).

use super::VoxelGrid;
use crate::grid::GridError;

/// The label of a blocked cell.
pub const BLOCKED: u32 = u32::MAX;

/// The components of one lattice, in lent buffers (`parent` and `size`, one entry a cell).
#[derive(Debug)]
pub struct Components<'a> {
    parent: &'a mut [u32],
    size: &'a mut [u32],
    count: usize,
    largest_root: Option<u32>,
    largest: usize,
}

impl<'a> Components<'a> {
    /// Label `grid`'s free cells; buffers shorter than the cell count are
    /// [`GridError::BufferTooSmall`].
    pub fn label<S: AsRef<[u32]>, const D: usize>(
        grid: &VoxelGrid<S, D>,
        parent: &'a mut [u32],
        size: &'a mut [u32],
    ) -> Result<Self, GridError> {
        let n = grid.cells();
        if parent.len() < n || size.len() < n {
            return Err(GridError::BufferTooSmall { need: n, have: parent.len().min(size.len()) });
        }
        let mut c = Components { parent, size, count: 0, largest_root: None, largest: 0 };
        for i in 0..n {
            let free = !grid.is_blocked_index(i);
            set(c.parent, i, if free { i as u32 } else { BLOCKED });
            set(c.size, i, u32::from(free));
        }
        let dims = grid.dims();
        for i in 0..n {
            if grid.is_blocked_index(i) {
                continue;
            }
            // Union with the next cell along each axis (the previous one was joined already).
            let mut stride = 1usize;
            let mut rest = i;
            for &l in dims.iter() {
                let l = l as usize;
                if rest % l + 1 < l && !grid.is_blocked_index(i + stride) {
                    c.union(i, i + stride, n);
                }
                rest /= l;
                stride *= l;
            }
        }
        for i in 0..n {
            if c.parent.get(i).copied() == Some(i as u32) {
                c.count += 1;
                let s = c.size.get(i).copied().unwrap_or(0) as usize;
                if s > c.largest {
                    c.largest = s;
                    c.largest_root = Some(i as u32);
                }
            }
        }
        Ok(c)
    }

    fn find(&mut self, mut i: usize, budget: usize) -> usize {
        for _ in 0..budget {
            let p = self.parent.get(i).copied().unwrap_or(BLOCKED);
            if p == BLOCKED || p as usize == i {
                return i;
            }
            let gp = self.parent.get(p as usize).copied().unwrap_or(p);
            set(self.parent, i, gp);
            i = gp as usize;
        }
        i
    }

    fn union(&mut self, a: usize, b: usize, budget: usize) {
        let (ra, rb) = (self.find(a, budget), self.find(b, budget));
        if ra == rb {
            return;
        }
        let (sa, sb) = (self.size.get(ra).copied().unwrap_or(0), self.size.get(rb).copied().unwrap_or(0));
        let (big, small) = if sa >= sb { (ra, rb) } else { (rb, ra) };
        set(self.parent, small, big as u32);
        set(self.size, big, sa + sb);
    }

    /// Number of components.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Cells in the largest component (0 when every cell is blocked).
    pub fn largest(&self) -> usize {
        self.largest
    }

    /// The root of the cell of row-major index `i` (`None` for a blocked cell or past the end).
    pub fn root(&mut self, i: usize) -> Option<u32> {
        let p = self.parent.get(i).copied()?;
        if p == BLOCKED {
            return None;
        }
        let budget = self.parent.len();
        Some(self.find(i, budget) as u32)
    }

    /// Whether the cell of index `i` lies in the largest component.
    pub fn in_largest(&mut self, i: usize) -> bool {
        let largest = self.largest_root;
        largest.is_some() && self.root(i) == largest
    }
}

fn set(buf: &mut [u32], i: usize, v: u32) {
    if let Some(x) = buf.get_mut(i) {
        *x = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_split_a_cube() {
        let mut g = VoxelGrid::blank([0u32; 4], [4, 4, 4]).unwrap();
        // A wall at z = 1 with one hole: one component; close the hole: two.
        for x in 0..4 {
            for y in 0..4 {
                if (x, y) != (2, 3) {
                    g.set_blocked(&[x, y, 1], true).unwrap();
                }
            }
        }
        let (mut p, mut s) = ([0u32; 64], [0u32; 64]);
        let mut c = Components::label(&g, &mut p, &mut s).unwrap();
        assert_eq!((c.count(), c.largest()), (1, 49));
        assert!(c.in_largest(0) && !c.in_largest(16 + 1) && c.root(16 + 1).is_none());
        g.set_blocked(&[2, 3, 1], true).unwrap();
        let c = Components::label(&g, &mut p, &mut s).unwrap();
        assert_eq!((c.count(), c.largest()), (2, 32));
        // Cells that share only an edge are not joined.
        let mut g = VoxelGrid::blank([0u32; 1], [2, 2, 2]).unwrap();
        for cell in [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]] {
            g.set_blocked(&cell, true).unwrap();
        }
        let c = Components::label(&g, &mut p, &mut s).unwrap();
        assert_eq!((c.count(), c.largest()), (4, 1));
        assert!(matches!(Components::label(&g, &mut p[..3], &mut s), Err(GridError::BufferTooSmall { .. })));
    }
}
