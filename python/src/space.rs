//! `qrrt.plan_space`'s native half: every planner the registry runs over a space (SPEC 8),
//! through the harness's one space dispatch (`planning::spaces::plan_on`), on a box of R^d
//! with optional SO(2) joints, whose motion checks are a Python callable. One call of the
//! callable is one oracle call.
//!
//! The GIL stays held while such a plan runs: every check is Python code. Ctrl-C ends the
//! plan at its next round, or at once when the signal interrupts the callable itself; an
//! exception raised in the callable ends the plan and propagates unchanged.

use crate::errors::{guarded, raise, Kind};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use qrrt_harness::planning::registry::{self, Surface};
use qrrt_harness::planning::spaces::{plan_on, SpacePlan, SpacePlanError};
use qrrt_harness::planning::Algo;
use qrrt_kernel::oracle::OracleError;
use qrrt_kernel::planner::qround::Search;
use qrrt_kernel::planner::{Budget, ConfigError, PlanError, PlanStats};
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qfps::SpaceQfpsConfig;
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::Space;
use qrrt_kernel::Rng;
use std::f32::consts::PI;
use std::time::Instant;

/// Most dimensions of a box space.
pub const MAX_DIM: usize = 32;
/// Each tree's node cap when none is given (`qrrt scen`'s).
pub const DEFAULT_TREE_CAP: usize = 16_384;
/// Largest database of a box-space plan.
pub const MAX_QUBITS: u32 = 16;

/// One state of a box space: its first `d` coordinates are used.
type State = [f32; MAX_DIM];

/// Where the motion checks come from.
enum Checker<'py> {
    /// A Python callable `check_motion(a, b) -> bool` (and optionally `check_state(s)`).
    Python { motion: Bound<'py, PyAny>, state: Option<Bound<'py, PyAny>> },
    /// Every motion valid, answered in Rust: the baseline that `bench/python` subtracts to
    /// measure the callable's overhead per call.
    Free,
}

