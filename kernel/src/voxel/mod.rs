//! D-dimensional lattices (SPEC 7, paper section III: cubes and hypercubes).
//!
//! A lattice is `L_1 x ... x L_D` cells, `D` fixed at compile time (a const generic, 1 to
//! [`MAX_DIM`]). Cell `(i_1, ..., i_D)` covers the product of the `[i_k, i_k + 1)`;
//! connectivity is `2D`-adjacency (cells sharing a face). The layers mirror the plane's:
//!
//! * this module: [`VoxelGrid`], the occupancy bits over any word storage, row-major with
//!   axis 1 fastest (so `D = 2` lays its bits out as [`crate::grid::BitGrid`] does);
//! * [`generate`]: the random generators of SPEC 1 in `D` dimensions;
//! * [`components`]: `2D`-connected components by union-find in lent buffers;
//! * [`sums`]: the summed-volume table (a box's blocked count in `2^D` reads);
//! * [`walk`]: the exact, edge- and corner-conservative walk of the diagonal closed loop;
//! * [`oracle`]: the counted LTI oracle with the box fast path (SPEC 7's eigenvalues);
//! * [`length`]: the closed-loop curve's length (RRT*'s edge cost);
//! * [`space`]: the lattice as a [`crate::space::Space`], so that the space planners (RRT,
//!   RRT-Connect, q-RRT with or without goal bias, q-RRT-Connect, q-FPS, RRT* and q-RRT*)
//!   plan on it.
//!
//! The plane's own modules ([`crate::grid`], [`crate::oracle`], [`crate::planner`]) are not
//! rewritten over this one: their outputs, goldens and firmware footprint stay as they were.
//! `tests/tests/voxel.rs` checks that this module's `D = 2` oracle answers as the plane's does.

pub mod components;
pub mod generate;
pub mod length;
pub mod oracle;
pub mod space;
pub mod sums;
pub mod walk;

pub use oracle::{Rates, VoxelOracle};
pub use space::VoxelSpace;

use crate::grid::lattice::MAX_SIDE;
use crate::grid::GridError;
use crate::math;

/// Most dimensions a voxel lattice may have (a corner crossing checks up to `2^D` cells).
pub const MAX_DIM: usize = 8;

/// A cell index `(i_1, ..., i_D)`.
pub type VoxelCell<const D: usize> = [u32; D];
/// A point of `[0, L_1) x ... x [0, L_D)`.
pub type VoxelPoint<const D: usize> = [f32; D];

/// A `L_1 x ... x L_D` occupancy lattice over word storage `S` (bit set = blocked; bit
/// `i % 32` of word `i / 32` is the cell of row-major index `i`; bits past the last cell are
/// zero).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct VoxelGrid<S, const D: usize> {
    dims: [u32; D],
    cells: usize,
    bits: S,
}

/// Words of storage for a lattice of `dims` (one bit a cell), or the error the constructors
/// give for it.
pub fn words_for_dims<const D: usize>(dims: &[u32; D]) -> Result<usize, GridError> {
    Ok(cells_of(dims)?.div_ceil(32))
}

/// The cell count of `dims`: [`GridError::ZeroSize`] for `D = 0` or a zero side,
/// [`GridError::TooLarge`] for a side over 65535, more than [`MAX_DIM`] axes or a product that
/// overflows.
pub fn cells_of<const D: usize>(dims: &[u32; D]) -> Result<usize, GridError> {
    if D == 0 || dims.contains(&0) {
        return Err(GridError::ZeroSize);
    }
    if D > MAX_DIM {
        return Err(GridError::TooLarge { need: D, have: MAX_DIM });
    }
    let mut n: usize = 1;
    for &l in dims {
        if l > MAX_SIDE {
            return Err(GridError::TooLarge { need: l as usize, have: MAX_SIDE as usize });
        }
        n = n.checked_mul(l as usize).ok_or(GridError::TooLarge { need: usize::MAX, have: 0 })?;
    }
    Ok(n)
}

impl<S: AsRef<[u32]>, const D: usize> VoxelGrid<S, D> {
    /// A read-only view of existing words laid out as this module describes: they must hold
    /// every cell ([`GridError::TooLarge`]) and no bit past the last ([`GridError::TrailingBits`]).
    pub fn from_words(bits: S, dims: [u32; D]) -> Result<Self, GridError> {
        let cells = cells_of(&dims)?;
        let have = bits.as_ref().len().saturating_mul(32);
        if cells > have {
            return Err(GridError::TooLarge { need: cells, have });
        }
        let full = cells / 32;
        let words = bits.as_ref();
        let tail_ok = match words.get(full) {
            Some(&w) if cells % 32 != 0 => w >> (cells % 32) == 0,
            Some(&w) => w == 0,
            None => true,
        };
        if !tail_ok || words.iter().skip(full + 1).any(|&w| w != 0) {
            return Err(GridError::TrailingBits);
        }
        Ok(VoxelGrid { dims, cells, bits })
    }

    /// The sides `L_1, ..., L_D`.
    #[inline]
    pub fn dims(&self) -> [u32; D] {
        self.dims
    }

    /// `L_1 x ... x L_D`.
    #[inline]
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// The word storage.
    pub fn words(&self) -> &[u32] {
        self.bits.as_ref()
    }

    /// The row-major index of a signed cell, `None` outside the lattice.
    #[inline]
    pub fn index(&self, cell: &[i64; D]) -> Option<usize> {
        let mut index: usize = 0;
        let mut stride: usize = 1;
        for (&c, &l) in cell.iter().zip(self.dims.iter()) {
            if c < 0 || c >= i64::from(l) {
                return None;
            }
            index += c as usize * stride;
            stride *= l as usize;
        }
        Some(index)
    }

