//! Path simplification as OMPL's `PathSimplifier::simplify` does it (SPEC 6), on a path whose
//! legs are closed-loop curves: shortcuts along the path, then random vertex reduction and
//! the collapse of close vertices, repeated while they improve it.
//!
//! Each attempt asks the oracle and is counted (SPEC 3 and 6). Where OMPL relies on motions
//! being straight and symmetric, this one does not:
//! * a shortcut between two points inside path legs also checks the two new partial legs
//!   (`x_a -> s0` and `s1 -> x_b`), since a point on a chord is not on the curve;
//! * a change is checked only when it makes the path shorter by curve length (OMPL checks
//!   shortcuts first, and connects vertices whatever the length: straight motions obey the
//!   triangle inequality, closed-loop curves do not);
//! * every check goes forward along the path (`reach(earlier, later)`).
//!
//! Not done: OMPL's B-spline smoothing and `findBetterGoal` (the goal is a single point).
//! The path only changes by replacing a section with legs the oracle accepted, so every leg
//! of the result is `reach(x_i, x_i+1)`.

use crate::math::f64m;
use crate::oracle::Reachability;
use crate::planner::RunError;
use crate::point::Point;
use crate::rng::Rng;
use heapless::Vec;

/// OMPL's `rangeRatio` for vertex reduction and shortcuts.
pub const RANGE_RATIO: f64 = 0.33;
/// OMPL's `snapToVertex` share of the path length.
pub const SNAP_TO_VERTEX: f64 = 0.005;
/// Rounds of the outer loop at most (OMPL repeats while it improves, up to its time limit).
pub const MAX_ROUNDS: u32 = 8;
/// Failed close-vertex pairs remembered (OMPL keeps them all); when full, collapsing stops.
pub const FAILED_PAIRS: usize = 128;

/// What simplification did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SimplifyStats {
    /// Oracle calls spent (SPEC 3: one per reachability query).
    pub oracle_calls: u64,
    /// Accepted changes.
    pub changes: u32,
}

struct Run<'a, 'b, O: Reachability + ?Sized> {
    oracle: &'a mut O,
    rng: &'a mut Rng,
    path: &'b mut [Point],
    len: usize,
    budget: u64,
    stats: SimplifyStats,
}

impl<O: Reachability + ?Sized> Run<'_, '_, O> {
    fn at(&self, i: usize) -> Point {
        self.path.get(i).copied().unwrap_or_default()
    }

    /// One counted, budgeted check; `None` when the budget is spent.
    fn check(&mut self, a: Point, b: Point) -> Result<Option<bool>, RunError> {
        if self.stats.oracle_calls >= self.budget {
            return Ok(None);
        }
        self.stats.oracle_calls += 1;
        Ok(Some(self.oracle.reachable(a, b, self.rng)?))
    }

    fn length(&self, a: Point, b: Point) -> Result<f32, RunError> {
        Ok(self.oracle.curve_length(a, b)?)
    }

    /// Curve length of the path from vertex `a` to vertex `b`.
    fn section_length(&self, a: usize, b: usize) -> Result<f32, RunError> {
        let mut total = 0.0f32;
        for k in a..b {
            total += self.length(self.at(k), self.at(k + 1))?;
        }
        Ok(total)
    }

    /// Whether joining vertices `a < b` directly is shorter, by curve length, than the path
    /// between them (OMPL assumes it always is: straight motions obey the triangle inequality,
    /// closed-loop curves do not).
    fn shorter(&self, a: usize, b: usize) -> Result<bool, RunError> {
        let direct = self.length(self.at(a), self.at(b))?;
        Ok(direct.partial_cmp(&self.section_length(a, b)?) == Some(core::cmp::Ordering::Less))
    }

    /// Remove vertices `from..to` (exclusive of `to`), shifting the rest down (element by
    /// element: the slice rotations carry panic branches).
    fn erase(&mut self, from: usize, to: usize) {
        if to <= from || to > self.len {
            return;
        }
        let k = to - from;
        for i in from..self.len - k {
            if let Some(v) = self.path.get(i + k).copied() {
                if let Some(slot) = self.path.get_mut(i) {
                    *slot = v;
                }
            }
        }
        self.len -= k;
    }

