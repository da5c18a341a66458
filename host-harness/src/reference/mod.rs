//! The independent `f64` reference: the judge the kernel is tested against.
//!
//! Written separately from the kernel and plainly, clarity over speed:
//! * its own `.map` reader ([`RefGrid::parse`]) over a `Vec<bool>`;
//! * breadth-first 4-connected components, numbered in row-major order of their first cell;
//! * the oracle by dense sampling of the analytic curve `x(s) = t + exp(M s)(p - t)` (steps of
//!   at most [`SAMPLE_STEP`] cells) and an exact, corner-aware cell walk along each chord.
//!
//! Besides the answer, [`RefGrid::reach`] reports the *tie margin*: how close the sampled
//! curve came to a grid corner. Where kernel and reference disagree, the margin tells whether
//! the case is a near-tie (ordering of two line crossings within rounding of each other).

pub mod chain;
pub mod quantum;
pub mod voxel;

use std::collections::VecDeque;

/// Longest chord (cells) between two curve samples.
pub const SAMPLE_STEP: f64 = 0.01;

/// A plain occupancy grid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RefGrid {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major, `true` = blocked.
    pub blocked: Vec<bool>,
}

/// One reference oracle answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefReach {
    /// Every entered cell free and inside.
    pub reachable: bool,
    /// Smallest distance (cells) from the curve to a grid corner.
    pub corner_margin: f64,
}

/// Why the reference could not read a map (its own reader, written apart from the kernel's).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RefMapError {
    /// The header never reaches `map`.
    #[error("no `map` line")]
    NoMapLine,
    /// A header value that is not a number.
    #[error("{0}")]
    Number(#[from] std::num::ParseIntError),
    /// No `width` line.
    #[error("no width")]
    NoWidth,
    /// No `height` line.
    #[error("no height")]
    NoHeight,
    /// Fewer rows than `height`.
    #[error("row {0} missing")]
    RowMissing(usize),
    /// A row of another length than `width`.
    #[error("row {0} has the wrong length")]
    RowLength(usize),
    /// A character that is no cell.
    #[error("bad cell {cell:?} in row {row}")]
    BadCell {
        /// The character.
        cell: char,
        /// Its row.
        row: usize,
    },
}

impl RefGrid {
    /// Read a Moving AI map: header lines until `map`, then `height` rows.
    pub fn parse(text: &str) -> Result<RefGrid, RefMapError> {
        let mut lines = text.lines();
        let mut width = None;
        let mut height = None;
        loop {
            let line = lines.next().ok_or(RefMapError::NoMapLine)?.trim();
            if line == "map" {
                break;
            }
            let mut parts = line.split_whitespace();
            match (parts.next(), parts.next()) {
                (Some("width"), Some(v)) => width = Some(v.parse::<usize>()?),
                (Some("height"), Some(v)) => height = Some(v.parse::<usize>()?),
                _ => {}
            }
        }
        let (width, height) = (width.ok_or(RefMapError::NoWidth)?, height.ok_or(RefMapError::NoHeight)?);
        let mut blocked = Vec::with_capacity(width * height);
        for y in 0..height {
            let row = lines.next().ok_or(RefMapError::RowMissing(y))?;
            if row.chars().count() != width {
                return Err(RefMapError::RowLength(y));
            }
            for c in row.chars() {
                blocked.push(match c {
                    '.' | 'G' | 'S' => false,
                    '@' | 'O' | 'T' | 'W' => true,
                    cell => return Err(RefMapError::BadCell { cell, row: y }),
                });
            }
        }
        Ok(RefGrid { width, height, blocked })
    }

    /// Whether signed cell `(x, y)` is inside and free.
    pub fn free(&self, x: i64, y: i64) -> bool {
        x >= 0
            && y >= 0
            && (x as usize) < self.width
            && (y as usize) < self.height
            && !self.blocked[y as usize * self.width + x as usize]
    }

