//! Random `D`-dimensional lattices from `(L_1, ..., L_D, r, seed)` (SPEC 7: SPEC 1's generators
//! carry over). The cells are drawn by row-major index exactly as the plane's
//! [`crate::grid::generate`] draws them (Floyd's sampling over the lattice's own bits, or one
//! Bernoulli draw per cell), so a `D = 2` lattice is the plane's lattice cell for cell;
//! [`Generator::Authors`] keeps `(0, ..., 0)` (index 0) and `(L_1 - 1, ..., L_D - 1)` (the last
//! index) free.

use super::VoxelGrid;
use crate::grid::generate::{check_concentration, fill, Generator, IndexBits};
use crate::grid::GridError;
use crate::rng::Rng;

impl<S: AsRef<[u32]> + AsMut<[u32]>, const D: usize> IndexBits for VoxelGrid<S, D> {
    #[inline]
    fn is_blocked_index(&self, i: usize) -> bool {
        VoxelGrid::is_blocked_index(self, i)
    }
    #[inline]
    fn set_blocked_index(&mut self, i: usize, blocked: bool) -> Result<(), GridError> {
        VoxelGrid::set_blocked_index(self, i, blocked)
    }
}

/// Fill `lattice` (resized to `dims`) with a random lattice of concentration `r`; `r` outside
/// `[0, 1]` or NaN is [`GridError::ConcentrationOutOfRange`].
pub fn random_voxels<S: AsRef<[u32]> + AsMut<[u32]>, const D: usize>(
    lattice: &mut VoxelGrid<S, D>,
    dims: [u32; D],
    r: f32,
    generator: Generator,
    rng: &mut Rng,
) -> Result<(), GridError> {
    check_concentration(r)?;
    lattice.reset(dims)?;
    let n = lattice.cells();
    fill(lattice, n, r, generator, rng)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::generate::random_lattice;
    use crate::grid::Lattice72;

    #[test]
    fn plane_lattices_are_the_grids_cell_for_cell() {
        for g in [Generator::Exact, Generator::Authors, Generator::Bernoulli] {
            let mut plane = Lattice72::new(1, 1).unwrap();
            random_lattice(&mut plane, 30, 17, 0.4, g, &mut Rng::seed_from_u64(3)).unwrap();
            let mut vox = VoxelGrid::blank([0u32; 200], [1, 1]).unwrap();
            random_voxels(&mut vox, [30, 17], 0.4, g, &mut Rng::seed_from_u64(3)).unwrap();
            for i in 0..30 * 17 {
                assert_eq!(plane.is_blocked_index(i), vox.is_blocked_index(i), "{g:?} {i}");
            }
        }
    }

    #[test]
    fn authors_corners_stay_free_in_3d() {
        let mut vox = VoxelGrid::blank([0u32; 40], [5, 6, 7]).unwrap();
        random_voxels(&mut vox, [5, 6, 7], 1.0, Generator::Authors, &mut Rng::seed_from_u64(1)).unwrap();
        assert_eq!(vox.blocked_count(), 5 * 6 * 7 - 2);
        assert!(vox.is_free(&[0, 0, 0]) && vox.is_free(&[4, 5, 6]));
        random_voxels(&mut vox, [5, 6, 7], 0.25, Generator::Exact, &mut Rng::seed_from_u64(1)).unwrap();
        assert_eq!(vox.blocked_count(), 53); // round(0.25 * 210) = 52.5 -> 53
        assert_eq!(
            random_voxels(&mut vox, [5, 6, 7], 1.5, Generator::Exact, &mut Rng::seed_from_u64(1)),
            Err(GridError::ConcentrationOutOfRange)
        );
    }
}
