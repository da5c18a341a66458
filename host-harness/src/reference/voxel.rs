//! The plain `f64` reference for `D`-dimensional lattices (SPEC 7), written apart from the
//! kernel: a `Vec<bool>` of voxels with the dimension known only at run time, its own
//! `.3dmap` reader, breadth-first face-connected components, and the oracle by dense
//! sampling of the analytic curve `x_k(s) = t_k + e^{lambda_k s}(p_k - t_k)` (steps of at most
//! [`SAMPLE_STEP`] cells) with an exact walk of each chord.
//!
//! A chord's walk sorts every grid-line crossing by its parameter; crossings of several axes
//! at the same parameter pass through an edge or a corner and enter every cell touching it.
//! Besides the answer, [`RefVoxels::reach`] reports a tie margin: at each crossing, how close
//! the curve's other coordinates were to a grid line. A disagreement with the kernel at a
//! margin below rounding is a near-tie, not an error.

use super::SAMPLE_STEP;
use std::collections::VecDeque;

/// A plain voxel lattice.
#[derive(Debug, Clone, PartialEq)]
pub struct RefVoxels {
    /// Sides, axis 1 first.
    pub dims: Vec<usize>,
    /// Blocked flags, row-major with axis 1 fastest.
    pub blocked: Vec<bool>,
}

/// One reference answer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefVoxelReach {
    /// Whether every entered cell is inside and free.
    pub reachable: bool,
    /// The smallest distance of another coordinate to a grid line at any crossing.
    pub tie_margin: f64,
}

impl RefVoxels {
    /// Read `.3dmap` text (its own reader: `voxel X Y Z`, then blocked voxels).
    pub fn parse_3dmap(text: &str) -> Result<RefVoxels, String> {
        let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
        let header: Vec<&str> = lines.next().ok_or("empty")?.split_whitespace().collect();
        if header.len() != 4 || header[0] != "voxel" {
            return Err(format!("bad header {header:?}"));
        }
        let dims: Vec<usize> =
            header[1..].iter().map(|f| f.parse().map_err(|_| f.to_string())).collect::<Result<_, _>>()?;
        let mut v = RefVoxels { blocked: vec![false; dims.iter().product()], dims };
        for l in lines {
            let c: Vec<i64> = l
                .split_whitespace()
                .map(|f| f.parse().map_err(|_| f.to_string()))
                .collect::<Result<_, _>>()?;
            let i = v.index(&c).ok_or_else(|| format!("voxel {c:?} outside"))?;
            v.blocked[i] = true;
        }
        Ok(v)
    }

    /// The row-major index of a signed cell, `None` outside.
    pub fn index(&self, cell: &[i64]) -> Option<usize> {
        if cell.len() != self.dims.len() {
            return None;
        }
        let mut i = 0usize;
        let mut stride = 1usize;
        for (&c, &l) in cell.iter().zip(&self.dims) {
            if c < 0 || c >= l as i64 {
                return None;
            }
            i += c as usize * stride;
            stride *= l;
        }
        Some(i)
    }

    /// Whether a signed cell is inside and free.
    pub fn free(&self, cell: &[i64]) -> bool {
        self.index(cell).is_some_and(|i| !self.blocked[i])
    }

    /// The cell of a row-major index.
    pub fn cell(&self, mut i: usize) -> Vec<i64> {
        self.dims
            .iter()
            .map(|&l| {
                let c = (i % l) as i64;
                i /= l;
                c
            })
            .collect()
    }

    /// Face-connected components by breadth-first search: per-voxel labels (`None` when
    /// blocked) and sizes, numbered in row-major order of their first voxel.
    pub fn components(&self) -> (Vec<Option<u32>>, Vec<usize>) {
        let mut labels = vec![None; self.blocked.len()];
        let mut sizes = Vec::new();
        for first in 0..labels.len() {
            if self.blocked[first] || labels[first].is_some() {
                continue;
            }
            let id = sizes.len() as u32;
            labels[first] = Some(id);
            let mut size = 0;
            let mut queue = VecDeque::from([first]);
            while let Some(i) = queue.pop_front() {
                size += 1;
                let c = self.cell(i);
                for k in 0..c.len() {
                    for d in [-1, 1] {
                        let mut n = c.clone();
                        n[k] += d;
                        if let Some(j) = self.index(&n) {
                            if !self.blocked[j] && labels[j].is_none() {
                                labels[j] = Some(id);
                                queue.push_back(j);
                            }
                        }
                    }
                }
            }
            sizes.push(size);
        }
        (labels, sizes)
    }

    /// Reference reachability of `t` from `p` for the diagonal closed loop with eigenvalues
    /// `rates`. Panics on points outside (the reference is only called on valid input).
    pub fn reach(&self, rates: &[f64], p: &[f64], t: &[f64]) -> RefVoxelReach {
        let d = self.dims.len();
        assert!(rates.len() == d && p.len() == d && t.len() == d);
        assert!(p
            .iter()
            .chain(t)
            .zip(self.dims.iter().chain(&self.dims))
            .all(|(&x, &l)| x >= 0.0 && x < l as f64));
        let mut margin = f64::INFINITY;
        let cell = |q: &[f64]| q.iter().map(|x| x.floor() as i64).collect::<Vec<i64>>();
        let ok = self.free(&cell(p)) && chords(rates, p, t, |a, b| self.walk_chord(a, b, &mut margin));
        RefVoxelReach { reachable: ok, tie_margin: margin }
    }

