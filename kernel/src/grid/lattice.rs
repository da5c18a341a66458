//! The occupancy lattice (SPEC section 1): `W x H` cells, one bit each, over any word storage.
//!
//! [`BitGrid<S>`] keeps its bits in `S`: a fixed array `[u32; WORDS]` ([`Lattice<WORDS>`],
//! never allocates, capacity in the type), caller-lent words (`&mut [u32]`, a host `Vec`), or
//! read-only words (`&'static [u32]` in flash, through [`BitGrid::from_words`]). The actual
//! `W x H` is chosen at run time up to the storage's capacity. [`words_for`] turns a cell count
//! into words: `Lattice<{ words_for(32 * 32) }>` is 128 bytes of bits.
//!
//! Bit `i % 32` of word `i / 32` is the cell with row-major index `i`; set = blocked. Bits
//! past `W x H` are always zero (the constructors check or establish it).

use super::{Cell, Grid, GridError};
use crate::point::Point;

/// Words of storage needed for `cells` cells (one bit each).
pub const fn words_for(cells: usize) -> usize {
    cells.div_ceil(32)
}

/// A lattice whose bits live in a fixed array of `WORDS` words (capacity `WORDS * 32` cells).
pub type Lattice<const WORDS: usize> = BitGrid<[u32; WORDS]>;
/// A lattice for microcontroller builds: up to 32 x 32 cells (136 bytes).
pub type Lattice32 = Lattice<{ words_for(32 * 32) }>;
/// A lattice for the paper's experiments: up to 72 x 72 cells.
pub type Lattice72 = Lattice<{ words_for(72 * 72) }>;
/// A lattice of up to 256 x 257 cells (8 KiB of bits).
pub type Lattice256 = Lattice<{ words_for(256 * 257) }>;

/// Largest side the kernel accepts (coordinates stay exact in `f32` far beyond it).
pub const MAX_SIDE: u32 = u16::MAX as u32;

/// A `W x H` occupancy grid over word storage `S`. Bit set = blocked.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct BitGrid<S> {
    width: u32,
    height: u32,
    bits: S,
}

impl<const WORDS: usize> BitGrid<[u32; WORDS]> {
    /// Most cells this type can hold.
    pub const CAPACITY: usize = WORDS * 32;

    /// A `width x height` lattice with every cell free. Zero sizes are
    /// [`GridError::ZeroSize`]; more cells than [`Self::CAPACITY`] (or a side over 65535) is
    /// [`GridError::TooLarge`].
    pub fn new(width: u32, height: u32) -> Result<Self, GridError> {
        check_size(width, height, WORDS)?;
        Ok(BitGrid { width, height, bits: [0; WORDS] })
    }
}

impl<S: AsRef<[u32]>> BitGrid<S> {
    /// A read-only view of existing words (a bitmap in flash, for example), laid out as this
    /// module describes. The storage must hold `W x H` bits ([`GridError::TooLarge`]) and have
    /// no bit set past them ([`GridError::TrailingBits`]): the check is `O(words)`, once.
    pub fn from_words(bits: S, width: u32, height: u32) -> Result<Self, GridError> {
        check_size(width, height, bits.as_ref().len())?;
        let g = BitGrid { width, height, bits };
        let cells = g.cells();
        let words = g.bits.as_ref();
        let full = cells / 32;
        let tail_ok = match words.get(full) {
            Some(&w) if cells % 32 != 0 => w >> (cells % 32) == 0,
            Some(&w) => w == 0,
            None => true,
        };
        if !tail_ok || words.iter().skip(full + 1).any(|&w| w != 0) {
            return Err(GridError::TrailingBits);
        }
        Ok(g)
    }

    /// Most cells the storage can hold.
    #[inline]
    pub fn capacity(&self) -> usize {
        self.bits.as_ref().len() * 32
    }

    /// Number of columns `W`.
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows `H`.
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// `W * H`.
    #[inline]
    pub fn cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The bit words (row-major, bit set = blocked).
    #[inline]
    pub fn words(&self) -> &[u32] {
        self.bits.as_ref()
    }

    /// Row-major index of cell `(x, y)` if it is inside the lattice.
    #[inline]
    pub fn index(&self, x: u32, y: u32) -> Option<usize> {
        if x < self.width && y < self.height {
            Some(y as usize * self.width as usize + x as usize)
        } else {
            None
        }
    }

    /// The cell with row-major index `i`.
    #[inline]
    pub fn cell_at(&self, i: usize) -> Option<Cell> {
        if i < self.cells() {
            // `checked_*`: the width is never 0, but the division must not carry a panic branch.
            let w = self.width as usize;
            Some((i.checked_rem(w)? as u32, i.checked_div(w)? as u32))
        } else {
            None
        }
    }

    /// Whether the cell with row-major index `i` is blocked (`false` past the end).
    #[inline]
    pub fn is_blocked_index(&self, i: usize) -> bool {
        match self.bits.as_ref().get(i / 32) {
            Some(w) => (w >> (i % 32)) & 1 == 1,
            None => false,
        }
    }

