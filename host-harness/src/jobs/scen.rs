//! Moving AI scenario runs (`qrrt scen`): every problem of a `.scen` file with each planner,
//! results by problem and by bucket, plots, and OMPL's benchmark log.
//!
//! A problem (SPEC 1) is solved when the tree holds the exact goal point, joined to its parent
//! by the oracle: the planners try the goal from every node that lands within the goal
//! radius (`qrrt_kernel::planner::Goal`). Path length is measured along the real closed-loop
//! curves of the tree edges (the `f64` reference's arc length), and compared with the
//! scenario's optimal 8-connected octile length.

use crate::agreement::closed_loop_f64;
use crate::io::maps::{self, HostLattice};
use crate::jobs::experiment::case_seed;
use crate::planning::{
    self, Algo, PlanRequest, Planner, QfpsRequest, QrrtRule, QuantumGoalRequest, TreeRequest,
};
use crate::reference::curve_length;
use qrrt_kernel::grid::scen::{scenarios, Scenario};
use qrrt_kernel::grid::Grid;
use qrrt_kernel::planner::adaptive::AdaptiveConfig;
use qrrt_kernel::planner::qconnect::Interleave;
use qrrt_kernel::planner::qgoal::GoalBiasDesign;
use qrrt_kernel::planner::{Budget, Status};
use qrrt_kernel::{Point, Rng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

mod summary;
pub use summary::*;

/// Why a scenario run failed; messages name the scenario file and line.
#[derive(Debug, thiserror::Error)]
pub enum ScenError {
    /// The scenario file could not be read.
    #[error("cannot read {}: {source}", .path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A line of it does not parse.
    #[error("{}: {source}", .path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The kernel's parse error (it names the line).
        source: qrrt_kernel::grid::scen::ScenError,
    },
    /// A problem's map could not be read.
    #[error("{}: line {line}: map {name}: {source} (give the maps' folder with --map-dir)", .path.display())]
    Map {
        /// The scenario file.
        path: PathBuf,
        /// Its line.
        line: u32,
        /// The map's name.
        name: String,
        /// Why.
        source: Box<maps::MapFileError>,
    },
    /// A problem whose map name or size does not match the map.
    #[error("{}: {source} (map {name} is {width} x {height})", .path.display())]
    MapSize {
        /// The scenario file.
        path: PathBuf,
        /// The kernel's check (it names the line).
        source: qrrt_kernel::grid::scen::ScenError,
        /// The map's name.
        name: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// A start or goal in a blocked cell.
    #[error("{}: line {line}: the {what} cell ({}, {}) is blocked on {name}", .path.display(), .cell.0, .cell.1)]
    Blocked {
        /// The scenario file.
        path: PathBuf,
        /// Its line.
        line: u32,
        /// `start` or `goal`.
        what: &'static str,
        /// The cell.
        cell: (u32, u32),
        /// The map's name.
        name: String,
    },
    /// A file without problems.
    #[error("{}: no scenarios after the version line", .path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// A time limit too long for a `Duration`.
    #[error("a time limit of {0} s is not a duration (at most about 1.8e19 s)")]
    TimeLimit(f64),
    /// One run's plan, with its line and planner.
    #[error("line {line} ({planner}): {source}")]
    Run {
        /// The problem's line.
        line: u32,
        /// The planner's name.
        planner: String,
        /// Why.
        source: planning::PlanningError,
    },
    /// A map's preparation.
    #[error(transparent)]
    Planning(#[from] planning::PlanningError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
    /// A map the run did not load (a caller's mistake).
    #[error("map {0} not loaded")]
    NotLoaded(String),
    /// A map the run did not prepare (a caller's mistake).
    #[error("map {0} not prepared")]
    NotPrepared(String),
    /// A planner that is not a quantum goal planner asked for as one (a caller's mistake).
    #[error("not a quantum goal planner")]
    NotQuantumGoal,
}

/// What a scenario run does. Serialised as it is into the run's `run.json`
/// ([`crate::io::shard::ScenManifest`]), so the manifest holds every setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenConfig {
    /// Planners, in report order.
    pub algos: Vec<Algo>,
    /// q-RRT's iteration rule.
    pub rule: QrrtRule,
    /// Database qubits of q-RRT and q-FPS.
    pub qubits: u32,
    /// Tree cap (a problem not solved by then is a failure, status `tree_full`).
    pub max_nodes: usize,
    /// Oracle-call budget per run (SPEC 3 accounting).
    pub max_oracle_calls: u64,
    /// Radius around the goal within which the planners try the goal itself.
    pub goal_radius: f32,
    /// Master seed; each run's seed derives from it, the planner and the problem's index.
    pub seed: u64,
    /// Run only the problems with `index % n == k - 1` (`(k, n)`, 1-based `k`).
    pub shard: (usize, usize),
    /// Goal bias of RRT and RRT* (`None`: OMPL's 0.05, SPEC 6).
    pub goal_bias: Option<f32>,
    /// Range of the classical planners (`None`: OMPL's 0.2 x the diagonal; `f32::INFINITY`:
    /// none, with `goal_bias` 0 the paper's RRT).
    pub range: Option<f32>,
    /// Simplify every found path (OMPL's `PathSimplifier`; its checks are counted).
    pub simplify: bool,
    /// Oracle calls each simplification may spend, beyond `max_oracle_calls`.
    pub simplify_budget: u64,
    /// Wall-clock limit of each run's planning, in seconds.
    pub time_limit: Option<f64>,
    /// Runs per problem and planner, each with its own derived seed.
    pub runs: usize,
    /// Where qrrt-goal's goal bias acts.
    #[serde(with = "crate::io::names::design")]
    pub design: GoalBiasDesign,
    /// When qrrt-connect's bridge rounds run.
    #[serde(with = "crate::io::names::interleave")]
    pub interleave: Interleave,
    /// qrrt-connect's direct classical connection attempts (`--no-direct`: off). A manifest
    /// written before them (and before 3-call bridges) lacks the field and is refused.
    pub direct: bool,
    /// Workers of the parallel planners (pqrrt, parallel-rrt; `--workers`). A manifest
    /// written before them has none and gets the authors' 8.
    #[serde(default = "default_workers")]
    pub workers: usize,
    /// qrrt-star's amplified choose-parent and rewiring (`--amplified-insert`); a manifest
    /// written before it has none.
    #[serde(default)]
    pub amplified: bool,
}

fn default_workers() -> usize {
    crate::planning::DEFAULT_WORKERS
}

impl ScenConfig {
    /// The planner's name in results and logs (`rrt`, `qrrt_adaptive`, `qfps`).
    pub fn planner_name(&self, algo: Algo) -> String {
        let exact = if self.rule == QrrtRule::Exact { "_exact" } else { "" };
        match algo {
            Algo::Qrrt => format!("qrrt_{}", self.rule.name()),
            Algo::Pqrrt => format!("pqrrt_{}_p{}", self.rule.name(), self.workers),
            Algo::ParallelRrt => format!("parallel-rrt_p{}", self.workers),
            Algo::QrrtGoal | Algo::QrrtStar => {
                // The default design has no suffix.
                let design = if self.design == GoalBiasDesign::default() {
                    ""
                } else if self.design == GoalBiasDesign::Entries {
                    "_entries"
                } else {
                    "_attempt"
                };
                let amplified = if self.amplified && algo == Algo::QrrtStar { "_amplified" } else { "" };
                format!("{}{design}{exact}{amplified}", algo.name())
            }
            Algo::QrrtConnect | Algo::PqrrtConnect => {
                let schedule = match self.interleave {
                    i if i == Interleave::default() => String::new(),
                    Interleave::Balanced { percent } => format!("_b{percent}"),
                    Interleave::Every { grows } => format!("_e{grows}"),
                };
                let direct = if self.direct { "" } else { "_nodirect" };
                let workers =
                    if algo == Algo::PqrrtConnect { format!("_p{}", self.workers) } else { String::new() };
                format!("{}{schedule}{direct}{exact}{workers}", algo.name())
            }
            Algo::ParallelRrtConnect => format!("parallel-rrt-connect_p{}", self.workers),
            other => other.name().into(),
        }
    }

    fn request(&self, algo: Algo, p: &Problem, seed: u64) -> Result<PlanRequest, ScenError> {
        let goal = Some((p.goal, self.goal_radius));
        let mut req = match algo {
            Algo::Rrt => PlanRequest::rrt(self.max_nodes).with_tree(|t| t.goal = goal),
            Algo::RrtConnect | Algo::RrtStar => {
                let t = TreeRequest { nodes: self.max_nodes, goal, ..TreeRequest::default() };
                PlanRequest::new(if algo == Algo::RrtConnect {
                    Planner::RrtConnect(t)
                } else {
                    Planner::RrtStar(t)
                })
            }
            Algo::Qrrt | Algo::Pqrrt => {
                let workers = (algo == Algo::Pqrrt).then_some(self.workers);
                PlanRequest::qrrt(self.max_nodes, self.qubits, self.rule)
                    .with_tree(|t| t.goal = goal)
                    .with_workers(workers)
            }
            Algo::ParallelRrt => {
                let tree = TreeRequest { nodes: self.max_nodes, goal, ..TreeRequest::default() };
                PlanRequest::new(Planner::ParallelRrt { tree, workers: self.workers })
            }
            Algo::ParallelRrtConnect => {
                let tree = TreeRequest { nodes: self.max_nodes, goal, ..TreeRequest::default() };
                PlanRequest::new(Planner::ParallelRrtConnect { tree, workers: self.workers })
            }
            Algo::QrrtGoal | Algo::QrrtConnect | Algo::QrrtStar | Algo::PqrrtConnect => {
                let t = TreeRequest { nodes: self.max_nodes, goal, ..TreeRequest::default() };
                let q = QuantumGoalRequest {
                    qubits: self.qubits,
                    search: self.rule.search(AdaptiveConfig::default()).unwrap_or_default(),
                    design: self.design,
                    interleave: self.interleave,
                    direct: self.direct,
                    amplified: self.amplified,
                    ..QuantumGoalRequest::new(t)
                };
                let planner = match algo {
                    Algo::PqrrtConnect => Planner::PqrrtConnect { quantum: q, workers: self.workers },
                    _ => q.planner(algo).ok_or(ScenError::NotQuantumGoal)?,
                };
                PlanRequest::new(planner)
            }
            Algo::Qfps => PlanRequest::new(Planner::Qfps(QfpsRequest {
                goal: (p.goal, self.goal_radius),
                qubits: self.qubits,
                ..QfpsRequest::to(p.goal)
            })),
        };
        if algo.is_classical_tree() || algo.is_quantum_goal() {
            req = req.with_tree(|t| {
                t.goal_bias = self.goal_bias;
                t.range = self.range;
            });
        }
        req.simplify = self.simplify && algo != Algo::Qfps;
        req.simplify_budget = self.simplify_budget;
        req.time_limit = match self.time_limit {
            None => None,
            Some(t) => Some(std::time::Duration::try_from_secs_f64(t).map_err(|_| ScenError::TimeLimit(t))?),
        };
        req.start = Some(p.start);
        req.seed = seed;
        req.budget = Budget { oracle_calls: self.max_oracle_calls, ..Budget::default() };
        Ok(req)
    }
}

/// One problem of a scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// 0-based index among the file's problems.
    pub index: usize,
    /// 1-based line in the file.
    pub line: u32,
    /// Moving AI bucket.
    pub bucket: u32,
    /// Map file name.
    pub map: String,
    /// Start point (the start cell's centre).
    #[serde(serialize_with = "point", deserialize_with = "point_back")]
    pub start: Point,
    /// Goal point (the goal cell's centre).
    #[serde(serialize_with = "point", deserialize_with = "point_back")]
    pub goal: Point,
    /// Optimal octile length.
    pub optimal: f64,
}