    /// A uniform integer in `[lo, hi]`.
    fn int(&mut self, lo: usize, hi: usize) -> Result<usize, RunError> {
        Ok(lo + self.rng.below((hi - lo + 1) as u64)? as usize)
    }

    /// OMPL's `reduceVertices(path, 0, 0, 0.33)`.
    fn reduce_vertices(&mut self) -> Result<bool, RunError> {
        if self.len < 3 {
            return Ok(false);
        }
        let steps = self.len;
        let (first, last) = (self.at(0), self.at(self.len - 1));
        if self.shorter(0, self.len - 1)? {
            match self.check(first, last)? {
                None => return Ok(false),
                Some(true) => {
                    self.erase(1, self.len - 1);
                    self.stats.changes += 1;
                    return Ok(true);
                }
                Some(false) => {}
            }
        }
        let mut result = false;
        let mut nochange = 0;
        for _ in 0..steps {
            if nochange >= steps || self.len < 3 {
                break;
            }
            nochange += 1;
            let max_n = self.len - 1;
            let range = 1 + f64m::floor(0.5 + self.len as f64 * RANGE_RATIO) as usize;
            let mut p1 = self.int(0, max_n)?;
            let mut p2 = self.int(p1.saturating_sub(range), max_n.min(p1 + range))?;
            if p1.abs_diff(p2) < 2 {
                if p1 + 1 < max_n {
                    p2 = p1 + 2;
                } else if p1 > 1 {
                    p2 = p1 - 2;
                } else {
                    continue;
                }
            }
            if p1 > p2 {
                core::mem::swap(&mut p1, &mut p2);
            }
            if !self.shorter(p1, p2)? {
                continue;
            }
            match self.check(self.at(p1), self.at(p2))? {
                None => break,
                Some(true) => {
                    self.erase(p1 + 1, p2);
                    self.stats.changes += 1;
                    nochange = 0;
                    result = true;
                }
                Some(false) => {}
            }
        }
        Ok(result)
    }

    /// OMPL's `collapseCloseVertices(path)`: try the closest pair of non-neighbours first.
    fn collapse_close_vertices(&mut self) -> Result<bool, RunError> {
        if self.len < 3 {
            return Ok(false);
        }
        let steps = self.len;
        let mut failed: Vec<(Point, Point), FAILED_PAIRS> = Vec::new();
        let mut result = false;
        let mut nochange = 0;
        for _ in 0..steps {
            if nochange >= steps {
                break;
            }
            nochange += 1;
            let mut best: Option<(usize, usize)> = None;
            let mut best_d = f32::INFINITY;
            for i in 0..self.len {
                for j in i + 2..self.len {
                    let (a, b) = (self.at(i), self.at(j));
                    let d = a.dist2(b);
                    if d < best_d && !failed.contains(&(a, b)) {
                        best_d = d;
                        best = Some((i, j));
                    }
                }
            }
            let Some((p1, p2)) = best else { break };
            let (a, b) = (self.at(p1), self.at(p2));
            if !self.shorter(p1, p2)? {
                if failed.push((a, b)).is_err() {
                    break;
                }
                continue;
            }
            match self.check(a, b)? {
                None => break,
                Some(true) => {
                    self.erase(p1 + 1, p2);
                    self.stats.changes += 1;
                    result = true;
                    nochange = 0;
                }
                Some(false) => {
                    if failed.push((a, b)).is_err() {
                        break;
                    }
                }
            }
        }
        Ok(result)
    }

