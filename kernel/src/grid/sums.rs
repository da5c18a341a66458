//! Blocked-cell counts over any axis-aligned box of cells in `O(1)`: a summed-area table in
//! caller-lent storage (the oracle's fast path, [`crate::oracle::FastLtiOracle`]).
//!
//! Entry `(x, y)` of the `(W + 1) x (H + 1)` table holds the number of blocked cells in
//! columns `0..x` and rows `0..y`; a box's count is four reads. Sums are kept modulo `2^32`
//! (wrapping), which is exact: no box holds `2^32` cells (`W, H <= 65535`).

use super::{Grid, GridError};

/// A summed-area table of a grid's blocked cells, in lent storage.
#[derive(Debug, Clone, Copy)]
pub struct BlockedSums<'a> {
    sums: &'a [u32],
    width: u32,
    height: u32,
}

impl<'a> BlockedSums<'a> {
    /// Entries a `width x height` grid's table needs: `(W + 1) (H + 1)`.
    pub fn len_for(width: u32, height: u32) -> usize {
        (width as usize + 1).saturating_mul(height as usize + 1)
    }

    /// The table of `grid`'s blocked cells, written into `storage` (at least
    /// [`BlockedSums::len_for`] entries, else [`GridError::BufferTooSmall`]).
    pub fn build<G: Grid + ?Sized>(grid: &G, storage: &'a mut [u32]) -> Result<Self, GridError> {
        let (width, height) = (grid.width(), grid.height());
        let stride = width as usize + 1;
        let need = Self::len_for(width, height);
        let have = storage.len();
        let table = storage.get_mut(..need).ok_or(GridError::BufferTooSmall { need, have })?;
        let (first, rest) = table.split_at_mut(stride.min(need));
        first.fill(0);
        // Row y + 1 = row y plus the running count of row y's blocked cells.
        let mut above: &[u32] = first;
        for (y, row) in rest.chunks_exact_mut(stride).enumerate() {
            // `run` counts row y's blocked cells in columns 0..x when entry x is written.
            let mut run = 0u32;
            for (x, (out, &up)) in row.iter_mut().zip(above.iter()).enumerate() {
                *out = up.wrapping_add(run);
                if x < width as usize && !grid.is_free(x as i64, y as i64) {
                    run = run.wrapping_add(1);
                }
            }
            above = row;
        }
        Ok(BlockedSums { sums: table, width, height })
    }

    /// A table that [`BlockedSums::build`] wrote earlier for a `width x height` grid, read
    /// again (to share one table between many oracles on the same grid). Only the length is
    /// checked ([`GridError::BufferTooSmall`]): a table of another grid gives wrong counts.
    pub fn from_table(width: u32, height: u32, table: &'a [u32]) -> Result<Self, GridError> {
        let need = Self::len_for(width, height);
        let sums = table.get(..need).ok_or(GridError::BufferTooSmall { need, have: table.len() })?;
        Ok(BlockedSums { sums, width, height })
    }

    /// The blocked cells in columns `x0..=x1`, rows `y0..=y1` (clamped to the grid; an empty
    /// or reversed box counts 0).
    pub fn blocked_in(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> u32 {
        let (x1, y1) = (x1.min(self.width.saturating_sub(1)), y1.min(self.height.saturating_sub(1)));
        if x0 > x1 || y0 > y1 {
            return 0;
        }
        let at = |x: u32, y: u32| -> u32 {
            let i = y as usize * (self.width as usize + 1) + x as usize;
            self.sums.get(i).copied().unwrap_or(0)
        };
        at(x1 + 1, y1 + 1).wrapping_sub(at(x0, y1 + 1)).wrapping_sub(at(x1 + 1, y0)).wrapping_add(at(x0, y0))
    }

    /// The grid size `(W, H)` the table covers.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;

    #[test]
    fn every_box_counts_like_a_scan() {
        let mut l = Lattice32::new(7, 5).unwrap();
        for (x, y) in [(0, 0), (3, 1), (3, 2), (6, 4), (2, 4), (5, 0)] {
            l.set_blocked(x, y, true).unwrap();
        }
        let mut storage = [0u32; 48];
        let sums = BlockedSums::build(&l, &mut storage).unwrap();
        for x0 in 0..7 {
            for x1 in x0..7 {
                for y0 in 0..5 {
                    for y1 in y0..5 {
                        let mut want = 0;
                        for x in x0..=x1 {
                            for y in y0..=y1 {
                                want += u32::from(!l.is_free(i64::from(x), i64::from(y)));
                            }
                        }
                        assert_eq!(sums.blocked_in(x0, y0, x1, y1), want, "{x0} {y0} {x1} {y1}");
                    }
                }
            }
        }
        assert_eq!(sums.blocked_in(4, 0, 2, 4), 0);
        assert_eq!(
            BlockedSums::build(&l, &mut [0u32; 47]).unwrap_err(),
            GridError::BufferTooSmall { need: 48, have: 47 }
        );
    }
}
