//! 4-connected component labelling with caller-lent buffers (SPEC section 1).
//!
//! Two passes of union-find stored in the label buffer itself: pass 1 links every free cell
//! to its free left and upper neighbours, always making the smaller index the root (so every
//! parent index is below its child's); pass 2 walks the cells in row-major order and gives
//! each root the next component id, every other cell its parent's (already final) id.
//! Component ids are therefore numbered in row-major order of their first cell. Blocked cells
//! get [`NO_COMPONENT`]. Time is `O(W H α)`, memory is what the caller lends: one `u32` per
//! cell for labels and one per component for sizes ([`max_components`] bounds the latter).

use super::{Cell, Grid, GridError};
use crate::point::Point;
use crate::rng::Rng;
use core::num::NonZeroUsize;

/// Label of a blocked cell.
pub const NO_COMPONENT: u32 = u32::MAX;
const RESOLVED: u32 = 1 << 31;

/// Most 4-connected components a lattice of `cells` cells can have (a checkerboard):
/// a `sizes` buffer this long always suffices.
pub const fn max_components(cells: usize) -> usize {
    cells.div_ceil(2)
}

/// The components of one lattice: per-cell labels and per-component sizes.
#[derive(Debug)]
pub struct Components<'a> {
    labels: &'a [u32],
    sizes: &'a [u32],
    width: NonZeroUsize,
}

/// The root of `i`'s set, with path halving. Total: every label is a cell index no larger
/// than its own (a set's root is its smallest cell), so a label with no entry cannot occur,
/// and one is its own root; each step strictly decreases `i`, so `len` steps suffice.
fn find(labels: &mut [u32], mut i: u32) -> u32 {
    for _ in 0..labels.len() {
        let p = labels.get(i as usize).copied().unwrap_or(i);
        if p == i {
            break;
        }
        let gp = labels.get(p as usize).copied().unwrap_or(p);
        if let Some(slot) = labels.get_mut(i as usize) {
            *slot = gp;
        }
        i = gp;
    }
    i
}

fn union(labels: &mut [u32], a: u32, b: u32) {
    let ra = find(labels, a);
    let rb = find(labels, b);
    let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
    if lo != hi {
        if let Some(slot) = labels.get_mut(hi as usize) {
            *slot = lo;
        }
    }
}

/// Label the 4-connected free components of `lattice`.
///
/// `labels` needs at least `W * H` entries and `sizes` at least as many as there are
/// components (always enough: [`max_components`]`(W * H)`); shorter buffers are
/// [`GridError::BufferTooSmall`].
pub fn label_components<'a, G: Grid + ?Sized>(
    grid: &G,
    labels: &'a mut [u32],
    sizes: &'a mut [u32],
) -> Result<Components<'a>, GridError> {
    let n = grid.cells();
    let w = NonZeroUsize::new(grid.width() as usize).ok_or(GridError::ZeroSize)?;
    if n >= RESOLVED as usize {
        return Err(GridError::TooLarge { need: n, have: RESOLVED as usize - 1 });
    }
    let have = labels.len();
    let labels = labels.get_mut(..n).ok_or(GridError::BufferTooSmall { need: n, have })?;
    for (i, slot) in labels.iter_mut().enumerate() {
        *slot = if grid.is_free_index(i) { i as u32 } else { NO_COMPONENT };
    }
    for i in 0..n {
        if !grid.is_free_index(i) {
            continue;
        }
        if i % w != 0 && grid.is_free_index(i - 1) {
            union(labels, (i - 1) as u32, i as u32);
        }
        if i >= w.get() && grid.is_free_index(i - w.get()) {
            union(labels, (i - w.get()) as u32, i as u32);
        }
    }
    // Resolve in index order: a label points at a smaller index (its set's root, or a cell on
    // the way), which this pass has already resolved.
    let mut count: u32 = 0;
    for i in 0..labels.len() {
        let (done, rest) = labels.split_at_mut(i);
        let Some(slot) = rest.first_mut() else { break };
        let p = *slot;
        if p == NO_COMPONENT {
            continue;
        }
        *slot = match done.get(p as usize) {
            Some(&root) => root,
            None => {
                count += 1;
                RESOLVED | (count - 1)
            }
        };
    }
    let have = sizes.len();
    let sizes =
        sizes.get_mut(..count as usize).ok_or(GridError::BufferTooSmall { need: count as usize, have })?;
    sizes.iter_mut().for_each(|s| *s = 0);
    for slot in labels.iter_mut() {
        if *slot != NO_COMPONENT {
            *slot &= !RESOLVED;
            if let Some(s) = sizes.get_mut(*slot as usize) {
                *s += 1;
            }
        }
    }
    Ok(Components { labels, sizes, width: w })
}