    /// A point `dist` along the path's chords: the vertex it snaps to (within `snap`), or
    /// the segment it lies in with the interpolated point.
    fn locate(&self, dist: f64, snap: f64) -> Spot {
        let mut acc = 0.0f64;
        for k in 0..self.len.saturating_sub(1) {
            let (a, b) = (self.at(k), self.at(k + 1));
            let seg = f64m::sqrt(f64::from(a.dist2(b)));
            if dist < acc + seg {
                if dist - acc < snap {
                    return Spot::Vertex(k);
                }
                if acc + seg - dist < snap {
                    return Spot::Vertex(k + 1);
                }
                let t = ((dist - acc) / seg) as f32;
                return Spot::Inside(k, Point::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t));
            }
            acc += seg;
        }
        Spot::Vertex(self.len.saturating_sub(1))
    }

    /// OMPL's shortcut (`partialShortcutPath`'s sampling: two points along the path, the
    /// second within `rangeRatio` of the length of the first, snapped to vertices within
    /// `snapToVertex`), checked by curve length and then by the oracle.
    fn shortcut(&mut self) -> Result<bool, RunError> {
        if self.len < 3 {
            return Ok(false);
        }
        let steps = self.len;
        let mut result = false;
        let mut nochange = 0;
        for _ in 0..steps {
            if nochange >= steps || self.len < 3 {
                break;
            }
            nochange += 1;
            let total: f64 =
                (0..self.len - 1).map(|k| f64m::sqrt(f64::from(self.at(k).dist2(self.at(k + 1))))).sum();
            let (snap, rd) = (total * SNAP_TO_VERTEX, total * RANGE_RATIO);
            let d0 = self.rng.unit_f64() * total;
            let (lo, hi) = ((d0 - rd).max(0.0), (d0 + rd).min(total));
            let d1 = lo + self.rng.unit_f64() * (hi - lo);
            let (mut s0, mut s1) = (self.locate(d0, snap), self.locate(d1, snap));
            if d1 < d0 {
                core::mem::swap(&mut s0, &mut s1);
            }
            // The last vertex kept before s0, and the first kept after s1.
            let (a, p0) = match s0 {
                Spot::Vertex(v) => (v, None),
                Spot::Inside(k, q) => (k, Some(q)),
            };
            let (b, p1) = match s1 {
                Spot::Vertex(v) => (v, None),
                Spot::Inside(k, q) => (k + 1, Some(q)),
            };
            if b < a + 2 {
                continue;
            }
            let added = usize::from(p0.is_some()) + usize::from(p1.is_some());
            let new_len = self.len - (b - a - 1) + added;
            if new_len > self.path.len() || (b - a - 1 == 0 && added == 0) {
                continue;
            }
            // Old and new curve lengths of the section from x_a to x_b.
            let old = self.section_length(a, b)?;
            let mut legs: Vec<(Point, Point), 3> = Vec::new();
            let (xa, xb) = (self.at(a), self.at(b));
            let q0 = p0.unwrap_or(xa);
            let q1 = p1.unwrap_or(xb);
            if p0.is_some() {
                let _ = legs.push((xa, q0));
            }
            let _ = legs.push((q0, q1));
            if p1.is_some() {
                let _ = legs.push((q1, xb));
            }
            let mut new = 0.0f32;
            for &(u, v) in legs.iter() {
                new += self.length(u, v)?;
            }
            if new.partial_cmp(&old) != Some(core::cmp::Ordering::Less) {
                continue;
            }
            let mut valid = true;
            for &(u, v) in legs.iter() {
                match self.check(u, v)? {
                    None => return Ok(result),
                    Some(ok) => valid = ok,
                }
                if !valid {
                    break;
                }
            }
            if !valid {
                continue;
            }
            // Replace x_a+1 .. x_b-1 with the new interior points.
            self.erase(a + 1, b);
            for (at, q) in (a + 1..).zip([p0, p1].into_iter().flatten()) {
                self.insert(at, q);
            }
            self.stats.changes += 1;
            nochange = 0;
            result = true;
        }
        Ok(result)
    }

    /// Insert `q` at `i` (the caller checked the room), shifting the rest up.
    fn insert(&mut self, i: usize, q: Point) {
        if self.len >= self.path.len() || i > self.len {
            return;
        }
        for j in (i..self.len).rev() {
            if let Some(v) = self.path.get(j).copied() {
                if let Some(slot) = self.path.get_mut(j + 1) {
                    *slot = v;
                }
            }
        }
        if let Some(slot) = self.path.get_mut(i) {
            *slot = q;
        }
        self.len += 1;
    }
}

