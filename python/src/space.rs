//! `qrrt.plan_space`'s native half: every planner the registry runs over a space (SPEC 8),
//! through the harness's one space dispatch (`planning::spaces::plan_on`), on a box of R^d
//! with optional SO(2) joints, whose motion checks are a Python callable. One call of the
//! callable is one oracle call.
//!
//! The GIL stays held while such a plan runs: every check is Python code. Ctrl-C ends the
//! plan at its next round, or at once when the signal interrupts the callable itself; an
//! exception raised in the callable ends the plan and propagates unchanged.

use crate::boxspace::{wrap, BoxSpace, Checker, Ended, State, MAX_DIM};
use crate::errors::{guarded, raise, Kind};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use qrrt_harness::planning::registry::{self, Surface};
use qrrt_harness::planning::spaces::{plan_on, SpacePlan, SpacePlanError};
use qrrt_harness::planning::Algo;
use qrrt_kernel::planner::qround::Search;
use qrrt_kernel::planner::{Budget, ConfigError, PlanError, PlanStats};
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qfps::SpaceQfpsConfig;
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::Space;
use qrrt_kernel::Rng;
use std::time::{Duration, Instant};

/// Each tree's node cap when none is given (`qrrt scen`'s).
pub const DEFAULT_TREE_CAP: usize = 16_384;
/// Largest database of a box-space plan.
pub const MAX_QUBITS: u32 = 16;

/// An angle brought into `[-pi, pi)` in `f64`.
fn wrap_f64(a: f64) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    let v = (a + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI;
    if v >= std::f64::consts::PI {
        v - tau
    } else {
        v
    }
}

/// The state of a user's point: `f32` coordinates, each finite as an `f32` (a coordinate
/// beyond `f32::MAX` such as `1e300`, finite as an `f64`, is refused).
fn state_of(py: Python<'_>, name: &str, v: &[f64], dim: usize) -> PyResult<State> {
    if v.len() != dim {
        return Err(raise(py, Kind::Input, format!("{name} has {} coordinates, the space {dim}", v.len())));
    }
    let mut s = [0.0f32; MAX_DIM];
    for (slot, &x) in s.iter_mut().zip(v) {
        if !(x as f32).is_finite() {
            return Err(raise(
                py,
                Kind::Input,
                format!("{name} has a coordinate that is not finite as the kernel's f32: {x:?}"),
            ));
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
#[pyo3(signature = (lower, upper, so2, check_motion, check_state, start, goal, algo, seed, nodes, qubits, range, goal_bias, max_oracle_calls, time_limit, rule, stop=None, free=false))]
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
    stop: Option<Bound<'py, PyAny>>,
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
        if stop.as_ref().is_some_and(|f| !f.is_callable()) {
            return Err(input("stop must be callable: stop() -> bool".into()));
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
            deadline: None,
            stop,
            ended: None,
            exact: Vec::new(),
        };
        if !space.max_extent().is_finite() {
            return Err(input(format!(
                "the box from {lower:?} to {upper:?} has a diagonal that is not finite as an f32"
            )));
        }
        // The user's start and goal, SO(2) coordinates wrapped (in f64, so that the planner's
        // state is their rounding): the checks are asked of these, and the path ends at them.
        let wrapped = |v: &[f64]| -> Vec<f64> {
            v.iter().zip(&so2).map(|(&x, &w)| if w { wrap_f64(x) } else { x }).collect()
        };
        let (start_exact, goal_exact) = (wrapped(&start), goal.as_deref().map(wrapped));
        let mut start_state = state_of(py, "start", &start_exact, dim)?;
        let mut goal_state = goal_exact.as_deref().map(|g| state_of(py, "goal", g, dim)).transpose()?;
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
        space.exact.push((start_state, start_exact));
        if let (Some(g), Some(e)) = (goal_state, goal_exact) {
            space.exact.push((g, e));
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
    // The checks end at the deadline or at `stop()` (BoxSpace::over), the planner at its next
    // step (here).
    space.deadline = limit.and_then(|l| t0.checked_add(Duration::from_secs_f64(l)));
    let stop = space.stop.clone();
    let mut interrupted: Option<PyErr> = None;
    let mut ended: Option<Ended> = None;
    let keep_going = |_: &PlanStats| {
        if interrupted.is_some() || ended.is_some() {
            return false;
        }
        if let Err(e) = py.check_signals() {
            interrupted = Some(e);
            return false;
        }
        if limit.is_some_and(|l| t0.elapsed().as_secs_f64() >= l) {
            ended = Some(Ended::TimeLimit);
            return false;
        }
        match stop.as_ref().map(|f| f.call0().and_then(|v| v.is_truthy())) {
            Some(Ok(true)) => ended = Some(Ended::Stopped),
            Some(Err(e)) => interrupted = Some(e),
            _ => {}
        }
        ended.is_none() && interrupted.is_none()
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
    let coords = |s: &State| space.coords(s);
    let solved = goal.is_some() && !path.is_empty() && stats.status == qrrt_kernel::planner::Status::Complete;
    let length: f64 = path.windows(2).map(|w| f64::from(space.distance(&w[0], &w[1]))).sum();
    let out = PyDict::new(py);
    out.set_item("algorithm", algo_name)?;
    out.set_item("seed", req.seed)?;
    // A plan the time limit or `stop()` ended reports so (a path it found stands: every edge
    // of it was checked before the end).
    let ended =
        space.ended.or(ended).filter(|_| stats.status == qrrt_kernel::planner::Status::BudgetExhausted);
    out.set_item("status", ended.map_or(stats.status.as_str(), Ended::status))?;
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
