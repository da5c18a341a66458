//! 3-D maps and scenarios made by qrrt (no 3-D benchmark map ships with the project):
//!
//! * [`building`]: a building of storeys joined by narrow shafts, each storey split by walls
//!   with doorways: corridors and narrow passages, the 3-D counterpart of the 2-D game maps;
//! * [`scenarios`]: random start/goal pairs in the largest component with their optimal
//!   26-connected cost (moves of cost 1, `sqrt 2`, `sqrt 3`; a diagonal move needs every voxel
//!   of its unit box free, no corner cutting) and the ratio of that cost to the voxel octile
//!   heuristic, written as a Moving AI `.3dscen` (version 1).

use crate::io::voxels::{voxels, HostVoxels, VoxelProblem};
use qrrt_kernel::grid::GridError;
use qrrt_kernel::voxel::components::Components;
use qrrt_kernel::Rng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Why a 3-D map or scenario cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum VoxelGenError {
    /// The kernel refused the lattice.
    #[error("{0}")]
    Grid(#[from] GridError),
    /// The random generator failed.
    #[error("{0}")]
    Rng(#[from] qrrt_kernel::rng::RngError),
    /// Storeys too low for a slab, a wall and a gap.
    #[error(
        "--floors {floors}: a {z}-voxel-high building has room for at most {max} storeys (4 voxels each)"
    )]
    Floors {
        /// Storeys asked for.
        floors: u32,
        /// Height.
        z: u32,
        /// Most that fit.
        max: u32,
    },
    /// Sides too small for walls with doorways.
    #[error("a building needs sides of at least 8 voxels across and 4 high")]
    TooSmall,
    /// Rooms narrower than 2 voxels.
    #[error("--walls {walls}: rooms {side} voxels across would be under 2 voxels wide")]
    Walls {
        /// Walls asked for.
        walls: u32,
        /// The shorter side.
        side: u32,
    },
    /// No two free voxels to draw a pair from.
    #[error("the map has fewer than two free voxels in its largest component")]
    NoPairs,
}

fn fill(g: &mut HostVoxels<3>, lo: [u32; 3], hi: [u32; 3], blocked: bool) -> Result<(), GridError> {
    for z in lo[2]..hi[2] {
        for y in lo[1]..hi[1] {
            for x in lo[0]..hi[0] {
                g.set_blocked(&[x, y, z], blocked)?;
            }
        }
    }
    Ok(())
}

/// A `dims` building of `floors` storeys: a one-voxel slab between storeys with one 2 x 2
/// shaft at a random place, and on each storey `walls` full-height walls (across x on even
/// storeys, across y on odd ones), evenly spaced, each with one doorway 2
/// voxels wide at a random place: the rooms of a storey form a chain, and every voxel is connected.
pub fn building(
    dims: [u32; 3],
    floors: u32,
    walls: u32,
    rng: &mut Rng,
) -> Result<HostVoxels<3>, VoxelGenError> {
    let [xs, ys, zs] = dims;
    if xs < 8 || ys < 8 || zs < 4 {
        return Err(VoxelGenError::TooSmall);
    }
    let max = zs / 4;
    if floors == 0 || floors > max {
        return Err(VoxelGenError::Floors { floors, z: zs, max });
    }
    if walls > 0 && (xs.min(ys) / (walls + 1)) < 3 {
        return Err(VoxelGenError::Walls { walls, side: xs.min(ys) });
    }
    let mut g = voxels(dims)?;
    let pick = |rng: &mut Rng, lo: u32, hi: u32| -> Result<u32, VoxelGenError> {
        Ok(lo + rng.below(u64::from(hi.saturating_sub(lo).max(1)))? as u32)
    };
    let storey = zs / floors;
    for f in 0..floors {
        let z0 = f * storey;
        let z1 = if f + 1 == floors { zs } else { (f + 1) * storey - 1 };
        if f + 1 < floors {
            // The slab at z1 with a 2 x 2 shaft.
            fill(&mut g, [0, 0, z1], [xs, ys, z1 + 1], true)?;
            let (sx, sy) = (pick(rng, 0, xs - 1)?, pick(rng, 0, ys - 1)?);
            fill(&mut g, [sx, sy, z1], [sx + 2, sy + 2, z1 + 1], false)?;
        }
        for w in 1..=walls {
            if f % 2 == 0 {
                let x = w * xs / (walls + 1);
                fill(&mut g, [x, 0, z0], [x + 1, ys, z1], true)?;
                let d = pick(rng, 0, ys - 1)?;
                fill(&mut g, [x, d, z0], [x + 1, d + 2, z1], false)?;
            } else {
                let y = w * ys / (walls + 1);
                fill(&mut g, [0, y, z0], [xs, y + 1, z1], true)?;
                let d = pick(rng, 0, xs - 1)?;
                fill(&mut g, [d, y, z0], [d + 2, y + 1, z1], false)?;
            }
        }
    }
    Ok(g)
}

