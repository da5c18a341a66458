//! The box of R^d that `qrrt.plan_space` plans on: its geometry (SO(2) coordinates wrap in
//! `[-pi, pi)`), and its checks, a Python callable each, asked of the user's own `f64` start
//! and goal wherever the planner's `f32` state is theirs. Checks end at a time limit or when
//! a `stop()` callable says so, between any two calls: every later check is answered "blocked"
//! without calling Python (a false negative never adds an invalid edge), and the planner stops
//! at its next step.

use crate::errors::{raise, Kind};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use qrrt_kernel::oracle::OracleError;
use qrrt_kernel::space::Space;
use qrrt_kernel::Rng;
use std::f32::consts::PI;
use std::time::Instant;

/// Most dimensions of a box space.
pub const MAX_DIM: usize = 32;

/// One state of a box space: its first `d` coordinates are used.
pub type State = [f32; MAX_DIM];

/// Where the motion checks come from.
pub enum Checker<'py> {
    /// A Python callable `check_motion(a, b) -> bool` (and optionally `check_state(s)`).
    Python { motion: Bound<'py, PyAny>, state: Option<Bound<'py, PyAny>> },
    /// Every motion valid, answered in Rust: the baseline that `bench/python` subtracts to
    /// measure the callable's overhead per call.
    Free,
}

/// Why the checks ended before the planner did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The time limit passed.
    TimeLimit,
    /// The caller's `stop()` answered true (OMPL's termination condition).
    Stopped,
}

impl Ended {
    /// The status a plan that ended so reports.
    pub fn status(self) -> &'static str {
        match self {
            Ended::TimeLimit => "time_limit",
            Ended::Stopped => "stopped",
        }
    }
}

/// A box of R^d (SO(2) coordinates wrap in `[-pi, pi)`) whose checks are the caller's.
pub struct BoxSpace<'py> {
    /// The interpreter.
    pub py: Python<'py>,
    /// `d`.
    pub dim: usize,
    /// The lower bounds.
    pub lower: State,
    /// The upper bounds.
    pub upper: State,
    /// Which coordinates are SO(2) angles.
    pub so2: [bool; MAX_DIM],
    /// The checks.
    pub checker: Checker<'py>,
    /// The first exception a callable raised (the plan ends and this propagates).
    pub error: Option<PyErr>,
    /// The caller's `check_motion` calls (a state check through it not among them).
    pub motion_checks: u64,
    /// The standalone state checks (through `check_state`, or `check_motion(s, s)`).
    pub state_checks: u64,
    /// When the checks end.
    pub deadline: Option<Instant>,
    /// Asked before every check; true ends the checks.
    pub stop: Option<Bound<'py, PyAny>>,
    /// Why the checks ended, once they have.
    pub ended: Option<Ended>,
    /// The user's start and goal: each planner state that is one, rounded, and the user's own
    /// `f64` coordinates, which the checks are asked of and the results report.
    pub exact: Vec<(State, Vec<f64>)>,
}

/// The short signed difference `b - a` of two angles, in `[-pi, pi]`.
fn angle_diff(a: f32, b: f32) -> f32 {
    let mut d = b - a;
    if d > PI {
        d -= 2.0 * PI;
    } else if d < -PI {
        d += 2.0 * PI;
    }
    d
}

/// An angle brought into `[-pi, pi)`.
pub fn wrap(a: f32) -> f32 {
    let mut v = a;
    if v >= PI {
        v -= 2.0 * PI;
    } else if v < -PI {
        v += 2.0 * PI;
    }
    v
}

impl<'py> BoxSpace<'py> {
    fn diff(&self, i: usize, a: &State, b: &State) -> f32 {
        let (x, y) = (a.get(i).copied().unwrap_or(0.0), b.get(i).copied().unwrap_or(0.0));
        if self.so2.get(i).copied().unwrap_or(false) {
            angle_diff(x, y)
        } else {
            y - x
        }
    }

    /// The coordinates of `s` as the caller sees them: the user's own `f64` start or goal
    /// where `s` is its rounding, else `s` widened.
    pub fn coords(&self, s: &State) -> Vec<f64> {
        let dim = self.dim;
        let same = |r: &State| r.iter().take(dim).zip(s).all(|(a, b)| a.to_bits() == b.to_bits());
        match self.exact.iter().find(|(r, _)| same(r)) {
            Some((_, v)) => v.clone(),
            None => s.iter().take(dim).map(|&v| f64::from(v)).collect(),
        }
    }

    fn tuple(&self, s: &State) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(self.py, self.coords(s))
    }

    /// Whether the checks have ended (the time limit passed, or `stop()` said so), deciding
    /// it now if not yet.
    fn over(&mut self) -> bool {
        if self.ended.is_some() {
            return true;
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.ended = Some(Ended::TimeLimit);
            return true;
        }
        if let Some(f) = self.stop.clone() {
            match f.call0().and_then(|v| v.is_truthy()) {
                Ok(false) => {}
                Ok(true) => self.ended = Some(Ended::Stopped),
                Err(e) => {
                    if self.error.is_none() {
                        self.error = Some(e);
                    }
                    self.ended = Some(Ended::Stopped);
                }
            }
        }
        self.ended.is_some()
    }

    /// Ask the callable; an exception or a non-boolean answer is kept and ends the plan.
    fn ask(
        &mut self,
        f: &Bound<'py, PyAny>,
        args: PyResult<Bound<'py, PyTuple>>,
        what: &str,
    ) -> Result<bool, OracleError> {
        let answer = args.and_then(|a| f.call1(a));
        let verdict = match answer {
            Ok(v) => match v.extract::<bool>() {
                Ok(b) => Ok(b),
                Err(_) => {
                    let ty = v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
                    Err(raise(
                        self.py,
                        Kind::Callback,
                        format!("{what} must return a bool, it returned a {ty}"),
                    ))
                }
            },
            Err(e) => Err(e),
        };
        verdict.map_err(|e| {
            if self.error.is_none() {
                self.error = Some(e);
            }
            // The kernel only sees that no answer came; the kept exception is what the
            // caller gets.
            OracleError::Undecided
        })
    }
}