/// A box of R^d (SO(2) coordinates wrap in `[-pi, pi)`) whose checks are the caller's.
struct BoxSpace<'py> {
    py: Python<'py>,
    dim: usize,
    lower: State,
    upper: State,
    so2: [bool; MAX_DIM],
    checker: Checker<'py>,
    /// The first exception a callable raised (the plan ends and this propagates).
    error: Option<PyErr>,
    motion_checks: u64,
    state_checks: u64,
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
fn wrap(a: f32) -> f32 {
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

    fn tuple(&self, s: &State) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(self.py, s.iter().take(self.dim).map(|&v| f64::from(v)))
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

fn state_of(py: Python<'_>, name: &str, v: &[f64], dim: usize) -> PyResult<State> {
    if v.len() != dim {
        return Err(raise(py, Kind::Input, format!("{name} has {} coordinates, the space {dim}", v.len())));
    }
    let mut s = [0.0f32; MAX_DIM];
    for (slot, &x) in s.iter_mut().zip(v) {
        if !x.is_finite() {
            return Err(raise(py, Kind::Input, format!("{name} has a coordinate that is not finite: {x}")));
        }
        *slot = x as f32;
    }
    Ok(s)
}

/// What a plan asked of the space planners.
pub struct SpaceRequest {
    /// A planner the registry runs over a space.
    pub algo: String,
    /// The run's seed.
    pub seed: u64,
    /// Each tree's node cap (the tree size M for RRT and q-RRT without a goal).
    pub nodes: Option<usize>,
    /// Database qubits of the quantum planners.
    pub qubits: u32,
    /// Longest step (default OMPL's 0.2 x the maximum extent); `inf` for none.
    pub range: Option<f64>,
    /// Goal bias of RRT and goal-biased q-RRT (default OMPL's 0.05).
    pub goal_bias: Option<f64>,
    /// Oracle-call budget.
    pub max_oracle_calls: u64,
    /// Wall-clock limit in seconds.
    pub time_limit: Option<f64>,
    /// The quantum planners' `k`: the adaptive rule, the true `m` (`exact`, a bound that
    /// evaluates every entry without counting it), quantum counting or BBHT.
    pub search: Search,
}

/// The search of `rule`: `adaptive`, `exact`, `counting` (7 bits), `counting:BITS` or
/// `bbht`; anything else (the plane's fitted rules among them) is refused in one line.
fn search_of(rule: &str) -> Result<Search, String> {
    let refused = || {
        format!(
            "rule {rule:?}: plan_space takes 'adaptive', 'exact', 'counting' (or 'counting:BITS') or 'bbht'"
        )
    };
    let parsed = if rule == "counting" {
        qrrt_harness::planning::QrrtRule::Counting { bits: 7 }
    } else {
        qrrt_harness::planning::QrrtRule::from_spelling(rule).map_err(|_| refused())?
    };
    let search =
        parsed.search(qrrt_kernel::planner::adaptive::AdaptiveConfig::default()).ok_or_else(refused)?;
    search.check().map_err(|e| format!("rule {rule:?}: {e}"))?;
    Ok(search)
}

/// Plan on the box `[lower, upper]` (SO(2) where `so2` is true) from `start` to `goal`, each
/// motion checked by `check_motion`. Returns the result as a dict.
#[pyfunction]
#[pyo3(signature = (lower, upper, so2, check_motion, check_state, start, goal, algo, seed, nodes, qubits, range, goal_bias, max_oracle_calls, time_limit, rule, free=false))]
#[allow(clippy::too_many_arguments)]
pub fn plan_space<'py>(
    py: Python<'py>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    so2: Vec<bool>,
    check_motion: Bound<'py, PyAny>,
    check_state: Option<Bound<'py, PyAny>>,
    start: Vec<f64>,
    goal: Option<Vec<f64>>,
    algo: String,
    seed: u64,
    nodes: Option<usize>,
    qubits: u32,
    range: Option<f64>,
    goal_bias: Option<f64>,
    max_oracle_calls: u64,
    time_limit: Option<f64>,
    rule: String,
    free: bool,
) -> PyResult<Bound<'py, PyDict>> {
    guarded(py, || {
        let input = |m: String| raise(py, Kind::Input, m);
        let search = search_of(&rule).map_err(input)?;
        let req = SpaceRequest {
            algo,
            seed,
            nodes,
            qubits,
            range,
            goal_bias,
            max_oracle_calls,
            time_limit,
            search,
        };
        let dim = lower.len();
        if dim == 0 || dim > MAX_DIM {
            return Err(input(format!("a space of {dim} dimensions: qrrt plans in 1 to {MAX_DIM}")));
        }
        if upper.len() != dim || so2.len() != dim {
            return Err(input(format!(
                "lower has {dim} bounds, upper {} and so2 {}: they must agree",
                upper.len(),
                so2.len()
            )));
        }
        let (lo, hi) = (state_of(py, "lower", &lower, dim)?, state_of(py, "upper", &upper, dim)?);
        for i in 0..dim {
            if !so2.get(i).copied().unwrap_or(false) && lo.get(i) >= hi.get(i) {
                return Err(input(format!("bound {i}: lower {} is not below upper {}", lower[i], upper[i])));
            }
        }
        if !check_motion.is_callable() {
            return Err(input("check_motion must be callable: check_motion(a, b) -> bool".into()));
        }
        if check_state.as_ref().is_some_and(|f| !f.is_callable()) {
            return Err(input("check_state must be callable: check_state(s) -> bool".into()));
        }
        let mut so2_flags = [false; MAX_DIM];
        for (f, &s) in so2_flags.iter_mut().zip(&so2) {
            *f = s;
        }
        let checker =
            if free { Checker::Free } else { Checker::Python { motion: check_motion, state: check_state } };
        let mut space = BoxSpace {
            py,
            dim,
            lower: lo,
            upper: hi,
            so2: so2_flags,
            checker,
            error: None,
            motion_checks: 0,
            state_checks: 0,
        };
        let mut start_state = state_of(py, "start", &start, dim)?;
        let mut goal_state = goal.as_deref().map(|g| state_of(py, "goal", g, dim)).transpose()?;
        for (i, &wrap_it) in so2.iter().enumerate() {
            if wrap_it {
                if let Some(v) = start_state.get_mut(i) {
                    *v = wrap(*v);
                }
                if let Some(v) = goal_state.as_mut().and_then(|g| g.get_mut(i)) {
                    *v = wrap(*v);
                }
            }
        }
        let outside = |s: &State| {
            (0..dim).any(|i| {
                !so2.get(i).copied().unwrap_or(false) && (s.get(i) < lo.get(i) || s.get(i) > hi.get(i))
            })
        };
        if outside(&start_state) {
            return Err(input(format!("start {start:?} lies outside the bounds")));
        }
        if goal_state.as_ref().is_some_and(outside) {
            return Err(input(format!(
                "goal {:?} lies outside the bounds",
                goal.clone().unwrap_or_default()
            )));
        }
        run(py, &mut space, start_state, goal_state, &req)
    })
}

