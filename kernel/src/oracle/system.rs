//! The plant and controller of SPEC 2 and its closed loop `A - B K` (paper section V-A).
//!
//! [`ClosedLoop::new`] checks that `A - B K` is Hurwitz-stable and picks the decision method:
//! the exact crossing-time walk ([`super::exact`]) when the closed loop is diagonal, the
//! conservative Lyapunov-box method ([`super::conservative`]) otherwise.

use super::{conservative, exact, OracleError};
use crate::grid::Grid;
use crate::math;
use crate::point::Point;
use core::fmt;

/// A 2 x 2 matrix, row-major.
pub type Mat2 = [[f32; 2]; 2];

/// Why a system cannot be used as an oracle.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SystemError {
    /// An entry of `A - B K` is NaN or infinite.
    NotFinite,
    /// `A - B K` is not Hurwitz-stable (needs trace < 0 and det > 0): the curve diverges.
    Unstable,
    /// [`Method::Exact`] was asked for a closed loop that is not diagonal.
    NotDiagonal,
}

impl fmt::Display for SystemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SystemError::NotFinite => "the closed loop A - B K has an entry that is not finite",
            SystemError::Unstable => "the closed loop A - B K is not stable (needs trace < 0 and det > 0)",
            SystemError::NotDiagonal => "the exact method needs a diagonal closed loop A - B K",
        })
    }
}

impl core::error::Error for SystemError {}

/// The plant and controller `x' = A x + B u`, `u = -K (x - t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LtiSystem {
    /// State matrix `A`.
    pub a: Mat2,
    /// Input matrix `B`.
    pub b: Mat2,
    /// Feedback gain `K`.
    pub k: Mat2,
}

impl LtiSystem {
    /// The paper's system (section V-A): `A = [[-1.5, -2], [1, 3]]`,
    /// `B = [[0.5, 0.25], [0, 1]]`, `K = [[1.9, -7.5], [1, 7]]`, so `A - B K = diag(-2.7, -4)`.
    pub const PAPER: LtiSystem = LtiSystem {
        a: [[-1.5, -2.0], [1.0, 3.0]],
        b: [[0.5, 0.25], [0.0, 1.0]],
        k: [[1.9, -7.5], [1.0, 7.0]],
    };

    /// `A - B K`, in a fixed operation order (row by row, `b0 k0 + b1 k1`).
    pub fn closed_loop(&self) -> Mat2 {
        let mut m = [[0.0f32; 2]; 2];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let a = self.a.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0.0);
                let b0 = self.b.get(i).and_then(|r| r.first()).copied().unwrap_or(0.0);
                let b1 = self.b.get(i).and_then(|r| r.get(1)).copied().unwrap_or(0.0);
                let k0 = self.k.first().and_then(|r| r.get(j)).copied().unwrap_or(0.0);
                let k1 = self.k.get(1).and_then(|r| r.get(j)).copied().unwrap_or(0.0);
                *v = a - (b0 * k0 + b1 * k1);
            }
        }
        m
    }
}

impl Default for LtiSystem {
    fn default() -> Self {
        LtiSystem::PAPER
    }
}

/// How the oracle decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Method {
    /// Exact cell sequence from crossing times (diagonal closed loop only).
    Exact,
    /// Conservative Lyapunov-box stepping (any stable closed loop).
    Conservative,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Solver {
    Diagonal { l1: f32, l2: f32 },
    General(conservative::Lyapunov),
}

/// A checked, stable closed loop ready to answer reachability queries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoop {
    solver: Solver,
}

pub(crate) fn mget(m: &Mat2, i: usize, j: usize) -> f32 {
    m.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0.0)
}

impl ClosedLoop {
    /// Check `A - B K` for Hurwitz stability (entries finite, `trace < 0`, `det > 0`, tested on
    /// the matrix scaled by a power of two so that no size of entry overflows) and pick
    /// [`Method::Exact`] if it is diagonal, else [`Method::Conservative`].
    pub fn new(system: &LtiSystem) -> Result<Self, SystemError> {
        let m = system.closed_loop();
        let (b, c) = (mget(&m, 0, 1), mget(&m, 1, 0));
        if b == 0.0 && c == 0.0 {
            Self::from_matrix(m, Method::Exact)
        } else {
            Self::from_matrix(m, Method::Conservative)
        }
    }