#[derive(PartialEq)]
struct Item(f64, usize);
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// 26-connected optimal costs from `start` to every voxel (infinite where unreachable).
pub fn costs_from(g: &HostVoxels<3>, start: [u32; 3]) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; g.cells()];
    let Some(s) = g.index(&start.map(i64::from)) else { return dist };
    dist[s] = 0.0;
    let mut heap = BinaryHeap::from([Item(0.0, s)]);
    let mut moves = Vec::new();
    for dz in -1i64..=1 {
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let n = dx.abs() + dy.abs() + dz.abs();
                if n > 0 {
                    moves.push(([dx, dy, dz], (n as f64).sqrt()));
                }
            }
        }
    }
    while let Some(Item(d, i)) = heap.pop() {
        if d > dist[i] {
            continue;
        }
        let Some(c) = g.cell_at(i) else { continue };
        let c = c.map(i64::from);
        for (m, cost) in &moves {
            let n = [c[0] + m[0], c[1] + m[1], c[2] + m[2]];
            // No corner cutting: every voxel of the move's unit box is free.
            let box_free = (0..8).all(|b: i64| {
                let v = [c[0] + m[0] * (b & 1), c[1] + m[1] * (b >> 1 & 1), c[2] + m[2] * (b >> 2 & 1)];
                g.is_free(&v)
            });
            if !box_free {
                continue;
            }
            if let Some(j) = g.index(&n) {
                let nd = d + cost;
                if nd < dist[j] {
                    dist[j] = nd;
                    heap.push(Item(nd, j));
                }
            }
        }
    }
    dist
}

/// The voxel octile heuristic: `sqrt 3` per step on all axes, `sqrt 2` on two, 1 on one.
pub fn octile3(a: [u32; 3], b: [u32; 3]) -> f64 {
    let mut d: Vec<f64> = a.iter().zip(&b).map(|(&x, &y)| (f64::from(x) - f64::from(y)).abs()).collect();
    d.sort_by(f64::total_cmp);
    3f64.sqrt() * d[0] + 2f64.sqrt() * (d[1] - d[0]) + (d[2] - d[1])
}

/// `pairs` problems with start and goal drawn uniformly from the largest component's voxels.
pub fn scenarios(g: &HostVoxels<3>, pairs: usize, rng: &mut Rng) -> Result<Vec<VoxelProblem>, VoxelGenError> {
    let (mut parent, mut size) = (vec![0u32; g.cells()], vec![0u32; g.cells()]);
    let mut comps = Components::label(g, &mut parent, &mut size)?;
    let cells: Vec<usize> = (0..g.cells()).filter(|&i| comps.in_largest(i)).collect();
    if cells.len() < 2 {
        return Err(VoxelGenError::NoPairs);
    }
    let mut out = Vec::with_capacity(pairs);
    for n in 0..pairs {
        let s = cells[rng.below(cells.len() as u64)? as usize];
        let mut t = cells[rng.below(cells.len() as u64)? as usize];
        if t == s {
            t = cells[(cells.iter().position(|&c| c == s).unwrap_or(0) + 1) % cells.len()];
        }
        let (Some(start), Some(goal)) = (g.cell_at(s), g.cell_at(t)) else { continue };
        let cost = costs_from(g, start)[t];
        let h = octile3(start, goal);
        out.push(VoxelProblem {
            line: n + 3,
            start,
            goal,
            optimal: cost,
            ratio: if h > 0.0 { cost / h } else { 1.0 },
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buildings_are_connected_through_their_shafts() {
        let g = building([24, 20, 12], 3, 2, &mut Rng::seed_from_u64(1)).unwrap();
        let s = crate::io::voxels::stats(&g);
        assert_eq!((s.components, s.largest_component), (1, g.cells() - s.blocked), "{s:?}");
        let p = scenarios(&g, 5, &mut Rng::seed_from_u64(2)).unwrap();
        assert!(p.iter().all(|p| p.optimal.is_finite() && p.ratio >= 1.0 - 1e-12), "{p:?}");
        assert!(matches!(
            building([24, 20, 12], 4, 2, &mut Rng::seed_from_u64(1)),
            Err(VoxelGenError::Floors { .. })
        ));
        assert!(matches!(
            building([4, 20, 12], 1, 2, &mut Rng::seed_from_u64(1)),
            Err(VoxelGenError::TooSmall)
        ));
        // In an empty box the optimal cost is the heuristic.
        let e = voxels([5, 5, 5]).unwrap();
        assert!((costs_from(&e, [0, 0, 0])[124] - octile3([0, 0, 0], [4, 4, 4])).abs() < 1e-12);
    }
}