fn point<S: serde::Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
    [p.x, p.y].serialize(s)
}

fn point_back<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Point, D::Error> {
    let [x, y] = <[f32; 2]>::deserialize(d)?;
    Ok(Point::new(x, y))
}

/// The problems of `scen` and their maps, loaded from `map_dir`. Every map is read once; a
/// problem whose map name or size does not match its map, or whose start or goal cell is
/// blocked, is an error naming the line.
pub fn load(scen: &Path, map_dir: &Path) -> Result<(Vec<Problem>, BTreeMap<String, HostLattice>), ScenError> {
    let bytes = std::fs::read(scen).map_err(|source| ScenError::Read { path: scen.into(), source })?;
    let mut problems = Vec::new();
    let mut lattices: BTreeMap<String, HostLattice> = BTreeMap::new();
    for (index, s) in scenarios(&bytes).enumerate() {
        let s: Scenario<'_> = s.map_err(|source| ScenError::Parse { path: scen.into(), source })?;
        let name = String::from_utf8_lossy(s.map_name()).into_owned();
        if !lattices.contains_key(&name) {
            let path: PathBuf = map_dir.join(&name);
            let lattice = maps::load(&path).map_err(|e| ScenError::Map {
                path: scen.into(),
                line: s.line,
                name: name.clone(),
                source: Box::new(e),
            })?;
            lattices.insert(name.clone(), lattice);
        }
        let lattice = lattices.get(&name).ok_or_else(|| ScenError::NotLoaded(name.clone()))?;
        s.check_map(name.as_bytes(), lattice.width(), lattice.height()).map_err(|source| {
            ScenError::MapSize {
                path: scen.into(),
                source,
                name: name.clone(),
                width: lattice.width(),
                height: lattice.height(),
            }
        })?;
        for (what, (x, y)) in [("start", s.start), ("goal", s.goal)] {
            if !lattice.is_free(i64::from(x), i64::from(y)) {
                return Err(ScenError::Blocked { path: scen.into(), line: s.line, what, cell: (x, y), name });
            }
        }
        problems.push(Problem {
            index,
            line: s.line,
            bucket: s.bucket,
            map: name,
            start: s.start_point(),
            goal: s.goal_point(),
            optimal: s.optimal,
        });
    }
    if problems.is_empty() {
        return Err(ScenError::Empty { path: scen.into() });
    }
    Ok((problems, lattices))
}

