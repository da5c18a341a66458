//! The summed-volume table: the blocked cells of any axis-aligned box of a `D`-dimensional
//! lattice in `2^D` reads (the `D`-dimensional form of [`crate::grid::sums`], the oracle's fast
//! path).
//!
//! Entry `(x_1, ..., x_D)` of the `(L_1 + 1) x ... x (L_D + 1)` table counts the blocked cells
//! with `i_k < x_k` on every axis. It is built by one prefix-sum pass per axis; a box's count
//! is the inclusion-exclusion over its `2^D` corners. Sums wrap modulo `2^32`, which is exact
//! for any box of fewer than `2^32` cells.

use super::VoxelGrid;
use crate::grid::GridError;

/// A summed-volume table in lent storage.
#[derive(Debug, Clone, Copy)]
pub struct VolumeSums<'a, const D: usize> {
    table: &'a [u32],
    /// The table's sides `L_k + 1`.
    sides: [usize; D],
}

impl<'a, const D: usize> VolumeSums<'a, D> {
    /// Entries a lattice of `dims` needs: the product of the `L_k + 1` (saturating).
    pub fn len_for(dims: &[u32; D]) -> usize {
        dims.iter().fold(1usize, |n, &l| n.saturating_mul(l as usize + 1))
    }

    /// The table of `grid`'s blocked cells, written into `storage` (at least
    /// [`VolumeSums::len_for`] entries, else [`GridError::BufferTooSmall`]).
    pub fn build<S: AsRef<[u32]>>(grid: &VoxelGrid<S, D>, storage: &'a mut [u32]) -> Result<Self, GridError> {
        let dims = grid.dims();
        let need = Self::len_for(&dims);
        let have = storage.len();
        let table = storage.get_mut(..need).ok_or(GridError::BufferTooSmall { need, have })?;
        let sides = dims.map(|l| l as usize + 1);
        // Entry x holds cell x - 1 when every x_k >= 1.
        for (t, out) in table.iter_mut().enumerate() {
            let mut cell = [0i64; D];
            let mut inside = true;
            let mut rest = t;
            for (c, &s) in cell.iter_mut().zip(sides.iter()) {
                let x = rest % s;
                rest /= s;
                inside &= x >= 1;
                *c = x as i64 - 1;
            }
            *out = u32::from(inside && !grid.is_free(&cell));
        }
        // One prefix-sum pass per axis, in increasing index order.
        let mut stride = 1usize;
        for &s in sides.iter() {
            for t in 0..need {
                if (t / stride) % s >= 1 {
                    let prev = table.get(t - stride).copied().unwrap_or(0);
                    if let Some(v) = table.get_mut(t) {
                        *v = v.wrapping_add(prev);
                    }
                }
            }
            stride *= s;
        }
        Ok(VolumeSums { table, sides })
    }

    /// A table that [`VolumeSums::build`] wrote earlier for a lattice of `dims`, read again
    /// (one table shared by many oracles). Only the length is checked
    /// ([`GridError::BufferTooSmall`]): another lattice's table gives wrong counts.
    pub fn from_table(dims: &[u32; D], table: &'a [u32]) -> Result<Self, GridError> {
        let need = Self::len_for(dims);
        let table = table.get(..need).ok_or(GridError::BufferTooSmall { need, have: table.len() })?;
        Ok(VolumeSums { table, sides: dims.map(|l| l as usize + 1) })
    }

    /// The sides of the lattice the table was built for.
    pub fn dims(&self) -> [u32; D] {
        self.sides.map(|s| s.saturating_sub(1) as u32)
    }

    /// The blocked cells in the box of cells `lo ..= hi` on every axis (both inside the
    /// lattice and `lo <= hi`; otherwise the count is of the box clamped to the table).
    pub fn blocked_in(&self, lo: &[u32; D], hi: &[u32; D]) -> u32 {
        let mut total = 0u32;
        for corner in 0u32..(1u32 << D) {
            let mut index = 0usize;
            let mut stride = 1usize;
            for (k, ((&a, &b), &s)) in lo.iter().zip(hi.iter()).zip(self.sides.iter()).enumerate() {
                // Bit k set: the lower face `a`; clear: past the upper face `b + 1`.
                let x = if corner >> k & 1 == 1 { a as usize } else { b as usize + 1 };
                index += x.min(s - 1) * stride;
                stride *= s;
            }
            let v = self.table.get(index).copied().unwrap_or(0);
            if corner.count_ones() % 2 == 0 {
                total = total.wrapping_add(v);
            } else {
                total = total.wrapping_sub(v);
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn boxes_count_like_a_scan() {
        let mut g = VoxelGrid::blank([0u32; 10], [5, 4, 6]).unwrap();
        let mut rng = Rng::seed_from_u64(8);
        for i in 0..120 {
            g.set_blocked_index(i, rng.chance(0.3)).unwrap();
        }
        let mut store = [0u32; 6 * 5 * 7];
        let sums = VolumeSums::build(&g, &mut store).unwrap();
        for _ in 0..300 {
            let a: [u32; 3] =
                [rng.below(5).unwrap() as u32, rng.below(4).unwrap() as u32, rng.below(6).unwrap() as u32];
            let b: [u32; 3] =
                [rng.below(5).unwrap() as u32, rng.below(4).unwrap() as u32, rng.below(6).unwrap() as u32];
            let lo = [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])];
            let hi = [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])];
            let mut scan = 0;
            for x in lo[0]..=hi[0] {
                for y in lo[1]..=hi[1] {
                    for z in lo[2]..=hi[2] {
                        scan += u32::from(!g.is_free(&[x, y, z].map(i64::from)));
                    }
                }
            }
            assert_eq!(sums.blocked_in(&lo, &hi), scan);
        }
        assert!(matches!(VolumeSums::build(&g, &mut store[..10]), Err(GridError::BufferTooSmall { .. })));
    }
}
