//! A `D`-dimensional lattice and its LTI oracle as a [`Space`] (SPEC 7 and 8): points of
//! `[0, L_1) x ... x [0, L_D)`, the Euclidean distance, straight-line interpolation clamped
//! into the lattice, and one oracle query per motion check. The space planners
//! ([`crate::space::planners`]) plan on it as on any space.

use super::oracle::VoxelOracle;
use super::VoxelPoint;
use crate::grid::sample::clamp_half_open;
use crate::math;
use crate::oracle::OracleError;
use crate::rng::Rng;
use crate::space::Space;

/// A voxel lattice [`Space`] over its oracle (which it borrows and whose counter it advances).
#[derive(Debug)]
pub struct VoxelSpace<'o, 'g, S, const D: usize> {
    oracle: &'o mut VoxelOracle<'g, S, D>,
    dims: [f32; D],
}

impl<'o, 'g, S: AsRef<[u32]>, const D: usize> VoxelSpace<'o, 'g, S, D> {
    /// The oracle's lattice as a space.
    pub fn new(oracle: &'o mut VoxelOracle<'g, S, D>) -> Self {
        let dims = oracle.grid().dims().map(|l| l as f32);
        VoxelSpace { oracle, dims }
    }

    /// The oracle.
    pub fn oracle(&self) -> &VoxelOracle<'g, S, D> {
        self.oracle
    }
}

/// Squared Euclidean distance, summed axis 1 first (for `D = 2` the plane's
/// [`crate::point::Point::dist2`]).
#[inline]
pub fn dist2<const D: usize>(a: &VoxelPoint<D>, b: &VoxelPoint<D>) -> f32 {
    a.iter().zip(b.iter()).fold(0.0, |s, (x, y)| s + (x - y) * (x - y))
}

impl<S: AsRef<[u32]>, const D: usize> Space for VoxelSpace<'_, '_, S, D> {
    type State = VoxelPoint<D>;

    /// A uniform point, one [`Rng::unit_f32`] per axis in axis order (for `D = 2` the plane's
    /// [`crate::grid::sample::uniform_point`], draw for draw).
    fn sample(&self, rng: &mut Rng) -> VoxelPoint<D> {
        let mut p = [0.0f32; D];
        for (x, &l) in p.iter_mut().zip(self.dims.iter()) {
            *x = clamp_half_open(rng.unit_f32() * l, 0.0, l);
        }
        p
    }

    fn distance(&self, a: &VoxelPoint<D>, b: &VoxelPoint<D>) -> f32 {
        math::exact::sqrt(dist2(a, b))
    }

    fn nearness(&self, a: &VoxelPoint<D>, b: &VoxelPoint<D>) -> f32 {
        dist2(a, b)
    }

    /// The first coordinate: [`dist2`] starts from its exact square and only adds
    /// non-negative terms, so the bound holds in `f32`.
    fn sort_key(&self, s: &VoxelPoint<D>) -> Option<f32> {
        s.first().copied().filter(|x| x.is_finite())
    }

    fn interpolate(&self, a: &VoxelPoint<D>, b: &VoxelPoint<D>, t: f32) -> VoxelPoint<D> {
        let mut p = [0.0f32; D];
        for (((x, &u), &v), &l) in p.iter_mut().zip(a.iter()).zip(b.iter()).zip(self.dims.iter()) {
            *x = clamp_half_open(u + (v - u) * t, 0.0, l);
        }
        p
    }

    /// Each axis in order moved by `(2 u - 1) deviation`, `u` one [`Rng::unit_f32`], and
    /// clamped into the lattice (for `D = 2` the plane q-FPS's waypoint draws).
    fn sample_near(&self, near: &VoxelPoint<D>, deviation: f32, rng: &mut Rng) -> Option<VoxelPoint<D>> {
        let mut p = [0.0f32; D];
        for ((x, &c), &l) in p.iter_mut().zip(near.iter()).zip(self.dims.iter()) {
            *x = clamp_half_open(c + (rng.unit_f32() * 2.0 - 1.0) * deviation, 0.0, l);
        }
        Some(p)
    }

    /// The lattice's main diagonal.
    fn max_extent(&self) -> f32 {
        math::exact::sqrt(self.dims.iter().fold(0.0, |s, l| s + l * l))
    }

    fn dimension(&self) -> usize {
        D
    }

    /// The closed-loop curve's length ([`super::length::curve_length`]).
    fn motion_cost(&self, a: &VoxelPoint<D>, b: &VoxelPoint<D>) -> Result<f32, OracleError> {
        super::length::curve_length(&self.oracle.rates(), a, b)
    }

    fn same(&self, a: &VoxelPoint<D>, b: &VoxelPoint<D>) -> bool {
        a == b
    }

    /// SPEC 6's range as the plane steers: `to` within `range`, else the point at distance
    /// `range` toward it, clamped into the lattice.
    fn steer(&self, from: &VoxelPoint<D>, to: &VoxelPoint<D>, range: f32) -> VoxelPoint<D> {
        let d2 = dist2(from, to);
        if d2.partial_cmp(&(range * range)) != Some(core::cmp::Ordering::Greater) {
            return *to;
        }
        self.interpolate(from, to, range / math::exact::sqrt(d2))
    }

    /// Whether the point's cell is inside the lattice and free.
    fn check_state(&mut self, s: &VoxelPoint<D>, _rng: &mut Rng) -> Result<bool, OracleError> {
        Ok(self.oracle.grid().point_is_free(s))
    }

    /// `reach(a, b)` (SPEC 7).
    fn check_motion(
        &mut self,
        a: &VoxelPoint<D>,
        b: &VoxelPoint<D>,
        _rng: &mut Rng,
    ) -> Result<bool, OracleError> {
        self.oracle.query(a, b)
    }

    /// `reach(a, b)` enters `a`'s cell: the query decides it.
    fn motion_checks_start(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::SpaceTree;
    use crate::voxel::oracle::Rates;
    use crate::voxel::VoxelGrid;

    #[test]
    #[allow(clippy::unwrap_used, clippy::indexing_slicing)]
    fn the_sorted_tree_finds_the_linear_scans_nearest_node() {
        let grid = VoxelGrid::blank([0u32; 64], [16, 16, 8]).unwrap();
        let mut oracle = VoxelOracle::new(&grid, Rates::spec());
        let space = VoxelSpace::new(&mut oracle);
        let mut rng = Rng::seed_from_u64(9);
        let root = [8.0, 8.0, 4.0];
        let (mut s1, mut p1) = ([root; 1500], [0u16; 1500]);
        let (mut s2, mut p2, mut order) = ([root; 1500], [0u16; 1500], [0u16; 1500]);
        let mut plain = SpaceTree::new(&mut s1, &mut p1, root).unwrap();
        let mut sorted = SpaceTree::with_order(&space, &mut s2, &mut p2, &mut order, root).unwrap();
        for n in 0..1499 {
            // Repeated keys and repeated states too: ties must go to the smaller index.
            let q = match n % 5 {
                0 => [root[0], space.sample(&mut rng)[1], 2.0],
                1 => plain.node((n / 2) as u16),
                _ => space.sample(&mut rng),
            };
            let near = plain.nearest(&space, &q);
            assert_eq!(sorted.nearest(&space, &q), near, "node {n}: {q:?}");
            plain.push(q, near).unwrap();
            sorted.push_keyed(&space, q, near).unwrap();
            let probe = space.sample(&mut rng);
            assert_eq!(sorted.nearest(&space, &probe), plain.nearest(&space, &probe));
        }
        assert!(sorted.is_full());
    }
}