    /// The cell of row-major index `i` (`None` past the end).
    pub fn cell_at(&self, mut i: usize) -> Option<VoxelCell<D>> {
        if i >= self.cells {
            return None;
        }
        let mut cell = [0u32; D];
        for (c, &l) in cell.iter_mut().zip(self.dims.iter()) {
            // Every side is at least 1 here (i < cells); checked, so no panic branch is linked.
            *c = i.checked_rem(l as usize)? as u32;
            i = i.checked_div(l as usize)?;
        }
        Some(cell)
    }

    /// Whether the cell of row-major index `i` is blocked (`true` past the end).
    #[inline]
    pub fn is_blocked_index(&self, i: usize) -> bool {
        if i >= self.cells {
            return true;
        }
        self.bits.as_ref().get(i / 32).is_none_or(|w| w >> (i % 32) & 1 == 1)
    }

    /// Whether signed cell `cell` is inside the lattice and free (outside is never free).
    #[inline]
    pub fn is_free(&self, cell: &[i64; D]) -> bool {
        self.index(cell).is_some_and(|i| !self.is_blocked_index(i))
    }

    /// Blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.bits.as_ref().iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The cell holding point `p`; [`GridError::PointOutside`] when a coordinate is outside
    /// `[0, L_k)` or not finite.
    pub fn cell_of(&self, p: &VoxelPoint<D>) -> Result<VoxelCell<D>, GridError> {
        let mut cell = [0u32; D];
        for ((c, &x), &l) in cell.iter_mut().zip(p.iter()).zip(self.dims.iter()) {
            if !(x >= 0.0 && x < l as f32) {
                return Err(GridError::PointOutside);
            }
            *c = math::to_u32_sat(math::floor(x));
            if *c >= l {
                return Err(GridError::PointOutside);
            }
        }
        Ok(cell)
    }

    /// Whether `p` lies inside the lattice in a free cell.
    pub fn point_is_free(&self, p: &VoxelPoint<D>) -> bool {
        self.cell_of(p).is_ok_and(|c| self.is_free(&c.map(i64::from)))
    }
}

impl<S: AsRef<[u32]> + AsMut<[u32]>, const D: usize> VoxelGrid<S, D> {
    /// A lattice of `dims` with every cell free in `bits` (which it clears); too few words is
    /// [`GridError::TooLarge`].
    pub fn blank(mut bits: S, dims: [u32; D]) -> Result<Self, GridError> {
        let cells = cells_of(&dims)?;
        let have = bits.as_ref().len().saturating_mul(32);
        if cells > have {
            return Err(GridError::TooLarge { need: cells, have });
        }
        bits.as_mut().fill(0);
        Ok(VoxelGrid { dims, cells, bits })
    }

    /// Resize to `dims` with every cell free (the storage stays).
    pub fn reset(&mut self, dims: [u32; D]) -> Result<(), GridError> {
        let cells = cells_of(&dims)?;
        let have = self.bits.as_ref().len().saturating_mul(32);
        if cells > have {
            return Err(GridError::TooLarge { need: cells, have });
        }
        self.bits.as_mut().fill(0);
        self.dims = dims;
        self.cells = cells;
        Ok(())
    }

    /// Block or free the cell of row-major index `i` ([`GridError::CellOutside`] past the end).
    pub fn set_blocked_index(&mut self, i: usize, blocked: bool) -> Result<(), GridError> {
        if i >= self.cells {
            return Err(GridError::CellOutside);
        }
        crate::grid::lattice::set_bit(self.bits.as_mut(), i, blocked)
    }

    /// Block or free `cell` ([`GridError::CellOutside`] outside the lattice).
    pub fn set_blocked(&mut self, cell: &VoxelCell<D>, blocked: bool) -> Result<(), GridError> {
        let i = self.index(&cell.map(i64::from)).ok_or(GridError::CellOutside)?;
        self.set_blocked_index(i, blocked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_round_trips_and_bounds() {
        let mut g = VoxelGrid::blank([0u32; 8], [4, 3, 5]).unwrap();
        assert_eq!(g.cells(), 60);
        for i in 0..60 {
            let c = g.cell_at(i).unwrap();
            assert_eq!(g.index(&c.map(i64::from)), Some(i));
        }
        assert_eq!(g.index(&[4, 0, 0]), None);
        assert_eq!(g.index(&[0, -1, 0]), None);
        g.set_blocked(&[3, 2, 4], true).unwrap();
        assert!(!g.is_free(&[3, 2, 4]) && g.is_free(&[3, 2, 3]) && !g.is_free(&[0, 0, 5]));
        assert_eq!(g.blocked_count(), 1);
        assert_eq!(g.cell_of(&[3.5, 2.0, 4.99]), Ok([3, 2, 4]));
        assert_eq!(g.cell_of(&[4.0, 0.0, 0.0]), Err(GridError::PointOutside));
        assert_eq!(g.cell_of(&[f32::NAN, 0.0, 0.0]), Err(GridError::PointOutside));
        assert!(matches!(VoxelGrid::blank([0u32; 1], [4, 3, 5]), Err(GridError::TooLarge { .. })));
        assert_eq!(VoxelGrid::blank([0u32; 1], [4, 0]), Err(GridError::ZeroSize));
        assert_eq!(VoxelGrid::<_, 2>::from_words([1u32 << 20], [4, 5]), Err(GridError::TrailingBits));
        assert!(matches!(cells_of(&[1u32; 9]), Err(GridError::TooLarge { need: 9, .. })));
        assert!(matches!(cells_of(&[65535u32; 6]), Err(GridError::TooLarge { .. })));
    }
}