/// One planner on one problem. Serialised without its wall time, so that `results.json` and
/// `results.csv` depend on the inputs and seed alone (the times go to `timings.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenResult {
    /// The problem.
    #[serde(flatten)]
    pub problem: Problem,
    /// Planner name ([`ScenConfig::planner_name`]).
    pub planner: String,
    /// Which of the problem's runs this is (0-based; `--runs`).
    #[serde(default)]
    pub run: usize,
    /// The run's seed.
    pub seed: u64,
    /// Whether the tree holds the exact goal, joined by the oracle.
    pub solved: bool,
    /// How the plan ended (SPEC 5 spelling).
    #[serde(serialize_with = "planning::status_name", deserialize_with = "planning::status_from_name")]
    pub status: Status,
    /// Oracle calls (SPEC 3).
    pub oracle_calls: u64,
    /// Classical evaluations for phase masks.
    pub oracle_evaluations: u64,
    /// Tree nodes, both trees for RRT-Connect (path waypoints for q-FPS).
    pub nodes: usize,
    /// Goal attempts (one oracle call each).
    pub goal_attempts: u64,
    /// Path length along the closed-loop curves (solved runs).
    pub path_length: Option<f64>,
    /// `path_length / optimal` (solved runs with a positive optimal length).
    pub length_ratio: Option<f64>,
    /// Length of the simplified path (solved runs, with simplification on).
    #[serde(default)]
    pub simplified_length: Option<f64>,
    /// `simplified_length / optimal`.
    #[serde(default)]
    pub simplified_ratio: Option<f64>,
    /// Oracle calls the simplification spent (included in `oracle_calls`).
    #[serde(default)]
    pub simplify_oracle_calls: u64,
    /// The path's waypoints, start to goal (the simplified path when simplification ran).
    #[serde(default)]
    pub path: Vec<[f32; 2]>,
    /// Legs of the raw path (solved runs).
    #[serde(default)]
    pub path_segments: Option<usize>,
    /// Legs of the simplified path (solved runs, with simplification on).
    #[serde(default)]
    pub simplified_segments: Option<usize>,
    /// Goal bias in use (classical planners).
    #[serde(default)]
    pub goal_bias: Option<f32>,
    /// Range in use (classical planners).
    #[serde(default)]
    pub range: Option<f32>,
    /// Edges the exact reference rejects (always 0 with the perfect oracle).
    pub infeasible_edges: u64,
    /// The goal-directed quantum planners' realised reachable share by kind of round
    /// (`grow_start`, `grow_goal`, `bridge`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shares: Option<BTreeMap<String, f64>>,
    /// A parallel planner's depth (the calls on the longest worker's path; `oracle_calls` is
    /// the total over all workers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parallel_depth: Option<u64>,
    /// Planning time in seconds (the only field that differs between runs of the same seed;
    /// not serialised).
    #[serde(skip)]
    pub time_s: f64,
    /// The part of `time_s` the simplification took (not serialised).
    #[serde(skip)]
    pub simplify_time_s: f64,
}