    /// Whether signed cell `(x, y)` is blocked; a cell outside the lattice counts as blocked
    /// (the exact complement of [`Grid::is_free`]).
    #[inline]
    pub fn is_blocked(&self, x: i64, y: i64) -> bool {
        !self.is_free(x, y)
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        // Bits past `cells()` are always zero, so a popcount of the words is exact.
        self.bits.as_ref().iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The cell containing `p` ([`Grid::cell_of`]).
    pub fn cell_of(&self, p: Point) -> Result<Cell, GridError> {
        Grid::cell_of(self, p)
    }
}

impl<S: AsRef<[u32]> + AsMut<[u32]>> BitGrid<S> {
    /// A `width x height` lattice with every cell free, over caller-lent words (`&mut [u32]`,
    /// or a host `Vec<u32>` of [`words_for`]`(W * H)` words).
    pub fn with_storage(bits: S, width: u32, height: u32) -> Result<Self, GridError> {
        check_size(width, height, bits.as_ref().len())?;
        let mut g = BitGrid { width, height, bits };
        g.clear();
        Ok(g)
    }

    /// Block or free cell `(x, y)`; [`GridError::CellOutside`] outside the lattice.
    pub fn set_blocked(&mut self, x: u32, y: u32, blocked: bool) -> Result<(), GridError> {
        let i = self.index(x, y).ok_or(GridError::CellOutside)?;
        self.set_blocked_index(i, blocked)
    }

    /// Block or free the cell with row-major index `i`.
    pub fn set_blocked_index(&mut self, i: usize, blocked: bool) -> Result<(), GridError> {
        if i >= self.cells() {
            return Err(GridError::CellOutside);
        }
        set_bit(self.bits.as_mut(), i, blocked)
    }

    /// Free every cell.
    pub fn clear(&mut self) {
        self.bits.as_mut().iter_mut().for_each(|w| *w = 0);
    }

    /// Change the size to `width x height` with every cell free.
    pub fn reset(&mut self, width: u32, height: u32) -> Result<(), GridError> {
        check_size(width, height, self.bits.as_ref().len())?;
        self.width = width;
        self.height = height;
        self.clear();
        Ok(())
    }
}

impl<S: AsRef<[u32]>> Grid for BitGrid<S> {
    #[inline]
    fn width(&self) -> u32 {
        self.width
    }

    #[inline]
    fn height(&self) -> u32 {
        self.height
    }

    #[inline]
    fn is_free(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return false;
        }
        !self.is_blocked_index(y as usize * self.width as usize + x as usize)
    }

    #[inline]
    fn is_free_index(&self, i: usize) -> bool {
        i < self.cells() && !self.is_blocked_index(i)
    }
}

fn check_size(width: u32, height: u32, words: usize) -> Result<(), GridError> {
    if width == 0 || height == 0 {
        return Err(GridError::ZeroSize);
    }
    let need = width as usize * height as usize;
    let have = words.saturating_mul(32);
    if width > MAX_SIDE || height > MAX_SIDE || need > have {
        return Err(GridError::TooLarge { need, have });
    }
    Ok(())
}

/// Set or clear bit `i % 32` of word `i / 32` of `words` (the cell of row-major index `i`, in
/// the plane's lattices and [`crate::voxel`]'s); [`GridError::CellOutside`] past the words.
#[inline]
pub(crate) fn set_bit(words: &mut [u32], i: usize, on: bool) -> Result<(), GridError> {
    let w = words.get_mut(i / 32).ok_or(GridError::CellOutside)?;
    let mask = 1u32 << (i % 32);
    if on {
        *w |= mask;
    } else {
        *w &= !mask;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_bits() {
        let mut l = Lattice32::new(32, 32).unwrap();
        assert_eq!(Lattice32::new(33, 32), Err(GridError::TooLarge { need: 33 * 32, have: 1024 }));
        assert_eq!(Lattice32::new(0, 3), Err(GridError::ZeroSize));
        l.set_blocked(31, 31, true).unwrap();
        l.set_blocked(0, 1, true).unwrap();
        assert!(l.is_blocked(31, 31));
        assert!(!l.is_free(0, 1) && l.is_blocked(0, 1));
        assert!(l.is_free(1, 1));
        assert!(!l.is_free(-1, 0) && l.is_blocked(-1, 0));
        assert!(!l.is_free(32, 0));
        assert_eq!(l.blocked_count(), 2);
        assert_eq!(l.set_blocked(32, 0, true), Err(GridError::CellOutside));
        assert_eq!(l.cell_of(Point::new(31.99, 0.0)), Ok((31, 0)));
        assert_eq!(l.cell_of(Point::new(32.0, 0.0)), Err(GridError::PointOutside));
        assert_eq!(l.cell_of(Point::new(f32::NAN, 0.0)), Err(GridError::PointOutside));
    }

    #[test]
    fn borrowed_and_read_only_storage() {
        // A 5 x 3 bitmap "in flash": cells 1 and 14 blocked.
        static WORDS: [u32; 1] = [(1 << 1) | (1 << 14)];
        let g = BitGrid::from_words(&WORDS[..], 5, 3).unwrap();
        assert!(g.is_blocked(1, 0) && g.is_blocked(4, 2) && g.is_free(0, 0));
        assert_eq!(g.blocked_count(), 2);
        static DIRTY: [u32; 1] = [1 << 15];
        assert_eq!(BitGrid::from_words(&DIRTY[..], 5, 3), Err(GridError::TrailingBits));
        static SHORT: [u32; 1] = [0];
        assert!(matches!(BitGrid::from_words(&SHORT[..], 8, 5), Err(GridError::TooLarge { .. })));
        let mut lent = [u32::MAX; 2];
        let mut m = BitGrid::with_storage(&mut lent[..], 8, 8).unwrap();
        assert_eq!(m.blocked_count(), 0);
        m.set_blocked(7, 7, true).unwrap();
        assert!(m.is_blocked_index(63));
    }

    #[test]
    fn small_lattice_is_under_a_kib() {
        assert!(core::mem::size_of::<Lattice32>() < 1024);
    }
}