    /// Whether the straight segment `a -> b` enters only free cells (`a`'s cell included).
    pub fn segment_free(&self, a: &[f64], b: &[f64]) -> bool {
        let mut margin = f64::INFINITY;
        self.free(&a.iter().map(|x| x.floor() as i64).collect::<Vec<_>>())
            && self.walk_chord(a, b, &mut margin)
    }

    /// The exact walk of one chord: every cell it enters must be free.
    fn walk_chord(&self, a: &[f64], b: &[f64], margin: &mut f64) -> bool {
        // (parameter, axis, direction) of each grid-line crossing.
        let mut events: Vec<(f64, usize, i64)> = Vec::new();
        for (k, (&lo, &hi)) in a.iter().zip(b).enumerate() {
            if hi > lo {
                let mut line = lo.floor() + 1.0;
                while line <= hi {
                    events.push(((line - lo) / (hi - lo), k, 1));
                    line += 1.0;
                }
            } else if hi < lo {
                let mut line = lo.floor();
                while line > hi {
                    events.push(((lo - line) / (lo - hi), k, -1));
                    line -= 1.0;
                }
            }
        }
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut cell: Vec<i64> = a.iter().map(|x| x.floor() as i64).collect();
        let mut i = 0;
        while i < events.len() {
            let u = events[i].0;
            let mut j = i;
            while j < events.len() && events[j].0 == u {
                j += 1;
            }
            let group = &events[i..j];
            for &(_, k, _) in group {
                for other in (0..a.len()).filter(|&o| o != k) {
                    let x = a[other] + u * (b[other] - a[other]);
                    *margin = margin.min((x - x.round()).abs());
                }
            }
            // Every cell reached by crossing a non-empty subset of the group.
            for subset in 1..(1u32 << group.len()) {
                let mut c = cell.clone();
                for (bit, &(_, k, dir)) in group.iter().enumerate() {
                    if subset >> bit & 1 == 1 {
                        c[k] += dir;
                    }
                }
                if !self.free(&c) {
                    return false;
                }
            }
            for &(_, k, dir) in group {
                cell[k] += dir;
            }
            i = j;
        }
        true
    }
}

/// Walk the closed-loop curve `x_k(s) = t_k + e^{rates_k s} (p_k - t_k)` from `p` (`s = 0`)
/// toward `t` (`s -> inf`) in chords between samples about [`SAMPLE_STEP`] apart along it,
/// then the chord to `t`, handing each chord to `visit`; stops at the first `false`. Returns
/// whether every chord was visited and accepted.
fn chords(rates: &[f64], p: &[f64], t: &[f64], mut visit: impl FnMut(&[f64], &[f64]) -> bool) -> bool {
    let d = rates.len();
    let at = |s: f64| -> Vec<f64> { (0..d).map(|k| t[k] + (rates[k] * s).exp() * (p[k] - t[k])).collect() };
    let (mut prev, mut s) = (p.to_vec(), 0.0f64);
    // About length / SAMPLE_STEP steps (a stable curve is finite); the cap guards bad rates.
    for _ in 0..100_000_000u64 {
        let e: Vec<f64> = (0..d).map(|k| (rates[k] * s).exp() * (p[k] - t[k])).collect();
        if e.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-9 {
            break;
        }
        let speed = (0..d).map(|k| (rates[k] * e[k]).powi(2)).sum::<f64>().sqrt().max(1e-12);
        s += SAMPLE_STEP / speed;
        let next = at(s);
        if !visit(&prev, &next) {
            return false;
        }
        prev = next;
    }
    visit(&prev, t)
}

/// Arc length of the closed-loop curve from `p` to `t`: the sum of `chords`' lengths.
pub fn curve_length(rates: &[f64], p: &[f64], t: &[f64]) -> f64 {
    assert!(p.len() == rates.len() && t.len() == rates.len());
    let mut length = 0.0f64;
    chords(rates, p, t, |a, b| {
        length += a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
        true
    });
    length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_with_a_hole() {
        let mut v = RefVoxels { dims: vec![4, 4, 4], blocked: vec![false; 64] };
        for x in 0..4 {
            for y in 0..4 {
                if (x, y) != (1, 1) {
                    let i = v.index(&[x, y, 2]).unwrap();
                    v.blocked[i] = true;
                }
            }
        }
        let rates = [-2.7, -4.0, -2.7];
        assert!(v.reach(&rates, &[1.5, 1.5, 0.5], &[1.5, 1.5, 3.5]).reachable);
        assert!(!v.reach(&rates, &[0.5, 0.5, 0.5], &[0.5, 0.5, 3.5]).reachable);
        assert!(!v.reach(&rates, &[1.5, 1.5, 0.5], &[2.5, 1.5, 3.5]).reachable);
        assert_eq!(v.components().1, vec![49]);
        assert!(v.segment_free(&[1.5, 1.5, 0.5], &[1.5, 1.5, 3.5]));
    }

    #[test]
    fn curve_lengths_of_straight_and_bent_curves() {
        // One rate on every moving axis: the chord.
        let l = curve_length(&[-2.0, -2.0, -2.0], &[0.0, 0.0, 0.0], &[2.0, 3.0, 6.0]);
        assert!((l - 7.0).abs() < 1e-6, "{l}");
        // Different rates: longer than the chord, shorter than the L1 length.
        let l = curve_length(&[-2.7, -4.0, -2.7], &[0.5, 0.5, 0.5], &[3.5, 5.5, 1.5]);
        let chord = (9.0f64 + 25.0 + 1.0).sqrt();
        assert!(l > chord + 1e-3 && l < 9.0, "{l}");
    }
}