#[derive(Clone, Copy)]
enum Spot {
    Vertex(usize),
    Inside(usize, Point),
}

/// Simplify the path `path[..len]` in place (start and end stay), spending at most
/// `max_calls` oracle calls; `path` beyond `len` is room for the points shortcuts add.
/// Returns the new length and the counters. The loop follows OMPL 2's `simplify`:
/// shortcuts (up to 5 passes while they improve), vertex reduction, close-vertex collapse,
/// vertex reduction again (up to 5 passes), repeated while the reduction improves, at most
/// [`MAX_ROUNDS`] rounds.
pub fn simplify<O: Reachability + ?Sized>(
    oracle: &mut O,
    path: &mut [Point],
    len: usize,
    max_calls: u64,
    rng: &mut Rng,
) -> Result<(usize, SimplifyStats), RunError> {
    let len = len.min(path.len());
    let mut run = Run { oracle, rng, path, len, budget: max_calls, stats: SimplifyStats::default() };
    for _ in 0..MAX_ROUNDS {
        for _ in 0..5 {
            if !run.shortcut()? {
                break;
            }
        }
        let mut more = run.reduce_vertices()?;
        run.collapse_close_vertices()?;
        for _ in 0..5 {
            if !more {
                break;
            }
            more = run.reduce_vertices()?;
        }
        if !more || run.stats.oracle_calls >= run.budget {
            break;
        }
    }
    Ok((run.len, run.stats))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Lattice32;
    use crate::oracle::{LtiOracle, LtiSystem};

    #[test]
    fn points_along_the_path_land_in_their_segment() {
        let l = Lattice32::new(20, 20).unwrap();
        let mut oracle = LtiOracle::new(&l, &LtiSystem::PAPER).unwrap();
        let mut rng = Rng::seed_from_u64(1);
        let mut path =
            [Point::new(1.0, 1.0), Point::new(11.0, 1.0), Point::new(11.0, 11.0), Point::default()];
        let run = Run {
            oracle: &mut oracle,
            rng: &mut rng,
            path: &mut path,
            len: 3,
            budget: 0,
            stats: SimplifyStats::default(),
        };
        // 15 cells along: the middle of the second segment.
        assert!(matches!(run.locate(15.0, 0.1), Spot::Inside(1, q) if q == Point::new(11.0, 6.0)));
        assert!(matches!(run.locate(9.95, 0.1), Spot::Vertex(1)));
        assert!(matches!(run.locate(0.05, 0.1), Spot::Vertex(0)));
        assert!(matches!(run.locate(19.99, 0.1), Spot::Vertex(2)));
    }

    #[test]
    fn simplification_never_lengthens_and_counts_its_checks() {
        let l = Lattice32::new(20, 20).unwrap();
        let mut oracle = LtiOracle::new(&l, &LtiSystem::PAPER).unwrap();
        let mut rng = Rng::seed_from_u64(2);
        let zigzag = [(1.5, 1.5), (6.5, 9.5), (9.5, 2.5), (13.5, 12.5), (18.5, 3.5), (18.5, 18.5)];
        let mut path = [Point::default(); 16];
        for (slot, &(x, y)) in path.iter_mut().zip(zigzag.iter()) {
            *slot = Point::new(x, y);
        }
        let length = |p: &[Point], o: &LtiOracle<'_, Lattice32>| -> f32 {
            p.windows(2).map(|w| o.curve_length(w[0], w[1]).unwrap()).sum()
        };
        let before = length(&path[..6], &oracle);
        let (n, st) = simplify(&mut oracle, &mut path, 6, 1_000, &mut rng).unwrap();
        let after = length(&path[..n], &oracle);
        assert!(after < before, "{after} >= {before}");
        assert_eq!((path[0], path[n - 1]), (Point::new(1.5, 1.5), Point::new(18.5, 18.5)));
        assert_eq!(oracle.evaluations(), st.oracle_calls);
        assert!(st.oracle_calls <= 1_000 && st.changes > 0);
    }
}
