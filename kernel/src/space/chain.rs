//! The planar kinematic chain of OMPL's `KinematicChainBenchmark` (SPEC 8): `d` links of
//! length `1/d` from the origin, joint angles in `[-pi, pi)` (each an `SO(2)` angle relative
//! to the previous link), in the "horn" environment of two polylines of `d - 1` segments
//! whose narrow passage is `log(d)/d` wide.
//!
//! As OMPL defines them:
//!
//! * **Distance**: the sum over the links of the distance between the two states' link end
//!   points (`KinematicChainSpace::distance`), times the link length.
//! * **Interpolation**: each angle the short way round.
//! * **Validity**: the chain's `d` links and a stub of length 0.001 past its tip cross no
//!   environment segment and no two of them cross each other
//!   (`KinematicChainValidityChecker`, its segment test's tolerances in `f32`).
//! * **Motion check**: OMPL's `DiscreteMotionValidator` at its default resolution. The end
//!   state is checked first, then `nd - 1` interior states at `j / nd`, bisection order,
//!   where `nd = ceil(distance / (0.01 * 2 pi sqrt(d)))`. One motion check is one oracle call
//!   (SPEC 8).
//!
//! Everything is `f32` with libm ([`crate::math`]). `qrrt_harness::reference::chain` is the
//! plain `f64` version the tests compare it with.

use crate::math;
use core::f32::consts::PI;
use core::fmt;
use heapless::Vec;

/// Most links a chain holds (the state and environment buffers are this long).
pub const MAX_LINKS: usize = 32;

/// OMPL's default longest valid segment, as a fraction of the space's maximum extent.
pub const SEGMENT_FRACTION: f32 = 0.01;

/// A chain's joint angles; the first `links` are used.
pub type ChainState = [f32; MAX_LINKS];

/// Why a chain cannot be built.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ChainError {
    /// The links number fewer than 2 (the horn needs a passage) or more than [`MAX_LINKS`].
    LinksOutOfRange {
        /// Links asked for.
        links: usize,
        /// [`MAX_LINKS`].
        max: usize,
    },
}

impl fmt::Display for ChainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChainError::LinksOutOfRange { links, max } => {
                write!(f, "a chain of {links} links: must be between 2 and {max}")
            }
        }
    }
}

impl core::error::Error for ChainError {}

/// A segment from `(x0, y0)` to `(x1, y1)`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Segment {
    /// Start x.
    pub x0: f32,
    /// Start y.
    pub y0: f32,
    /// End x.
    pub x1: f32,
    /// End y.
    pub y1: f32,
}

/// Whether two segments cross: OMPL's `intersectionTest`, with its tolerances.
pub fn crosses(s0: &Segment, s1: &Segment) -> bool {
    let eps = f32::EPSILON;
    let (s10_x, s10_y) = (s0.x1 - s0.x0, s0.y1 - s0.y0);
    let (s32_x, s32_y) = (s1.x1 - s1.x0, s1.y1 - s1.y0);
    let denom = s10_x * s32_y - s32_x * s10_y;
    if math::abs(denom) < eps {
        return false; // collinear
    }
    let positive = denom > 0.0;
    let (s02_x, s02_y) = (s0.x0 - s1.x0, s0.y0 - s1.y0);
    let s_numer = s10_x * s02_y - s10_y * s02_x;
    if (s_numer < eps) == positive {
        return false;
    }
    let t_numer = s32_x * s02_y - s32_y * s02_x;
    if (t_numer < eps) == positive {
        return false;
    }
    !(((s_numer - denom > -eps) == positive) || ((t_numer - denom > eps) == positive))
}

/// `ceil(q)` as a `u32`, saturating (NaN is 0).
fn ceil_u32(q: f32) -> u32 {
    let down = math::floor(q);
    math::to_u32_sat(if down < q { down + 1.0 } else { down })
}

/// The kinematic chain in the horn (the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicChain {
    links: usize,
    link_length: f32,
    env: Vec<Segment, { 2 * MAX_LINKS }>,
    longest_segment: f32,
}