    /// Use closed-loop matrix `m` directly with the given method. [`Method::Exact`] on a
    /// non-diagonal matrix is [`SystemError::NotDiagonal`].
    pub fn from_matrix(m: Mat2, method: Method) -> Result<Self, SystemError> {
        let (a, b, c, d) = (mget(&m, 0, 0), mget(&m, 0, 1), mget(&m, 1, 0), mget(&m, 1, 1));
        if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()) {
            return Err(SystemError::NotFinite);
        }
        // Stability does not depend on scale: test the matrix scaled by a power of two, so
        // that huge entries cannot overflow the determinant nor tiny ones underflow it.
        let sigma = power_of_two_scale(&m);
        let (sa, sb, sc, sd) = (a / sigma, b / sigma, c / sigma, d / sigma);
        let trace = sa + sd;
        let det = sa * sd - sb * sc;
        if trace.is_nan() || det.is_nan() || trace >= 0.0 || det <= 0.0 {
            return Err(SystemError::Unstable);
        }
        match method {
            Method::Exact => {
                if b != 0.0 || c != 0.0 {
                    return Err(SystemError::NotDiagonal);
                }
                Ok(ClosedLoop { solver: Solver::Diagonal { l1: a, l2: d } })
            }
            Method::Conservative => {
                Ok(ClosedLoop { solver: Solver::General(conservative::Lyapunov::new(m)?) })
            }
        }
    }

    /// Which method this closed loop uses.
    pub fn method(&self) -> Method {
        match self.solver {
            Solver::Diagonal { .. } => Method::Exact,
            Solver::General(_) => Method::Conservative,
        }
    }

    /// The closed-loop matrix `A - B K`.
    pub fn matrix(&self) -> Mat2 {
        match self.solver {
            Solver::Diagonal { l1, l2 } => [[l1, 0.0], [0.0, l2]],
            Solver::General(l) => l.matrix(),
        }
    }

    /// The curve point `x(s) = t + exp((A - BK) s) (p - t)`.
    pub fn curve(&self, p: Point, t: Point, s: f32) -> Point {
        let e = mat_exp_apply(&self.matrix(), s, [p.x - t.x, p.y - t.y]);
        Point::new(t.x + e[0], t.y + e[1])
    }

    /// Whether `t` is reachable from `p` in `grid` (one evaluation, uncounted; see
    /// [`super::LtiOracle`] for the counted form). Points outside `[0, W) x [0, H)` or not
    /// finite are [`OracleError::PointOutside`]; the conservative method's step cap is
    /// [`OracleError::Undecided`].
    pub fn reachable<G: Grid + ?Sized>(&self, grid: &G, p: Point, t: Point) -> Result<bool, OracleError> {
        let pc = grid.cell_of(p).map_err(|_| OracleError::PointOutside)?;
        grid.cell_of(t).map_err(|_| OracleError::PointOutside)?;
        if !grid.is_free(i64::from(pc.0), i64::from(pc.1)) {
            return Ok(false);
        }
        match self.solver {
            Solver::Diagonal { l1, l2 } => Ok(exact::reachable(grid, l1, l2, p, t, pc)),
            Solver::General(l) => conservative::reachable(grid, &l, p, t),
        }
    }
}

/// The power of two `sigma` with `sigma <= max |m_ij| < 2 sigma` (1 for a zero matrix); the
/// exponent is clamped to the normal range.
pub(crate) fn power_of_two_scale(m: &Mat2) -> f32 {
    let big = m.iter().flatten().fold(0.0f32, |acc, &v| if math::abs(v) > acc { math::abs(v) } else { acc });
    if big.is_nan() || big <= 0.0 || big.is_infinite() {
        return 1.0;
    }
    let exponent = ((big.to_bits() >> 23) & 0xff).clamp(1, 254);
    f32::from_bits(exponent << 23)
}

/// `exp(M s) e` for a 2x2 matrix, via `M = mu I + N`, `N^2 = q I`.
pub(crate) fn mat_exp_apply(m: &Mat2, s: f32, e: [f32; 2]) -> [f32; 2] {
    let (a, b, c, d) = (mget(m, 0, 0), mget(m, 0, 1), mget(m, 1, 0), mget(m, 1, 1));
    let mu = 0.5 * (a + d);
    let q = 0.25 * (a - d) * (a - d) + b * c;
    // exp(Ms) = f0 I + f1 N with N = M - mu I.
    let (f0, f1) = if q > 0.0 {
        let dl = math::exact::sqrt(q);
        let ep = math::exact::exp((mu + dl) * s);
        let em = math::exact::exp((mu - dl) * s);
        (0.5 * (ep + em), 0.5 * (ep - em) / dl)
    } else if q < 0.0 {
        let dl = math::exact::sqrt(-q);
        let g = math::exact::exp(mu * s);
        (g * math::exact::cos(dl * s), g * math::exact::sin(dl * s) / dl)
    } else {
        let g = math::exact::exp(mu * s);
        (g, g * s)
    };
    let n = [[a - mu, b], [c, d - mu]];
    [f0 * e[0] + f1 * (n[0][0] * e[0] + n[0][1] * e[1]), f0 * e[1] + f1 * (n[1][0] * e[0] + n[1][1] * e[1])]
}