    /// Octile distances from the cell `start` to every cell (`inf` where unreachable), with
    /// Moving AI's rule: 8 moves, a diagonal only when both side cells are free. Written apart
    /// from the scenario generator's Dijkstra: plain relaxation sweeps, alternately forward
    /// and backward over the cells, until a sweep changes nothing.
    pub fn octile_distances(&self, start: (usize, usize)) -> Vec<f64> {
        let (w, h) = (self.width, self.height);
        let free = |x: isize, y: isize| {
            x >= 0
                && y >= 0
                && (x as usize) < w
                && (y as usize) < h
                && !self.blocked[y as usize * w + x as usize]
        };
        let mut dist = vec![f64::INFINITY; w * h];
        if !free(start.0 as isize, start.1 as isize) {
            return dist;
        }
        dist[start.1 * w + start.0] = 0.0;
        let moves = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
        let mut forward = true;
        loop {
            let mut changed = false;
            for i in 0..w * h {
                let c = if forward { i } else { w * h - 1 - i };
                let (x, y) = ((c % w) as isize, (c / w) as isize);
                if !free(x, y) {
                    continue;
                }
                // The best neighbour's distance plus the move's length.
                for (dx, dy) in moves {
                    let (nx, ny) = (x + dx, y + dy);
                    let diagonal = dx != 0 && dy != 0;
                    if !free(nx, ny) || (diagonal && !(free(x + dx, y) && free(x, y + dy))) {
                        continue;
                    }
                    let step = if diagonal { std::f64::consts::SQRT_2 } else { 1.0 };
                    let via = dist[ny as usize * w + nx as usize] + step;
                    if via < dist[c] {
                        dist[c] = via;
                        changed = true;
                    }
                }
            }
            if !changed {
                return dist;
            }
            forward = !forward;
        }
    }

    /// Breadth-first 4-connected components: per-cell labels (`None` when blocked) and the
    /// size of each component, components numbered in row-major order of their first cell.
    pub fn components(&self) -> (Vec<Option<u32>>, Vec<u32>) {
        let mut labels = vec![None; self.width * self.height];
        let mut sizes = Vec::new();
        for start in 0..labels.len() {
            if self.blocked[start] || labels[start].is_some() {
                continue;
            }
            let id = sizes.len() as u32;
            let mut size = 0;
            let mut queue = VecDeque::from([start]);
            labels[start] = Some(id);
            while let Some(i) = queue.pop_front() {
                size += 1;
                let (x, y) = ((i % self.width) as i64, (i / self.width) as i64);
                for (nx, ny) in [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)] {
                    if self.free(nx, ny) {
                        let j = ny as usize * self.width + nx as usize;
                        if labels[j].is_none() {
                            labels[j] = Some(id);
                            queue.push_back(j);
                        }
                    }
                }
            }
            sizes.push(size);
        }
        (labels, sizes)
    }

    /// Reference reachability of `t` from `p` under closed loop `m` (any stable 2x2 matrix).
    /// Panics on points outside the grid (the reference is only called on valid input).
    pub fn reach(&self, m: [[f64; 2]; 2], p: (f64, f64), t: (f64, f64)) -> RefReach {
        assert!(p.0 >= 0.0 && p.1 >= 0.0 && p.0 < self.width as f64 && p.1 < self.height as f64);
        assert!(t.0 >= 0.0 && t.1 >= 0.0 && t.0 < self.width as f64 && t.1 < self.height as f64);
        let mut margin = f64::INFINITY;
        let mut ok = self.free(p.0.floor() as i64, p.1.floor() as i64);
        let e0 = (p.0 - t.0, p.1 - t.1);
        let mut prev = p;
        let mut s = 0.0;
        // Sample until the error is far below any cell feature, then close with t itself.
        while ok {
            let e = expm_apply(m, s, e0);
            let norm = (e.0 * e.0 + e.1 * e.1).sqrt();
            if norm < 1e-9 {
                break;
            }
            let v = (m[0][0] * e.0 + m[0][1] * e.1, m[1][0] * e.0 + m[1][1] * e.1);
            let speed = (v.0 * v.0 + v.1 * v.1).sqrt().max(1e-12);
            s += SAMPLE_STEP / speed;
            let e = expm_apply(m, s, e0);
            let next = (t.0 + e.0, t.1 + e.1);
            ok = self.walk_chord(prev, next, &mut margin);
            prev = next;
        }
        if ok {
            ok = self.walk_chord(prev, t, &mut margin);
        }
        RefReach { reachable: ok, corner_margin: margin }
    }

    /// Whether the straight segment `a -> b` (q-FPS legs) enters only free cells.
    pub fn segment_free(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        let mut margin = f64::INFINITY;
        self.free(a.0.floor() as i64, a.1.floor() as i64) && self.walk_chord(a, b, &mut margin)
    }

    /// Exact corner-aware walk of the segment `a -> b`: every cell it enters must be free.
    /// Crossings of a vertical and a horizontal grid line at the same parameter pass
    /// through a corner and enter both side cells. Also lowers `margin` to the segment's
    /// distance from any grid corner near it.
    fn walk_chord(&self, a: (f64, f64), b: (f64, f64), margin: &mut f64) -> bool {
        // (parameter, axis) of each grid-line crossing; axis 0 = x.
        let mut events: Vec<(f64, usize, i64)> = Vec::new();
        for (axis, (lo, hi)) in [(a.0, b.0), (a.1, b.1)].into_iter().enumerate() {
            if hi > lo {
                let mut k = lo.floor() + 1.0;
                while k <= hi {
                    events.push(((k - lo) / (hi - lo), axis, 1));
                    k += 1.0;
                }
            } else if hi < lo {
                let mut k = lo.floor();
                while k > hi {
                    events.push(((lo - k) / (lo - hi), axis, -1));
                    k -= 1.0;
                }
            }
        }
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut cell = (a.0.floor() as i64, a.1.floor() as i64);
        let mut i = 0;
        while i < events.len() {
            let (u, axis, dir) = events[i];
            if i + 1 < events.len() && events[i + 1].0 == u && events[i + 1].1 != axis {
                let dx = if axis == 0 { dir } else { events[i + 1].2 };
                let dy = if axis == 1 { dir } else { events[i + 1].2 };
                if !self.free(cell.0 + dx, cell.1) || !self.free(cell.0, cell.1 + dy) {
                    return false;
                }
                cell = (cell.0 + dx, cell.1 + dy);
                i += 2;
            } else {
                if axis == 0 {
                    cell.0 += dir;
                } else {
                    cell.1 += dir;
                }
                i += 1;
            }
            if !self.free(cell.0, cell.1) {
                return false;
            }
        }
        // Corner margin: distance from the segment to corners in its neighbourhood.
        let (x0, x1) = (a.0.min(b.0).floor() as i64, a.0.max(b.0).ceil() as i64);
        let (y0, y1) = (a.1.min(b.1).floor() as i64, a.1.max(b.1).ceil() as i64);
        for cx in x0..=x1 {
            for cy in y0..=y1 {
                *margin = margin.min(point_segment_distance((cx as f64, cy as f64), a, b));
            }
        }
        true
    }
}