fn run<'py>(
    py: Python<'py>,
    space: &mut BoxSpace<'py>,
    start: State,
    goal: Option<State>,
    req: &SpaceRequest,
) -> PyResult<Bound<'py, PyDict>> {
    let input = |m: String| raise(py, Kind::Input, m);
    let algo_name = req.algo.as_str();
    let Some(entry) = registry::by_name(algo_name).filter(|p| p.surfaces.contains(&Surface::Space)) else {
        let names = registry::on(Surface::Space).map(|p| format!("{:?}", p.name));
        return Err(input(format!(
            "algo {algo_name:?}: plan_space runs {}",
            registry::sentence_owned(names)
        )));
    };
    let algo = entry.algo;
    if goal.is_none() && !matches!(algo, Algo::Rrt | Algo::Qrrt) {
        return Err(input(format!("algo {algo_name:?} needs a goal")));
    }
    if req.qubits == 0 || req.qubits > MAX_QUBITS {
        return Err(input(format!("qubits {}: it must be in [1, {MAX_QUBITS}]", req.qubits)));
    }
    let defaults = SpaceConfig::ompl(&*space, goal);
    let goal_bias = req.goal_bias.map_or(defaults.goal_bias, |b| b as f32);
    let range = req.range.map_or(defaults.range, |r| r as f32);
    let (nodes, cap) = match (goal, req.nodes) {
        (Some(_), cap) => (qrrt_kernel::planner::FILL_TREE, cap.unwrap_or(DEFAULT_TREE_CAP)),
        (None, m) => (m.unwrap_or(11), m.unwrap_or(11)),
    };
    if cap == 0 || cap > usize::from(u16::MAX) {
        return Err(input(format!("nodes {cap}: it must be in [1, {}]", u16::MAX)));
    }
    if let Some(t) = req.time_limit.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(input(format!("time_limit {t}: it must be a positive number of seconds")));
    }
    let budget = Budget { oracle_calls: req.max_oracle_calls, samples: u64::MAX, databases: u64::MAX };
    let search = req.search;
    let c = SpaceConfig { goal_bias, range, search, budget, nodes, ..defaults };
    let mut rng = Rng::seed_from_u64(req.seed);
    let t0 = Instant::now();
    let limit = req.time_limit;
    let mut interrupted: Option<PyErr> = None;
    let keep_going = |_: &PlanStats| {
        if interrupted.is_some() {
            return false;
        }
        if let Err(e) = py.check_signals() {
            interrupted = Some(e);
            return false;
        }
        limit.is_none_or(|l| t0.elapsed().as_secs_f64() < l)
    };
    // q-FPS's waypoints move by up to OMPL's range share of a typical side.
    let deviation = sp::OMPL_RANGE_SHARE * space.max_extent() / (space.dim as f32).sqrt();
    let plan = SpacePlan {
        algo,
        config: c,
        rounds: QconnectRounds::default(),
        qfps: SpaceQfpsConfig { deviation, ..SpaceQfpsConfig::default() },
        qubits: req.qubits,
        max_nodes: cap,
    };
    let result = plan_on(&mut *space, &plan, start, &mut rng, keep_going);
    if let Some(e) = space.error.take() {
        return Err(e);
    }
    if let Some(e) = interrupted {
        return Err(e);
    }
    let out = result.map_err(|e| match e {
        SpacePlanError::Plan(PlanError::Config(ConfigError::StartBlocked)) => {
            input("the start state is invalid (check_state or check_motion said so)".into())
        }
        SpacePlanError::Plan(PlanError::Config(ConfigError::GoalBlocked)) => {
            input("the goal state is invalid (check_state or check_motion said so)".into())
        }
        SpacePlanError::Plan(PlanError::Config(other)) => input(other.to_string()),
        SpacePlanError::Plan(other) => raise(py, Kind::Plan, other.to_string()),
        other => input(other.to_string()),
    })?;
    let (stats, path, kinds) = (out.stats, out.path, out.kinds);
    let (out_tree, out_parents, goal_tree) = (out.tree, out.parents, out.goal_tree);
    let dim = space.dim;
    let coords = |s: &State| s.iter().take(dim).map(|&v| f64::from(v)).collect::<Vec<f64>>();
    let solved = goal.is_some() && !path.is_empty() && stats.status == qrrt_kernel::planner::Status::Complete;
    let length: f64 = path.windows(2).map(|w| f64::from(space.distance(&w[0], &w[1]))).sum();
    let out = PyDict::new(py);
    out.set_item("algorithm", algo_name)?;
    out.set_item("seed", req.seed)?;
    out.set_item("status", stats.status.as_str())?;
    out.set_item("solved", solved)?;
    out.set_item("oracle_calls", stats.oracle_calls)?;
    out.set_item("oracle_evaluations", stats.oracle_evaluations)?;
    out.set_item("motion_checks", space.motion_checks)?;
    out.set_item("state_checks", space.state_checks)?;
    out.set_item("databases", stats.databases)?;
    out.set_item("samples", stats.samples)?;
    out.set_item("grover_iterations", stats.grover_iterations)?;
    out.set_item("failed_final_checks", stats.failed_final_checks)?;
    out.set_item("range", range)?;
    let biased = matches!(algo, Algo::Rrt | Algo::QrrtGoal | Algo::RrtStar | Algo::QrrtStar);
    out.set_item("goal_bias", biased.then_some(goal_bias))?;
    out.set_item("nodes", out_tree.iter().map(coords).collect::<Vec<_>>())?;
    out.set_item("parents", out_parents)?;
    if let Some((states, parents)) = goal_tree {
        out.set_item("goal_nodes", states.iter().map(coords).collect::<Vec<_>>())?;
        out.set_item("goal_parents", parents)?;
    }
    if let Some(q) = kinds {
        let rounds = PyDict::new(py);
        for (name, k) in [("grow_start", q.grow_start), ("grow_goal", q.grow_goal), ("bridge", q.bridge)] {
            let d = PyDict::new(py);
            d.set_item("rounds", k.rounds)?;
            d.set_item("marked", k.marked)?;
            d.set_item("entries", k.entries)?;
            d.set_item("oracle_calls", k.calls)?;
            d.set_item("iterates", k.iterates)?;
            d.set_item("check_queries", k.check_queries)?;
            d.set_item("found", k.found)?;
            rounds.set_item(name, d)?;
        }
        out.set_item("rounds", rounds)?;
        out.set_item("direct_attempts", q.direct.attempts)?;
    }
    out.set_item("path", goal.map(|_| path.iter().map(coords).collect::<Vec<_>>()))?;
    out.set_item("path_length", solved.then_some(length))?;
    out.set_item("seconds", t0.elapsed().as_secs_f64())?;
    Ok(out)
}
