//! Random lattices from `(W, H, r, seed)` (SPEC section 1).
//!
//! * [`Generator::Exact`] (default): exactly `round(r W H)` distinct cells blocked, uniformly
//!   without replacement. Robert Floyd's sampling algorithm
//!   uses the lattice's own bits as the "already chosen" set, so it needs no extra memory and
//!   draws exactly `round(r W H)` integers. `round` is computed in `f64`
//!   (half away from zero).
//! * [`Generator::Bernoulli`]: every cell blocked independently with probability `r` (the
//!   paper's text), one [`Rng::chance`] per cell in row-major order.
//! * [`Generator::Authors`]: what the authors' code ran (SPEC 1 `authors`): `floor(r W H)`
//!   distinct cells blocked, uniformly without replacement among all cells except the two
//!   corners `(0, 0)` and `(W-1, H-1)`, which stay free (at most `W H - 2` blocked). Floyd's
//!   algorithm again, over the cells between the corners in row-major order.

use super::{BitGrid, GridError};
use crate::rng::Rng;

/// Which random-lattice model to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Generator {
    /// Exactly `round(r W H)` blocked cells.
    #[default]
    Exact,
    /// Each cell blocked with probability `r`.
    Bernoulli,
    /// The authors' code: `floor(r W H)` blocked cells, never the corners `(0, 0)` and
    /// `(W-1, H-1)`.
    Authors,
}

/// Number of cells [`Generator::Exact`] blocks: `round(r * cells)`.
pub fn exact_blocked_count(r: f32, cells: usize) -> Result<usize, GridError> {
    check_concentration(r)?;
    let k = crate::math::f64m::round(f64::from(r) * cells as f64);
    Ok((k as usize).min(cells))
}

/// Number of cells [`Generator::Authors`] blocks: `floor(r * cells)`, at most the cells
/// other than the two corners.
pub fn authors_blocked_count(r: f32, cells: usize) -> Result<usize, GridError> {
    check_concentration(r)?;
    let k = crate::math::f64m::floor(f64::from(r) * cells as f64);
    Ok((k as usize).min(cells.saturating_sub(2)))
}

pub(crate) fn check_concentration(r: f32) -> Result<(), GridError> {
    if (0.0..=1.0).contains(&r) {
        Ok(())
    } else {
        Err(GridError::ConcentrationOutOfRange)
    }
}

/// Cells addressed by row-major index: what Floyd's sampling reads and writes (the plane's
/// [`BitGrid`] and [`crate::voxel::VoxelGrid`]).
pub(crate) trait IndexBits {
    /// Whether the cell of index `i` is blocked.
    fn is_blocked_index(&self, i: usize) -> bool;
    /// Block or free the cell of index `i`.
    fn set_blocked_index(&mut self, i: usize, blocked: bool) -> Result<(), GridError>;
}

impl<S: AsRef<[u32]> + AsMut<[u32]>> IndexBits for BitGrid<S> {
    #[inline]
    fn is_blocked_index(&self, i: usize) -> bool {
        BitGrid::is_blocked_index(self, i)
    }
    #[inline]
    fn set_blocked_index(&mut self, i: usize, blocked: bool) -> Result<(), GridError> {
        BitGrid::set_blocked_index(self, i, blocked)
    }
}

/// Block `k <= m` distinct cells, uniformly without replacement, among the row-major indices
/// `offset .. offset + m` (Floyd: for `j` in `m-k .. m`, pick `t` in `[0, j]`; block `t`, or
/// `j` if `t` is taken; the lattice's own bits are the "already chosen" set).
fn block_distinct<B: IndexBits + ?Sized>(
    lattice: &mut B,
    k: usize,
    offset: usize,
    m: usize,
    rng: &mut Rng,
) -> Result<(), GridError> {
    for j in m.saturating_sub(k)..m {
        let t = rng.below(j as u64 + 1)? as usize;
        let pick = if lattice.is_blocked_index(offset + t) { j } else { t };
        lattice.set_blocked_index(offset + pick, true)?;
    }
    Ok(())
}