fn point_segment_distance(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let u = if len2 > 0.0 { (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let (px, py) = (a.0 + u * dx, a.1 + u * dy);
    ((q.0 - px).powi(2) + (q.1 - py).powi(2)).sqrt()
}

/// Arc length of the closed-loop curve `x(s) = t + exp(M s)(p - t)` from `p` (`s = 0`) to `t`
/// (`s -> inf`): the sum of chords between samples at most [`SAMPLE_STEP`] cells apart, the
/// same sampling as [`RefGrid::reach`], closed with the last chord to `t`.
pub fn curve_length(m: [[f64; 2]; 2], p: (f64, f64), t: (f64, f64)) -> f64 {
    let e0 = (p.0 - t.0, p.1 - t.1);
    let (mut prev, mut s, mut length) = (p, 0.0f64, 0.0f64);
    // Each step moves about SAMPLE_STEP along the curve, and a stable curve is finite, so the
    // number of steps is about length / SAMPLE_STEP; the cap only guards a bad matrix.
    for _ in 0..100_000_000u64 {
        let e = expm_apply(m, s, e0);
        if (e.0 * e.0 + e.1 * e.1).sqrt() < 1e-9 {
            break;
        }
        let v = (m[0][0] * e.0 + m[0][1] * e.1, m[1][0] * e.0 + m[1][1] * e.1);
        s += SAMPLE_STEP / (v.0 * v.0 + v.1 * v.1).sqrt().max(1e-12);
        let e = expm_apply(m, s, e0);
        let next = (t.0 + e.0, t.1 + e.1);
        length += ((next.0 - prev.0).powi(2) + (next.1 - prev.1).powi(2)).sqrt();
        prev = next;
    }
    length + ((t.0 - prev.0).powi(2) + (t.1 - prev.1).powi(2)).sqrt()
}

/// `exp(M s) e`: exactly for a diagonal `M` (`e^{m_kk s}` per axis), otherwise by a Taylor
/// series with scaling and squaring.
pub fn expm_apply(m: [[f64; 2]; 2], s: f64, e: (f64, f64)) -> (f64, f64) {
    if m[0][1] == 0.0 && m[1][0] == 0.0 {
        return ((m[0][0] * s).exp() * e.0, (m[1][1] * s).exp() * e.1);
    }
    // Scaling and squaring: exp(X) = exp(X / 2^j)^(2^j), Taylor to 20 terms.
    let x = [[m[0][0] * s, m[0][1] * s], [m[1][0] * s, m[1][1] * s]];
    let norm = x.iter().flatten().map(|v| v.abs()).sum::<f64>();
    let j = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scale = 0.5f64.powi(j);
    let y = [[x[0][0] * scale, x[0][1] * scale], [x[1][0] * scale, x[1][1] * scale]];
    let mul = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
        [
            [a[0][0] * b[0][0] + a[0][1] * b[1][0], a[0][0] * b[0][1] + a[0][1] * b[1][1]],
            [a[1][0] * b[0][0] + a[1][1] * b[1][0], a[1][0] * b[0][1] + a[1][1] * b[1][1]],
        ]
    };
    let mut sum = [[1.0, 0.0], [0.0, 1.0]];
    let mut term = [[1.0, 0.0], [0.0, 1.0]];
    for k in 1..20 {
        term = mul(term, y);
        let f = 1.0 / k as f64;
        term = [[term[0][0] * f, term[0][1] * f], [term[1][0] * f, term[1][1] * f]];
        for r in 0..2 {
            for c in 0..2 {
                sum[r][c] += term[r][c];
            }
        }
    }
    for _ in 0..j {
        sum = mul(sum, sum);
    }
    (sum[0][0] * e.0 + sum[0][1] * e.1, sum[1][0] * e.0 + sum[1][1] * e.1)
}

/// The paper's state matrix `A` (section V-A), as printed.
pub const PAPER_A: [[f64; 2]; 2] = [[-1.5, -2.0], [1.0, 3.0]];
/// The paper's input matrix `B`, as printed.
pub const PAPER_B: [[f64; 2]; 2] = [[0.5, 0.25], [0.0, 1.0]];
/// The paper's feedback gain `K`, as printed.
pub const PAPER_K: [[f64; 2]; 2] = [[1.9, -7.5], [1.0, 7.0]];

/// The closed loop `A - B K` in `f64`.
pub fn closed_loop(a: [[f64; 2]; 2], b: [[f64; 2]; 2], k: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let mut m = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            m[i][j] = a[i][j] - (b[i][0] * k[0][j] + b[i][1] * k[1][j]);
        }
    }
    m
}

