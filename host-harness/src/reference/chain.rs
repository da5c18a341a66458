//! `f64` reference of the kinematic chain (SPEC 8), written out plainly from OMPL's
//! `demos/KinematicChain.h`: the check of `qrrt_kernel::space::chain`.

use std::f64::consts::PI;

/// A segment `(x0, y0, x1, y1)`.
pub type Seg = (f64, f64, f64, f64);

/// The horn environment of a `d`-link chain with passage half-width `log(d)/d`.
pub fn horn(d: usize) -> Vec<Seg> {
    let n = d as f64;
    let eps = n.ln() / n;
    let w = 1.0 / n;
    let mut env = Vec::new();
    for (y0, scale) in [(-eps, w * (1.0 + PI * eps)), (eps, w * (1.0 - PI * eps))] {
        let (mut x, mut y, mut theta) = (w, y0, 0.0);
        for _ in 0..d - 1 {
            theta += PI / n;
            let (xn, yn) = (x + theta.cos() * scale, y + theta.sin() * scale);
            env.push((x, y, xn, yn));
            x = xn;
            y = yn;
        }
    }
    env
}

/// OMPL's segment intersection test (its tolerances: `f64` epsilon for the denominator,
/// `f32` epsilon for the numerators).
pub fn crosses(a: Seg, b: Seg) -> bool {
    let (s10_x, s10_y) = (a.2 - a.0, a.3 - a.1);
    let (s32_x, s32_y) = (b.2 - b.0, b.3 - b.1);
    let denom = s10_x * s32_y - s32_x * s10_y;
    if denom.abs() < f64::EPSILON {
        return false;
    }
    let positive = denom > 0.0;
    let (s02_x, s02_y) = (a.0 - b.0, a.1 - b.1);
    let s_numer = s10_x * s02_y - s10_y * s02_x;
    let feps = f64::from(f32::EPSILON);
    if (s_numer < feps) == positive {
        return false;
    }
    let t_numer = s32_x * s02_y - s32_y * s02_x;
    if (t_numer < feps) == positive {
        return false;
    }
    if ((s_numer - denom > -feps) == positive) || ((t_numer - denom > feps) == positive) {
        return false;
    }
    true
}

/// Whether the chain with joint angles `s` is valid in `env`.
pub fn is_valid(s: &[f64], env: &[Seg]) -> bool {
    let len = 1.0 / s.len() as f64;
    let mut segs = Vec::new();
    let (mut x, mut y, mut theta) = (0.0f64, 0.0f64, 0.0f64);
    for a in s {
        theta += a;
        let (xn, yn) = (x + theta.cos() * len, y + theta.sin() * len);
        segs.push((x, y, xn, yn));
        x = xn;
        y = yn;
    }
    segs.push((x, y, x + theta.cos() * 0.001, y + theta.sin() * 0.001));
    for i in 0..segs.len() {
        for j in i + 1..segs.len() {
            if crosses(segs[i], segs[j]) {
                return false;
            }
        }
        for e in env {
            if crosses(segs[i], *e) {
                return false;
            }
        }
    }
    true
}

/// OMPL's chain distance.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    let (mut t1, mut t2, mut dx, mut dy, mut dist) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        t1 += x;
        t2 += y;
        dx += t1.cos() - t2.cos();
        dy += t1.sin() - t2.sin();
        dist += (dx * dx + dy * dy).sqrt();
    }
    dist / a.len() as f64
}

/// Each angle a fraction `t` of the way, the short way round.
pub fn interpolate(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(&from, &to)| {
            let diff = to - from;
            if diff.abs() <= PI {
                from + diff * t
            } else {
                let diff = if diff > 0.0 { 2.0 * PI - diff } else { -2.0 * PI - diff };
                let v = from - diff * t;
                if v > PI {
                    v - 2.0 * PI
                } else if v < -PI {
                    v + 2.0 * PI
                } else {
                    v
                }
            }
        })
        .collect()
}

/// The segment counts a motion of `dist` may have at segment length `longest`: OMPL's
/// `ceil(dist / longest)`, and, when the quotient lies within `1e-4` of an integer `n` (a
/// motion steered to exactly the range lands there: 0.2 / 0.01 = 20 segments), both `n` and
/// `n + 1`, since an `f32` computation of the quotient may fall on either side.
pub fn segment_counts(dist: f64, longest: f64) -> Vec<u32> {
    let q = dist / longest;
    let n = q.round();
    if (q - n).abs() < 1e-4 {
        vec![n as u32, n as u32 + 1]
    } else {
        vec![q.ceil() as u32]
    }
}

/// Whether `b` and the `nd - 1` interior states `interp(j / nd)` are valid.
fn valid_at(b: &[f64], nd: u32, env: &[Seg], interp: impl Fn(f64) -> Vec<f64>) -> bool {
    is_valid(b, env) && (1..nd).all(|j| is_valid(&interp(f64::from(j) / f64::from(nd)), env))
}

/// OMPL's discrete motion check at its default resolution (1 % of `2 pi sqrt(d)`), from `a`
/// (assumed valid) to `b`: true when it passes at one of [`segment_counts`].
pub fn check_motion(a: &[f64], b: &[f64], env: &[Seg]) -> bool {
    let longest = 0.01 * 2.0 * PI * (a.len() as f64).sqrt();
    segment_counts(distance(a, b), longest)
        .into_iter()
        .any(|nd| valid_at(b, nd, env, |t| interpolate(a, b, t)))
}

/// [`check_motion`] in `RealVectorStateSpace`'s terms: the segment count from the Euclidean
/// distance over the angles, the interior states on the straight line (no wrap).
pub fn check_motion_linear(a: &[f64], b: &[f64], env: &[Seg]) -> bool {
    let longest = 0.01 * 2.0 * PI * (a.len() as f64).sqrt();
    let dist = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    let lerp = |t: f64| a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect::<Vec<f64>>();
    segment_counts(dist, longest).into_iter().any(|nd| valid_at(b, nd, env, lerp))
}