impl KinematicChain {
    /// The benchmark's chain of `links` links in the horn of passage width `log(d)/d`.
    pub fn horn(links: usize) -> Result<Self, ChainError> {
        if !(2..=MAX_LINKS).contains(&links) {
            return Err(ChainError::LinksOutOfRange { links, max: MAX_LINKS });
        }
        let d = links as f32;
        let eps = math::ln(d) / d;
        let w = 1.0 / d;
        let mut env = Vec::new();
        // The lower wall from (w, -eps), the upper from (w, eps), each d - 1 segments turning
        // by pi/d, scaled apart around the passage.
        for (y0, scale) in [(-eps, w * (1.0 + PI * eps)), (eps, w * (1.0 - PI * eps))] {
            let (mut x, mut y, mut theta) = (w, y0, 0.0f32);
            for _ in 0..links - 1 {
                theta += PI / d;
                let (xn, yn) = (x + math::cos(theta) * scale, y + math::sin(theta) * scale);
                let _ = env.push(Segment { x0: x, y0: y, x1: xn, y1: yn });
                (x, y) = (xn, yn);
            }
        }
        // RealVectorStateSpace's maximum extent over [-pi, pi]^d.
        let extent = math::sqrt(d) * 2.0 * PI;
        Ok(KinematicChain { links, link_length: w, env, longest_segment: SEGMENT_FRACTION * extent })
    }

    /// Links `d`.
    pub fn links(&self) -> usize {
        self.links
    }

    /// The environment's segments.
    pub fn environment(&self) -> &[Segment] {
        &self.env
    }

    /// The benchmark's start: the first angle 0, the others `pi/d`.
    pub fn start(&self) -> ChainState {
        let mut s = [0.0; MAX_LINKS];
        for (i, a) in s.iter_mut().enumerate().take(self.links) {
            *a = if i == 0 { 0.0 } else { PI / self.links as f32 };
        }
        s
    }

    /// The benchmark's goal: the first angle `pi - 0.001`, the others 0.
    pub fn goal(&self) -> ChainState {
        let mut s = [0.0; MAX_LINKS];
        if let Some(a) = s.first_mut() {
            *a = PI - 0.001;
        }
        s
    }

    /// The chain's joints (the link end points), origin first: `links + 1` points, the rest
    /// of the array at the origin.
    pub fn joints(&self, s: &ChainState) -> [(f32, f32); MAX_LINKS + 1] {
        let mut out = [(0.0, 0.0); MAX_LINKS + 1];
        self.points(s, &mut out);
        out
    }

    /// The chain's link end points, origin first; `out` gets `links + 1` points.
    fn points(&self, s: &ChainState, out: &mut [(f32, f32); MAX_LINKS + 1]) {
        let (mut x, mut y, mut theta) = (0.0f32, 0.0f32, 0.0f32);
        if let Some(p) = out.first_mut() {
            *p = (0.0, 0.0);
        }
        for (a, p) in s.iter().zip(out.iter_mut().skip(1)).take(self.links) {
            theta += *a;
            x += math::cos(theta) * self.link_length;
            y += math::sin(theta) * self.link_length;
            *p = (x, y);
        }
    }

    /// OMPL's distance: the link end points' distances, summed over the links.
    pub fn distance(&self, a: &ChainState, b: &ChainState) -> f32 {
        let (mut t1, mut t2, mut dx, mut dy, mut dist) = (0.0f32, 0.0f32, 0.0f32, 0.0f32, 0.0f32);
        for (&x, &y) in a.iter().zip(b.iter()).take(self.links) {
            t1 += x;
            t2 += y;
            dx += math::cos(t1) - math::cos(t2);
            dy += math::sin(t1) - math::sin(t2);
            dist += math::sqrt(dx * dx + dy * dy);
        }
        dist * self.link_length
    }

