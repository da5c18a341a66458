//! The LTI oracle on a `D`-dimensional lattice (SPEC 7): the closed loop is
//! `diag(lambda_1, ..., lambda_D)`, each axis moves monotonically,
//! `x_k(s) = t_k + e^{lambda_k s} (p_k - t_k)`, and `reach(p, t)` holds when every cell the
//! curve enters for `s` in `[0, inf]` (so `t`'s cell too) is inside the lattice and free.
//!
//! Each axis's crossing times are the plane's LTI clock
//! (`s = ln((k - t) / (p - t)) / lambda`); [`super::walk`] merges them. With a summed-volume
//! table ([`super::sums`]) the oracle takes the plane's fast paths
//! ([`crate::oracle::FastLtiOracle`]): a blocked end cell is `false` without a walk, and a
//! free box of cells between the two ends is `true` without one (every entered cell lies in
//! that box).

use super::sums::VolumeSums;
use super::walk::free_walk;
use super::{VoxelGrid, VoxelPoint};
use crate::grid::GridError;
use crate::oracle::exact::LtiClock;
use crate::oracle::{FastPaths, OracleError, SystemError};

/// The closed loop's eigenvalues `lambda_1, ..., lambda_D` (all finite and negative).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Rates<const D: usize>([f32; D]);

impl<const D: usize> Rates<D> {
    /// SPEC 7's default: `-2.7` on odd axes and `-4` on even ones (1-based), so `D = 2` is the
    /// paper's `diag(-2.7, -4)` (section V-A).
    pub fn spec() -> Self {
        Rates(core::array::from_fn(|k| if k % 2 == 0 { -2.7 } else { -4.0 }))
    }

    /// Given rates: a NaN or infinite one is [`SystemError::NotFinite`], one that is not
    /// negative [`SystemError::Unstable`].
    pub fn new(rates: [f32; D]) -> Result<Self, SystemError> {
        if rates.iter().any(|l| !l.is_finite()) {
            return Err(SystemError::NotFinite);
        }
        if rates.iter().any(|&l| l >= 0.0) {
            return Err(SystemError::Unstable);
        }
        Ok(Rates(rates))
    }

    /// The eigenvalues.
    pub fn get(&self) -> [f32; D] {
        self.0
    }
}

impl<const D: usize> Default for Rates<D> {
    fn default() -> Self {
        Self::spec()
    }
}

/// The perfect LTI oracle on a `D`-dimensional lattice, counting every query, with the fast
/// paths when it has a summed-volume table.
#[derive(Debug, Clone)]
pub struct VoxelOracle<'a, S, const D: usize> {
    grid: &'a VoxelGrid<S, D>,
    sums: Option<VolumeSums<'a, D>>,
    rates: Rates<D>,
    evaluations: u64,
    paths: FastPaths,
}

impl<'a, S: AsRef<[u32]>, const D: usize> VoxelOracle<'a, S, D> {
    /// An oracle that walks every query whose end cells are free.
    pub fn new(grid: &'a VoxelGrid<S, D>, rates: Rates<D>) -> Self {
        VoxelOracle { grid, sums: None, rates, evaluations: 0, paths: FastPaths::default() }
    }

    /// An oracle with the box fast path, its table written into `storage`
    /// ([`VolumeSums::len_for`] entries, else [`GridError::BufferTooSmall`]).
    pub fn with_sums(
        grid: &'a VoxelGrid<S, D>,
        rates: Rates<D>,
        storage: &'a mut [u32],
    ) -> Result<Self, GridError> {
        let sums = VolumeSums::build(grid, storage)?;
        Ok(VoxelOracle { grid, sums: Some(sums), rates, evaluations: 0, paths: FastPaths::default() })
    }

    /// An oracle over a table already built for `grid` ([`VolumeSums::from_table`]); a table
    /// of other sides is [`GridError::TooLarge`].
    pub fn with_table(
        grid: &'a VoxelGrid<S, D>,
        rates: Rates<D>,
        sums: VolumeSums<'a, D>,
    ) -> Result<Self, GridError> {
        if sums.dims() != grid.dims() {
            return Err(GridError::TooLarge { need: grid.cells(), have: VolumeSums::len_for(&sums.dims()) });
        }
        Ok(VoxelOracle { grid, sums: Some(sums), rates, evaluations: 0, paths: FastPaths::default() })
    }

    /// The lattice.
    pub fn grid(&self) -> &'a VoxelGrid<S, D> {
        self.grid
    }

    /// The eigenvalues in use.
    pub fn rates(&self) -> Rates<D> {
        self.rates
    }

    /// Queries answered so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// How the queries so far were answered.
    pub fn fast_paths(&self) -> FastPaths {
        self.paths
    }

    /// One counted query `reach(p, t)`; a point outside the lattice (or not finite) is
    /// [`OracleError::PointOutside`].
    pub fn query(&mut self, p: &VoxelPoint<D>, t: &VoxelPoint<D>) -> Result<bool, OracleError> {
        self.evaluations += 1;
        let outside = |_| OracleError::PointOutside;
        let pc = self.grid.cell_of(p).map_err(outside)?;
        let tc = self.grid.cell_of(t).map_err(outside)?;
        if !self.grid.is_free(&tc.map(i64::from)) {
            self.paths.target_blocked += 1;
            return Ok(false);
        }
        if !self.grid.is_free(&pc.map(i64::from)) {
            self.paths.start_blocked += 1;
            return Ok(false);
        }
        if let Some(sums) = &self.sums {
            let mut lo = pc;
            let mut hi = tc;
            for (a, b) in lo.iter_mut().zip(hi.iter_mut()) {
                if *a > *b {
                    core::mem::swap(a, b);
                }
            }
            if sums.blocked_in(&lo, &hi) == 0 {
                self.paths.free_box += 1;
                return Ok(true);
            }
        }
        self.paths.walks += 1;
        let rates = self.rates.0;
        let clock = |k: usize| LtiClock(rates.get(k).copied().unwrap_or(-1.0));
        Ok(free_walk(self.grid, clock, p, t, &pc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_are_checked_and_spec_alternates() {
        assert_eq!(Rates::<4>::spec().get(), [-2.7, -4.0, -2.7, -4.0]);
        assert_eq!(Rates::new([-1.0, f32::NAN]), Err(SystemError::NotFinite));
        assert_eq!(Rates::new([-1.0, 0.0]), Err(SystemError::Unstable));
    }

    #[test]
    fn fast_paths_answer_as_the_walk() {
        let mut g = VoxelGrid::blank([0u32; 16], [8, 8, 8]).unwrap();
        let mut rng = crate::rng::Rng::seed_from_u64(4);
        for i in 0..512 {
            g.set_blocked_index(i, rng.chance(0.2)).unwrap();
        }
        let mut store = [0u32; 729];
        let mut fast = VoxelOracle::with_sums(&g, Rates::spec(), &mut store).unwrap();
        let mut slow = VoxelOracle::new(&g, Rates::spec());
        for _ in 0..2000 {
            let p: [f32; 3] = core::array::from_fn(|_| rng.unit_f32() * 8.0);
            let t: [f32; 3] = core::array::from_fn(|_| rng.unit_f32() * 8.0);
            assert_eq!(fast.query(&p, &t), slow.query(&p, &t));
        }
        let paths = fast.fast_paths();
        assert!(paths.free_box > 0 && paths.walks > 0 && paths.target_blocked > 0);
        assert_eq!(fast.evaluations(), 2000);
        assert_eq!(slow.query(&[8.0, 0.0, 0.0], &[1.0, 1.0, 1.0]), Err(OracleError::PointOutside));
    }
}
