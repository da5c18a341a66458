//! Uniform points (SPEC 1: points are `f32` pairs in `[0, W) x [0, H)`): in the whole map, Algorithm
//! 2 line 4's random point, or in one cell (a random start).

use super::Cell;
use crate::point::Point;
use crate::rng::Rng;

/// The largest `f32` strictly below `x` (for positive finite `x`).
#[inline]
fn below(x: f32) -> f32 {
    f32::from_bits(x.to_bits() - 1)
}

/// Clamp `v` into `[lo, hi)` where `hi > lo >= 0` (rounding in `lo + u` can reach `hi`).
#[inline]
pub fn clamp_half_open(v: f32, lo: f32, hi: f32) -> f32 {
    if v >= hi {
        below(hi)
    } else if v < lo {
        lo
    } else {
        v
    }
}

/// A uniform point in cell `(i, j)`, i.e. in `[i, i+1) x [j, j+1)`: `i + u` with `u` from
/// [`Rng::unit_f32`], clamped below `i + 1` where `f32` rounding would reach it.
pub fn point_in_cell(cell: Cell, rng: &mut Rng) -> Point {
    let (i, j) = (cell.0 as f32, cell.1 as f32);
    let x = clamp_half_open(i + rng.unit_f32(), i, i + 1.0);
    let y = clamp_half_open(j + rng.unit_f32(), j, j + 1.0);
    Point::new(x, y)
}

/// A uniform point in `[0, W) x [0, H)` (q-RRT's and RRT's "random point").
pub fn uniform_point(width: u32, height: u32, rng: &mut Rng) -> Point {
    let (w, h) = (width as f32, height as f32);
    let x = clamp_half_open(rng.unit_f32() * w, 0.0, w);
    let y = clamp_half_open(rng.unit_f32() * h, 0.0, h);
    Point::new(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_stay_half_open() {
        assert_eq!(clamp_half_open(256.0, 255.0, 256.0), below(256.0));
        let mut rng = Rng::seed_from_u64(4);
        for _ in 0..10_000 {
            let p = point_in_cell((255, 3), &mut rng);
            assert!((255.0..256.0).contains(&p.x) && (3.0..4.0).contains(&p.y));
            let p = uniform_point(72, 5, &mut rng);
            assert!((0.0..72.0).contains(&p.x) && (0.0..5.0).contains(&p.y));
        }
    }
}
