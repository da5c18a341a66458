//! The grid layer (SPEC section 1): occupancy lattices, Moving AI maps and scenarios, random lattices,
//! 4-connected components, uniform sampling and exact cell walks.
//!
//! Everything above this layer sees a map only through the read-only [`Grid`] trait: width,
//! height and "is this signed cell inside and free". [`BitGrid`] (alias [`Lattice`] for a
//! fixed-capacity array) implements it over any word storage, so a bitmap kept in flash
//! (`BitGrid<&'static [u32]>`, see [`BitGrid::from_words`]) or a large host buffer
//! (`BitGrid<Vec<u32>>`) plans exactly like an array on the stack.
//!
//! Cell `(i, j)` covers `[i, i+1) x [j, j+1)`; `x` is the column, `y` the row.

pub mod components;
pub mod generate;
pub mod lattice;
pub mod map;
pub mod sample;
pub mod scen;
pub mod sums;
pub mod walk;

pub use lattice::{words_for, BitGrid, Lattice, Lattice256, Lattice32, Lattice72};

use crate::point::Point;
use crate::rng::RngError;
use core::fmt;

/// A cell index `(x, y)`: column and row.
pub type Cell = (u32, u32);

/// A read-only occupancy grid: the one thing the oracle and the planners ask of a map.
///
/// Implement it for any storage (a bitmap in flash, a run-length map, a view into a larger
/// map); [`BitGrid`] is the kernel's own implementation.
pub trait Grid {
    /// Number of columns `W` (at least 1).
    fn width(&self) -> u32;
    /// Number of rows `H` (at least 1).
    fn height(&self) -> u32;
    /// Whether signed cell `(x, y)` is inside the grid and free. A cell outside the grid is
    /// never free (SPEC 2: the curve must stay inside).
    fn is_free(&self, x: i64, y: i64) -> bool;

    /// `W * H`.
    #[inline]
    fn cells(&self) -> usize {
        self.width() as usize * self.height() as usize
    }

    /// Whether the cell with row-major index `i` is free (`false` past the end).
    #[inline]
    fn is_free_index(&self, i: usize) -> bool {
        let w = self.width() as usize;
        match (i.checked_rem(w), i.checked_div(w)) {
            (Some(x), Some(y)) if i < self.cells() => self.is_free(x as i64, y as i64),
            _ => false,
        }
    }

    /// The cell containing point `p`; [`GridError::PointOutside`] if `p` is not in
    /// `[0, W) x [0, H)` or not finite.
    fn cell_of(&self, p: Point) -> Result<Cell, GridError> {
        let (w, h) = (self.width(), self.height());
        let inside = p.x >= 0.0 && p.y >= 0.0 && p.x < w as f32 && p.y < h as f32;
        if !inside {
            return Err(GridError::PointOutside);
        }
        let cx = crate::math::to_u32_sat(crate::math::floor(p.x));
        let cy = crate::math::to_u32_sat(crate::math::floor(p.y));
        if cx >= w || cy >= h {
            return Err(GridError::PointOutside);
        }
        Ok((cx, cy))
    }

    /// Whether `p` lies in `[0, W) x [0, H)` in a free cell.
    fn point_is_free(&self, p: Point) -> bool {
        self.cell_of(p).is_ok_and(|(x, y)| self.is_free(i64::from(x), i64::from(y)))
    }
}

/// Every way a grid operation can fail.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum GridError {
    /// A width or height of zero.
    ZeroSize,
    /// `W x H` cells do not fit: `need` cells against `have` (a side over 65535 counts as
    /// not fitting either).
    TooLarge {
        /// Cells asked for.
        need: usize,
        /// Cells the storage holds.
        have: usize,
    },
    /// A cell index outside the grid.
    CellOutside,
    /// A point outside `[0, W) x [0, H)`, or not finite.
    PointOutside,
    /// A concentration outside `[0, 1]` (or NaN).
    ConcentrationOutOfRange,
    /// A caller-lent buffer is too short.
    BufferTooSmall {
        /// Entries needed.
        need: usize,
        /// Entries lent.
        have: usize,
    },
    /// The component asked for does not exist (or has no cell).
    NoSuchComponent,
    /// Word storage handed to [`BitGrid::from_words`] has bits set past `W x H`.
    TrailingBits,
    /// The random generator failed.
    Rng(RngError),
}

impl From<RngError> for GridError {
    fn from(e: RngError) -> Self {
        GridError::Rng(e)
    }
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::ZeroSize => f.write_str("a grid needs a width and a height of at least 1"),
            GridError::TooLarge { need, have } => {
                write!(
                    f,
                    "{need} cells do not fit in a grid of capacity {have} cells (or a side is over 65535)"
                )
            }
            GridError::CellOutside => f.write_str("cell outside the grid"),
            GridError::PointOutside => f.write_str("point outside the map (or not finite)"),
            GridError::ConcentrationOutOfRange => f.write_str("concentration must lie in [0, 1]"),
            GridError::BufferTooSmall { need, have } => {
                write!(f, "buffer too small: {need} entries needed, {have} lent")
            }
            GridError::NoSuchComponent => f.write_str("no such component"),
            GridError::TrailingBits => f.write_str("bitmap has blocked bits past the last cell"),
            GridError::Rng(e) => fmt::Display::fmt(e, f),
        }
    }
}

impl core::error::Error for GridError {}