impl<'py> Space for BoxSpace<'py> {
    type State = State;

    fn sample(&self, rng: &mut Rng) -> State {
        let mut s = [0.0; MAX_DIM];
        for (i, v) in s.iter_mut().enumerate().take(self.dim) {
            let u = rng.unit_f32();
            *v = if self.so2.get(i).copied().unwrap_or(false) {
                -PI + 2.0 * PI * u
            } else {
                let (lo, hi) =
                    (self.lower.get(i).copied().unwrap_or(0.0), self.upper.get(i).copied().unwrap_or(0.0));
                lo + (hi - lo) * u
            };
        }
        s
    }

    fn distance(&self, a: &State, b: &State) -> f32 {
        self.nearness(a, b).sqrt()
    }

    /// The squared distance: monotone in the distance, so the same nearest node.
    fn nearness(&self, a: &State, b: &State) -> f32 {
        (0..self.dim).map(|i| self.diff(i, a, b)).map(|d| d * d).sum()
    }

    fn interpolate(&self, a: &State, b: &State, t: f32) -> State {
        let mut s = *a;
        for (i, v) in s.iter_mut().enumerate().take(self.dim) {
            let x = a.get(i).copied().unwrap_or(0.0) + t * self.diff(i, a, b);
            *v = if self.so2.get(i).copied().unwrap_or(false) { wrap(x) } else { x };
        }
        s
    }

    /// OMPL's `sampleUniformNear`: each coordinate moved by `(2 u - 1) deviation` and clamped
    /// into the box, an SO(2) coordinate wrapped (q-FPS's waypoints).
    fn sample_near(&self, near: &State, deviation: f32, rng: &mut Rng) -> Option<State> {
        let mut s = *near;
        for (i, v) in s.iter_mut().enumerate().take(self.dim) {
            let x = *v + (rng.unit_f32() * 2.0 - 1.0) * deviation;
            *v = if self.so2.get(i).copied().unwrap_or(false) {
                (x + PI).rem_euclid(2.0 * PI) - PI
            } else {
                let (lo, hi) =
                    (self.lower.get(i).copied().unwrap_or(0.0), self.upper.get(i).copied().unwrap_or(0.0));
                x.clamp(lo, hi)
            };
        }
        Some(s)
    }

    fn dimension(&self) -> usize {
        self.dim
    }

    /// The box's diagonal, an SO(2) coordinate counting pi (its largest distance).
    fn max_extent(&self) -> f32 {
        (0..self.dim)
            .map(|i| {
                if self.so2.get(i).copied().unwrap_or(false) {
                    PI
                } else {
                    self.upper.get(i).copied().unwrap_or(0.0) - self.lower.get(i).copied().unwrap_or(0.0)
                }
            })
            .map(|e| e * e)
            .sum::<f32>()
            .sqrt()
    }

    fn same(&self, a: &State, b: &State) -> bool {
        (0..self.dim).all(|i| self.diff(i, a, b).abs() < 2.0 * f32::EPSILON)
    }

    fn check_state(&mut self, s: &State, _rng: &mut Rng) -> Result<bool, OracleError> {
        if matches!(self.checker, Checker::Python { .. }) && self.over() {
            return Ok(false);
        }
        self.state_checks += 1;
        match &self.checker {
            Checker::Free => Ok(true),
            Checker::Python { state: Some(f), .. } => {
                let f = f.clone();
                let args = self.tuple(s).and_then(|t| PyTuple::new(self.py, [t]));
                self.ask(&f, args, "check_state")
            }
            Checker::Python { motion, state: None } => {
                let f = motion.clone();
                let args = self.tuple(s).and_then(|t| PyTuple::new(self.py, [t.clone(), t]));
                self.ask(&f, args, "check_motion")
            }
        }
    }

    fn check_motion(&mut self, a: &State, b: &State, _rng: &mut Rng) -> Result<bool, OracleError> {
        if matches!(self.checker, Checker::Python { .. }) && self.over() {
            return Ok(false);
        }
        self.motion_checks += 1;
        match &self.checker {
            Checker::Free => Ok(true),
            Checker::Python { motion, .. } => {
                let f = motion.clone();
                let args =
                    self.tuple(a).and_then(|ta| self.tuple(b).and_then(|tb| PyTuple::new(self.py, [ta, tb])));
                self.ask(&f, args, "check_motion")
            }
        }
    }

    /// Without a `check_state`, the caller's `check_motion(a, b)` decides both ends; with one
    /// (OMPL's motion validators assume the first state valid), it need not.
    fn motion_checks_start(&self) -> bool {
        !matches!(self.checker, Checker::Python { state: Some(_), .. })
    }
}
