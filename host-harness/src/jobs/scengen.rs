//! Scenario files for any map, in Moving AI's `.scen` format (version 1): random start/goal
//! pairs in the largest 4-connected component, their optimal 8-connected octile lengths
//! (straight moves cost 1, diagonal moves `sqrt 2`, no corner cutting: a diagonal move needs
//! both cells beside it free, as in Moving AI's own files), bucketed by `floor(length / 4)`
//! with a quota per bucket.

use crate::io::maps::HostLattice;
use qrrt_kernel::grid::Grid;
use qrrt_kernel::Rng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Octile distances from `start` to every cell (`f64::INFINITY` where unreachable), by
/// Dijkstra over the 8-connected grid without corner cutting.
pub fn octile_distances(lattice: &HostLattice, start: (u32, u32)) -> Vec<f64> {
    let (w, h) = (lattice.width() as i64, lattice.height() as i64);
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let free = |x: i64, y: i64| lattice.is_free(x, y);
    if !free(i64::from(start.0), i64::from(start.1)) {
        return dist;
    }
    #[derive(PartialEq)]
    struct Item(f64, i64, i64);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        // A min-heap on the distance.
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let mut heap = BinaryHeap::new();
    let (sx, sy) = (i64::from(start.0), i64::from(start.1));
    dist[(sy * w + sx) as usize] = 0.0;
    heap.push(Item(0.0, sx, sy));
    while let Some(Item(d, x, y)) = heap.pop() {
        if d > dist[(y * w + x) as usize] {
            continue;
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let (nx, ny) = (x + dx, y + dy);
            if nx < 0 || ny < 0 || nx >= w || ny >= h || !free(nx, ny) {
                continue;
            }
            let diagonal = dx != 0 && dy != 0;
            if diagonal && !(free(x + dx, y) && free(x, y + dy)) {
                continue;
            }
            let nd = d + if diagonal { std::f64::consts::SQRT_2 } else { 1.0 };
            let slot = &mut dist[(ny * w + nx) as usize];
            if nd < *slot {
                *slot = nd;
                heap.push(Item(nd, nx, ny));
            }
        }
    }
    dist
}

/// Why a scenario file could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScengenError {
    /// Every cell is blocked.
    #[error("the map has no free cell")]
    NoFreeCell,
    /// No two free cells are connected.
    #[error("the largest component has fewer than 2 cells")]
    TooSmall,
    /// Two cells of one component without a path (a bug in the search).
    #[error("cells {0:?} and {1:?} of one component are not connected: a bug")]
    NotConnected((u32, u32), (u32, u32)),
    /// The generator refused a draw.
    #[error(transparent)]
    Rng(#[from] qrrt_kernel::rng::RngError),
}

/// A `.scen` text for `lattice` (named `map_name` in it): `pairs` random pairs of free cells
/// of the largest component (the run's generator), each kept while its bucket holds fewer than
/// `per_bucket` problems; sorted by bucket, then by draw order.
pub fn generate(
    lattice: &HostLattice,
    map_name: &str,
    pairs: usize,
    per_bucket: usize,
    rng: &mut Rng,
) -> Result<String, ScengenError> {
    let (labels, sizes) = crate::io::maps::components(lattice);
    let largest = sizes.iter().enumerate().max_by_key(|&(_, &s)| s).map(|(i, _)| i as u32);
    let largest = largest.ok_or(ScengenError::NoFreeCell)?;
    let cells: Vec<u32> = (0..labels.len() as u32).filter(|&c| labels[c as usize] == largest).collect();
    if cells.len() < 2 {
        return Err(ScengenError::TooSmall);
    }
    let w = lattice.width();
    // (bucket, draw, start, goal, optimal length)
    type Kept = (u32, usize, (u32, u32), (u32, u32), f64);
    let mut kept: Vec<Kept> = Vec::new();
    let mut per: std::collections::BTreeMap<u32, usize> = Default::default();
    for draw in 0..pairs {
        let pick = |rng: &mut Rng| -> Result<(u32, u32), ScengenError> {
            let i = rng.below(cells.len() as u64)? as usize;
            Ok((cells[i] % w, cells[i] / w))
        };
        let (s, g) = (pick(rng)?, pick(rng)?);
        if s == g {
            continue;
        }
        let d = octile_distances(lattice, s)[(g.1 * w + g.0) as usize];
        if !d.is_finite() {
            return Err(ScengenError::NotConnected(s, g));
        }
        let bucket = (d / 4.0).floor() as u32;
        let n = per.entry(bucket).or_default();
        if *n < per_bucket {
            *n += 1;
            kept.push((bucket, draw, s, g, d));
        }
    }
    kept.sort_by_key(|k| (k.0, k.1));
    let mut out = String::from("version 1\n");
    for (bucket, _, s, g, d) in kept {
        out += &format!(
            "{bucket}\t{map_name}\t{}\t{}\t{}\t{}\t{}\t{}\t{d:.8}\n",
            lattice.width(),
            lattice.height(),
            s.0,
            s.1,
            g.0,
            g.1
        );
    }
    Ok(out)
}