/// The paper's closed loop `A - B K` computed in `f64` from the printed matrices.
pub fn paper_closed_loop() -> [[f64; 2]; 2] {
    closed_loop(PAPER_A, PAPER_B, PAPER_K)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_loop_is_diag() {
        let m = paper_closed_loop();
        assert!((m[0][0] + 2.7).abs() < 1e-12 && (m[1][1] + 4.0).abs() < 1e-12);
        assert!(m[0][1].abs() < 1e-12 && m[1][0].abs() < 1e-12);
    }

    #[test]
    fn series_matches_closed_form() {
        let m = [[-1.0, -2.0], [2.0, -1.0]];
        // exp(M s) = e^{-s} R(2s).
        let (x, y) = expm_apply(m, 0.7, (1.0, 0.0));
        let g = (-0.7f64).exp();
        assert!((x - g * (1.4f64).cos()).abs() < 1e-12 && (y - g * (1.4f64).sin()).abs() < 1e-12);
    }

    #[test]
    fn walls_and_corners() {
        let g = RefGrid::parse("type octile\nheight 3\nwidth 4\nmap\n....\n.@..\n....\n").unwrap();
        let m = paper_closed_loop();
        assert!(g.reach(m, (0.5, 0.5), (3.5, 0.5)).reachable);
        assert!(!g.reach(m, (0.5, 1.5), (3.5, 1.5)).reachable);
        let sym = [[-3.0, 0.0], [0.0, -3.0]];
        assert!(!g.reach(sym, (0.5, 0.5), (2.5, 2.5)).reachable);
        let (labels, sizes) = g.components();
        assert_eq!(sizes, vec![11]);
        assert_eq!(labels[5], None);
    }
}