impl Components<'_> {
    /// Number of components.
    pub fn count(&self) -> u32 {
        self.sizes.len() as u32
    }

    /// Per-cell labels in row-major order ([`NO_COMPONENT`] for blocked cells).
    pub fn labels(&self) -> &[u32] {
        self.labels
    }

    /// Cells in each component, indexed by component id.
    pub fn sizes(&self) -> &[u32] {
        self.sizes
    }

    /// The component of cell `(x, y)`, `None` if blocked or outside.
    pub fn label(&self, x: u32, y: u32) -> Option<u32> {
        if x as usize >= self.width.get() {
            return None;
        }
        let i = y as usize * self.width.get() + x as usize;
        self.labels.get(i).copied().filter(|&l| l != NO_COMPONENT)
    }

    /// The largest component `(id, size)`; ties go to the smaller id. `None` if every cell
    /// is blocked.
    pub fn largest(&self) -> Option<(u32, u32)> {
        let mut best: Option<(u32, u32)> = None;
        for (id, &s) in self.sizes.iter().enumerate() {
            if best.is_none_or(|(_, bs)| s > bs) {
                best = Some((id as u32, s));
            }
        }
        best
    }

    /// A uniformly random cell of component `id`: one [`Rng::below`] draw over its size,
    /// then a row-major scan to that cell.
    pub fn random_cell(&self, id: u32, rng: &mut Rng) -> Result<Cell, GridError> {
        let size = *self.sizes.get(id as usize).ok_or(GridError::NoSuchComponent)?;
        let mut k = rng.below(u64::from(size))?;
        for (i, &l) in self.labels.iter().enumerate() {
            if l == id {
                if k == 0 {
                    let w = self.width;
                    return Ok(((i % w) as u32, (i / w) as u32));
                }
                k -= 1;
            }
        }
        Err(GridError::NoSuchComponent)
    }

    /// A uniformly random point of component `id` (a random cell, then a uniform point in it;
    /// see [`super::sample::point_in_cell`]).
    pub fn random_point(&self, id: u32, rng: &mut Rng) -> Result<Point, GridError> {
        let cell = self.random_cell(id, rng)?;
        Ok(super::sample::point_in_cell(cell, rng))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;

    #[test]
    fn checkerboard_and_bars() {
        let mut l = Lattice32::new(4, 3).unwrap();
        // .@..
        // .@@.
        // ..@.
        for &(x, y) in &[(1, 0), (1, 1), (2, 1), (2, 2)] {
            l.set_blocked(x, y, true).unwrap();
        }
        let mut labels = [0u32; 12];
        let mut sizes = [0u32; 6];
        let c = label_components(&l, &mut labels, &mut sizes).unwrap();
        assert_eq!(c.count(), 2);
        assert_eq!(c.sizes(), &[4, 4]);
        assert_eq!(c.label(0, 2), Some(0));
        assert_eq!(c.label(3, 2), Some(1));
        assert_eq!(c.label(1, 0), None);
        assert_eq!(c.largest(), Some((0, 4)));

        let mut cb = Lattice32::new(5, 5).unwrap();
        for i in 0..25 {
            if i % 2 == 1 {
                cb.set_blocked_index(i, true).unwrap();
            }
        }
        let mut labels = [0u32; 25];
        let mut sizes = [0u32; max_components(25)];
        let c = label_components(&cb, &mut labels, &mut sizes).unwrap();
        assert_eq!(c.count(), 13);
        let mut few = [0u32; 12];
        let mut labels = [0u32; 25];
        assert_eq!(
            label_components(&cb, &mut labels, &mut few).unwrap_err(),
            GridError::BufferTooSmall { need: 13, have: 12 }
        );
    }

    #[test]
    fn random_cell_is_in_component() {
        let mut l = Lattice32::new(8, 8).unwrap();
        for y in 0..8 {
            l.set_blocked(4, y, true).unwrap();
        }
        let mut labels = [0u32; 64];
        let mut sizes = [0u32; 32];
        let c = label_components(&l, &mut labels, &mut sizes).unwrap();
        let mut rng = Rng::seed_from_u64(2);
        for _ in 0..200 {
            let (x, _) = c.random_cell(1, &mut rng).unwrap();
            assert!(x > 4);
            let p = c.random_point(0, &mut rng).unwrap();
            assert!(p.x < 4.0 && (0.0..8.0).contains(&p.y));
        }
    }
}