    /// The state a fraction `t` of the way from `a` to `b`, each angle the short way round.
    pub fn interpolate(&self, a: &ChainState, b: &ChainState, t: f32) -> ChainState {
        let mut out = [0.0; MAX_LINKS];
        for ((o, &from), &to) in out.iter_mut().zip(a.iter()).zip(b.iter()).take(self.links) {
            let mut diff = to - from;
            if math::abs(diff) <= PI {
                *o = from + diff * t;
            } else {
                diff = if diff > 0.0 { 2.0 * PI - diff } else { -2.0 * PI - diff };
                let mut v = from - diff * t;
                if v > PI {
                    v -= 2.0 * PI;
                } else if v < -PI {
                    v += 2.0 * PI;
                }
                *o = v;
            }
        }
        out
    }

    /// Whether `s` is valid: no link, nor the tip's stub, crosses the environment or another.
    pub fn is_valid(&self, s: &ChainState) -> bool {
        if s.iter().take(self.links).any(|a| !a.is_finite()) {
            return false;
        }
        let mut pts = [(0.0f32, 0.0f32); MAX_LINKS + 1];
        self.points(s, &mut pts);
        let theta: f32 = s.iter().take(self.links).sum();
        let mut segs: Vec<Segment, { MAX_LINKS + 1 }> = Vec::new();
        for w in pts.windows(2).take(self.links) {
            if let [(x0, y0), (x1, y1)] = *w {
                let _ = segs.push(Segment { x0, y0, x1, y1 });
            }
        }
        let (x, y) = pts.get(self.links).copied().unwrap_or((0.0, 0.0));
        let _ = segs.push(Segment {
            x0: x,
            y0: y,
            x1: x + math::cos(theta) * 0.001,
            y1: y + math::sin(theta) * 0.001,
        });
        for (i, a) in segs.iter().enumerate() {
            if segs.iter().skip(i + 1).any(|b| crosses(a, b)) {
                return false;
            }
            if self.env.iter().any(|e| crosses(a, e)) {
                return false;
            }
        }
        true
    }

    /// `RealVectorStateSpace`'s distance: Euclidean over the angles (no wrap).
    pub fn euclidean_distance(&self, a: &ChainState, b: &ChainState) -> f32 {
        let sum: f32 = a.iter().zip(b.iter()).take(self.links).map(|(x, y)| (x - y) * (x - y)).sum();
        math::sqrt(sum)
    }

    /// `RealVectorStateSpace`'s interpolation: straight, no wrap.
    pub fn lerp(&self, a: &ChainState, b: &ChainState, t: f32) -> ChainState {
        let mut out = [0.0; MAX_LINKS];
        for ((o, &from), &to) in out.iter_mut().zip(a.iter()).zip(b.iter()).take(self.links) {
            *o = from + (to - from) * t;
        }
        out
    }

    /// [`KinematicChain::check_motion`] in `RealVectorStateSpace`'s terms (the space OMPL's
    /// Python bindings can run, which cannot override a state space's distance): `nd` from the
    /// Euclidean distance, the interior states on the straight line.
    pub fn check_motion_linear(&self, a: &ChainState, b: &ChainState) -> bool {
        if a.iter().take(self.links).any(|v| !v.is_finite()) || !self.is_valid(b) {
            return false;
        }
        let nd = ceil_u32(self.euclidean_distance(a, b) / self.longest_segment);
        (1..nd).all(|j| self.is_valid(&self.lerp(a, b, j as f32 / nd as f32)))
    }

    /// OMPL's `validSegmentCount`: `ceil(distance / longest valid segment)`.
    pub fn segment_count(&self, a: &ChainState, b: &ChainState) -> u32 {
        ceil_u32(self.distance(a, b) / self.longest_segment)
    }

    /// OMPL's `DiscreteMotionValidator::checkMotion` from `a` (assumed valid) to `b`: `b`,
    /// then the `nd - 1` interior states at `j / nd`; false at the first invalid one. OMPL
    /// visits the interior states in bisection order, which changes only where it stops, not
    /// the answer (one call either way, SPEC 8). A state that is not finite is invalid.
    pub fn check_motion(&self, a: &ChainState, b: &ChainState) -> bool {
        if a.iter().take(self.links).any(|v| !v.is_finite()) || !self.is_valid(b) {
            return false;
        }
        let nd = self.segment_count(a, b);
        (1..nd).all(|j| self.is_valid(&self.interpolate(a, b, j as f32 / nd as f32)))
    }
}
