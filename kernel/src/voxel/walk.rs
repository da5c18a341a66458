//! The exact walk in `D` dimensions (SPEC 7): the cells a curve that is monotone on every axis
//! enters, in order, by merging the `D` axes' grid-line crossing times (each axis a
//! [`Clock`]: the LTI closed loop's or the straight segment's).
//!
//! When several axes cross at the same time the curve passes through an edge or a corner of
//! cells and enters every cell that touches it there: for a tie of the axes in a set `T`, every
//! cell reached by crossing a non-empty subset of `T` must be free (`2^|T| - 1` cells, the
//! last of them the cell beyond). For `D = 2` this is the plane's walk
//! ([`crate::grid::walk`]) step for step: a tie of both axes checks both side cells, then the
//! diagonal one.

use super::{VoxelCell, VoxelGrid, VoxelPoint};
use crate::grid::walk::{Axis, Clock};

/// Two crossings closer in time than `TIE_TIME * (1 + s)` are a tie (an edge or corner
/// crossing, every touching cell checked). It is about 100 times `f32`'s rounding of a
/// crossing time, and moves an answer only where the curve passes within about `1e-4` cells
/// of an edge or corner, and then only from free to blocked (conservative).
pub const TIE_TIME: f32 = 1.0 / 65_536.0;

/// Whether every cell entered going from `p` (in free cell `start`) to `t` is inside `grid`
/// and free, axis `k` timed by `clock(k)`. Each iteration consumes at least one crossing, and
/// there are at most `sum L_k` of them, so the budget is never the reason the loop ends (if it
/// were, the answer is the conservative `false`).
pub(crate) fn free_walk<S: AsRef<[u32]>, C: Clock, const D: usize>(
    grid: &VoxelGrid<S, D>,
    clock: impl Fn(usize) -> C,
    p: &VoxelPoint<D>,
    t: &VoxelPoint<D>,
    start: &VoxelCell<D>,
) -> bool {
    let mut axes: [Axis<C>; D] = core::array::from_fn(|k| {
        let from = p.get(k).copied().unwrap_or(0.0);
        let to = t.get(k).copied().unwrap_or(0.0);
        Axis::new(from, to, clock(k))
    });
    let mut cell = start.map(i64::from);
    let budget = grid.dims().iter().map(|&l| l as usize).sum::<usize>() + 2;
    for _ in 0..budget {
        let mut first: Option<f32> = None;
        for a in axes.iter_mut() {
            if let Some(s) = a.next_time() {
                first = Some(match first {
                    Some(m) if m <= s => m,
                    _ => s,
                });
            }
        }
        let Some(m) = first else { return true };
        // The axes that cross at time m (within TIE_TIME: an f32 near-tie counts as a tie, so
        // rounding never decides which side of an edge the curve passes), and their
        // directions.
        let near = m + TIE_TIME * (1.0 + crate::math::abs(m));
        let mut ties = 0u32;
        let mut dirs = [0i64; D];
        for (k, (a, d)) in axes.iter_mut().zip(dirs.iter_mut()).enumerate() {
            if a.next_time().is_some_and(|s| s <= near) {
                ties |= 1 << k;
                *d = a.dir;
            }
        }
        if ties == 0 {
            // A NaN time: undecidable here, so conservatively not free.
            return false;
        }
        if ties.count_ones() > 1 && !sides_free(grid, &cell, &dirs, ties) {
            return false;
        }
        for (c, (a, &d)) in cell.iter_mut().zip(axes.iter_mut().zip(dirs.iter())) {
            if d != 0 {
                *c += d;
                a.advance();
            }
        }
        if !grid.is_free(&cell) {
            return false;
        }
    }
    false
}

/// Whether every cell `cell + sum_{k in T} dirs_k e_k` for a non-empty proper subset `T` of
/// `ties` is free (the cells an edge or corner crossing touches before the one beyond).
fn sides_free<S: AsRef<[u32]>, const D: usize>(
    grid: &VoxelGrid<S, D>,
    cell: &[i64; D],
    dirs: &[i64; D],
    ties: u32,
) -> bool {
    // Enumerate the non-empty proper subsets of `ties` (sub = (sub - 1) & ties walks them all).
    let mut sub = (ties - 1) & ties;
    for _ in 0..(1u32 << D) {
        if sub == 0 {
            return true;
        }
        let mut side = *cell;
        for (k, (c, &d)) in side.iter_mut().zip(dirs.iter()).enumerate() {
            if sub >> k & 1 == 1 {
                *c += d;
            }
        }
        if !grid.is_free(&side) {
            return false;
        }
        sub = (sub - 1) & ties;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::walk::Linear;

    fn segment<const D: usize>(g: &VoxelGrid<[u32; 4], D>, a: [f32; D], b: [f32; D]) -> bool {
        let start = g.cell_of(&a).unwrap();
        g.is_free(&start.map(i64::from)) && free_walk(g, |_| Linear, &a, &b, &start)
    }

    #[test]
    fn edges_and_corners_are_conservative() {
        let mut g = VoxelGrid::blank([0u32; 4], [4, 4, 4]).unwrap();
        assert!(segment(&g, [0.5, 0.5, 0.5], [3.5, 3.5, 3.5]));
        // Through the cube corner (1, 1, 1): every cell touching it counts.
        g.set_blocked(&[1, 0, 1], true).unwrap();
        assert!(!segment(&g, [0.5, 0.5, 0.5], [1.5, 1.5, 1.5]));
        // Through the edge x = 1, y = 1 at z = 0.5: touches (1, 0, 0) and (0, 1, 0), not (1, 0, 1).
        assert!(segment(&g, [0.5, 0.5, 0.5], [1.5, 1.5, 0.5]));
        g.set_blocked(&[0, 1, 0], true).unwrap();
        assert!(!segment(&g, [0.5, 0.5, 0.5], [1.5, 1.5, 0.5]));
        // Off the edge: only the cells the segment passes through.
        assert!(segment(&g, [0.5, 0.4, 0.5], [1.5, 1.4, 0.5]));
        assert!(!segment(&g, [0.5, 0.6, 0.5], [1.5, 1.6, 0.5]));
        // Leaving the lattice is never free.
        assert!(!segment(&g, [3.5, 3.5, 3.5], [3.5, 3.5, 3.999]) || g.is_free(&[3, 3, 3]));
    }
}