/// The problems of this shard.
pub fn shard(problems: &[Problem], (k, n): (usize, usize)) -> Vec<Problem> {
    problems.iter().filter(|p| n > 0 && p.index % n == k.saturating_sub(1)).cloned().collect()
}

/// The seed of run `run` of planner `ai` on problem `index`: with one run per problem, the
/// seed of every run before `--runs` existed.
pub fn run_seed(cfg: &ScenConfig, ai: usize, index: usize, run: usize) -> u64 {
    case_seed(cfg.seed, ai, index * cfg.runs.max(1) + run)
}

/// Run every planner on every problem, `cfg.runs` times each, in parallel (rayon's current
/// pool); `tick` is called once per finished run. Results are in (problem, planner, run)
/// order whatever the thread count.
pub fn run(
    cfg: &ScenConfig,
    problems: &[Problem],
    lattices: &BTreeMap<String, HostLattice>,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<ScenResult>, ScenError> {
    let runs = cfg.runs.max(1);
    let jobs: Vec<(usize, usize, usize)> = (0..problems.len())
        .flat_map(|p| (0..cfg.algos.len()).flat_map(move |a| (0..runs).map(move |k| (p, a, k))))
        .collect();
    let closed_loop = closed_loop_f64(&qrrt_kernel::oracle::LtiSystem::PAPER);
    // Each map's components and summed-area table, once (not once per run).
    let preps: BTreeMap<&String, planning::MapPrep> = lattices
        .iter()
        .map(|(name, l)| planning::MapPrep::new(l).map(|p| (name, p)))
        .collect::<Result<_, planning::PlanningError>>()?;
    jobs.par_iter()
        .map(|&(pi, ai, run)| {
            let (p, algo) = (&problems[pi], cfg.algos[ai]);
            let lattice = lattices.get(&p.map).ok_or_else(|| ScenError::NotLoaded(p.map.clone()))?;
            let seed = run_seed(cfg, ai, p.index, run);
            let req = cfg.request(algo, p, seed)?;
            let mut rng = Rng::seed_from_u64(seed);
            let t = Instant::now();
            let prep = preps.get(&p.map).ok_or_else(|| ScenError::NotPrepared(p.map.clone()))?;
            let report = planning::run_prepared(lattice, prep, &req, &mut rng)
                .map_err(|source| ScenError::Run { line: p.line, planner: cfg.planner_name(algo), source })?;
            let time_s = t.elapsed().as_secs_f64();
            let solved = report.is_complete()
                && report.path.as_ref().and_then(|path| path.last()) == Some(&[p.goal.x, p.goal.y]);
            let length_of = |path: &Vec<[f32; 2]>| {
                path.windows(2)
                    .map(|w| {
                        let (a, b) = (
                            (f64::from(w[0][0]), f64::from(w[0][1])),
                            (f64::from(w[1][0]), f64::from(w[1][1])),
                        );
                        match algo {
                            // q-FPS legs are straight segments (SegmentPaths).
                            Algo::Qfps => ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt(),
                            _ => curve_length(closed_loop, a, b),
                        }
                    })
                    .sum::<f64>()
            };
            let path_length = report.path.as_ref().filter(|_| solved).map(length_of);
            let simplified = report.simplified_path.as_ref().filter(|_| solved);
            let simplified_length = simplified.map(length_of);
            let ratio = |l: Option<f64>| l.filter(|_| p.optimal > 0.0).map(|l| l / p.optimal);
            tick();
            Ok(ScenResult {
                problem: p.clone(),
                planner: cfg.planner_name(algo),
                run,
                seed,
                solved,
                status: report.status,
                oracle_calls: report.oracle_calls,
                oracle_evaluations: report.oracle_evaluations,
                nodes: report.nodes.len() + report.goal_nodes.as_ref().map_or(0, Vec::len),
                goal_attempts: report.goal_attempts,
                path_length,
                length_ratio: ratio(path_length),
                simplified_length,
                simplified_ratio: ratio(simplified_length),
                simplify_oracle_calls: report.simplify_oracle_calls.unwrap_or(0),
                path: simplified.or(report.path.as_ref().filter(|_| solved)).cloned().unwrap_or_default(),
                path_segments: report.path.as_ref().filter(|_| solved).map(|p| p.len().saturating_sub(1)),
                simplified_segments: simplified.map(|p| p.len().saturating_sub(1)),
                goal_bias: report.goal_bias,
                range: report.range,
                infeasible_edges: report.infeasible_edges,
                shares: report.rounds.as_ref().map(|k| {
                    k.iter().filter_map(|(name, r)| r.share.map(|s| (name.to_string(), s))).collect()
                }),
                parallel_depth: report.parallel_depth,
                time_s,
                simplify_time_s: report.simplify_seconds,
            })
        })
        .collect()
}