/// Fill `lattice` (resized to `width x height`) with a random lattice of concentration `r`.
/// `r` outside `[0, 1]` or NaN is [`GridError::ConcentrationOutOfRange`].
pub fn random_lattice<S: AsRef<[u32]> + AsMut<[u32]>>(
    lattice: &mut BitGrid<S>,
    width: u32,
    height: u32,
    r: f32,
    generator: Generator,
    rng: &mut Rng,
) -> Result<(), GridError> {
    check_concentration(r)?;
    lattice.reset(width, height)?;
    let n = lattice.cells();
    fill(lattice, n, r, generator, rng)
}

/// Block the `n` cells of `lattice` (by row-major index) as `generator` does at concentration
/// `r` (already checked): the plane's lattices and [`crate::voxel`]'s share it.
pub(crate) fn fill<B: IndexBits + ?Sized>(
    lattice: &mut B,
    n: usize,
    r: f32,
    generator: Generator,
    rng: &mut Rng,
) -> Result<(), GridError> {
    match generator {
        Generator::Exact => block_distinct(lattice, exact_blocked_count(r, n)?, 0, n, rng)?,
        // Row-major index 0 is the corner (0, ..., 0) and n - 1 the opposite corner: the cells
        // 1..=n-2 lie between them (none in a single-cell lattice).
        Generator::Authors => {
            block_distinct(lattice, authors_blocked_count(r, n)?, 1, n.saturating_sub(2), rng)?
        }
        Generator::Bernoulli => {
            for i in 0..n {
                if rng.chance(r) {
                    lattice.set_blocked_index(i, true)?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice72;

    #[test]
    fn exact_blocks_exactly() {
        let mut l = Lattice72::new(1, 1).unwrap();
        let mut rng = Rng::seed_from_u64(5);
        for &(r, want) in &[(0.0f32, 0usize), (0.55, 2851), (1.0, 5184), (0.5, 2592)] {
            random_lattice(&mut l, 72, 72, r, Generator::Exact, &mut rng).unwrap();
            assert_eq!(l.blocked_count(), want, "r = {r}");
        }
        assert_eq!(
            random_lattice(&mut l, 72, 72, f32::NAN, Generator::Exact, &mut rng),
            Err(GridError::ConcentrationOutOfRange)
        );
        assert!(matches!(
            random_lattice(&mut l, 73, 72, 0.5, Generator::Exact, &mut rng),
            Err(GridError::TooLarge { .. })
        ));
    }

    #[test]
    fn authors_floor_and_free_corners() {
        let mut l = Lattice72::new(1, 1).unwrap();
        let mut rng = Rng::seed_from_u64(5);
        // floor(0.55 * 5184) = 2851 (2851.2), floor(0.5 * 5184) = 2592; r = 1 leaves the corners.
        for &(r, want) in &[(0.0f32, 0usize), (0.55, 2851), (0.45, 2332), (1.0, 5182), (0.999, 5178)] {
            random_lattice(&mut l, 72, 72, r, Generator::Authors, &mut rng).unwrap();
            assert_eq!(l.blocked_count(), want, "r = {r}");
            assert!(!l.is_blocked(0, 0) && !l.is_blocked(71, 71), "r = {r}");
        }
        // Every other cell can be blocked: over many lattices at r = 0.5 each of the cells next
        // to the corners is blocked about half the time.
        let mut hits = [0u32; 4];
        for _ in 0..400 {
            random_lattice(&mut l, 72, 72, 0.5, Generator::Authors, &mut rng).unwrap();
            for (h, (x, y)) in hits.iter_mut().zip([(1, 0), (0, 1), (70, 71), (71, 70)]) {
                *h += u32::from(l.is_blocked(x, y));
            }
        }
        assert!(hits.iter().all(|&h| (150..250).contains(&h)), "{hits:?}");
        for (w, h) in [(1, 1), (2, 1), (1, 3)] {
            random_lattice(&mut l, w, h, 1.0, Generator::Authors, &mut rng).unwrap();
            assert_eq!(l.blocked_count(), (w * h) as usize - (w * h).min(2) as usize);
        }
    }

    #[test]
    fn bernoulli_is_near_r() {
        let mut l = Lattice72::new(1, 1).unwrap();
        let mut rng = Rng::seed_from_u64(9);
        random_lattice(&mut l, 72, 72, 0.3, Generator::Bernoulli, &mut rng).unwrap();
        let share = l.blocked_count() as f64 / 5184.0;
        // 5184 cells: sd = sqrt(0.21/5184) = 0.0064; 5 sd.
        assert!((share - 0.3).abs() < 0.032, "{share}");
    }
}
