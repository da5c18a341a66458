//! `qrrt chain`: OMPL's kinematic-chain benchmark (SPEC 8) with qrrt's planners over
//! the kernel's space seam: `d` links in the horn, the benchmark's start and goal, one oracle
//! call per motion check and per standalone state check. Each run's path is checked leg by
//! leg with the plain `f64` reference ([`crate::reference::chain`]).

use crate::jobs::experiment::case_seed;
use crate::jobs::run_table::{self, Columns, RunRow, RunSample};
use crate::planning::registry::{self, Surface};
use crate::planning::spaces::{plan_on, SpacePlan, SpacePlanError};
use crate::planning::Algo;
use crate::reference::chain as reference;
use qrrt_kernel::planner::qround::Search;
use qrrt_kernel::planner::{Budget, PlanError, PlanStats, Status};
use qrrt_kernel::space::chain::{ChainError, ChainState, KinematicChain};
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use qrrt_kernel::space::planners::qfps::SpaceQfpsConfig;
use qrrt_kernel::space::planners::{self as sp, SpaceConfig};
use qrrt_kernel::space::{ChainPose, ChainSpace};
use qrrt_kernel::Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Whether `qrrt chain` runs `algo`: the registry's goal planners over a space.
pub fn runs(algo: Algo) -> bool {
    registry::goal_planners(Surface::Space).any(|p| p.algo == algo)
}

/// q-FPS's waypoint deviation on the chain, radians per joint: OMPL's range share (0.2) of
/// one joint's `2 pi`.
pub const CHAIN_QFPS_DEVIATION: f32 = 0.2 * 2.0 * std::f32::consts::PI;

/// Why a chain benchmark cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ChainRunError {
    /// The chain could not be built.
    #[error("--links: {0}")]
    Chain(#[from] ChainError),
    /// A planner the chain does not run.
    #[error("--algo {0}: the chain runs {names}", names = registry::goal_names(Surface::Space))]
    Algo(&'static str),
    /// A planner refused its inputs or failed.
    #[error("{planner}: {error}")]
    Plan {
        /// The planner.
        planner: &'static str,
        /// What it said.
        error: PlanError,
    },
}

/// One benchmark's settings.
#[derive(Debug, Clone)]
pub struct ChainConfig {
    /// Links `d`.
    pub links: usize,
    /// Planners, in order.
    pub algos: Vec<Algo>,
    /// Runs per planner.
    pub runs: usize,
    /// Master seed.
    pub seed: u64,
    /// Oracle-call budget of each run.
    pub max_oracle_calls: u64,
    /// Most nodes per tree.
    pub max_nodes: usize,
    /// Database qubits of the quantum planners.
    pub qubits: u32,
    /// Wall-clock limit of each run, in seconds.
    pub time_limit: Option<f64>,
    /// Goal bias of rrt and qrrt-goal [default: OMPL's 0.05].
    pub goal_bias: Option<f32>,
    /// Range [default: 0.2 x the space's extent, OMPL's].
    pub range: Option<f32>,
    /// The chain in `RealVectorStateSpace`'s terms ([`ChainSpace::linear`]) instead of the
    /// demo's `KinematicChainSpace`.
    pub linear: bool,
    /// q-RRT-Connect's greedy connection ([`QconnectRounds::greedy`]).
    pub greedy: bool,
}

impl ChainConfig {
    /// `chain` or `linear`.
    pub fn space_name(&self) -> &'static str {
        if self.linear {
            "linear"
        } else {
            "chain"
        }
    }
}

/// One run's result: the columns of `qrrt scen`'s results (so the same tools read both),
/// with the chain in the problem's place (`map` = `horn-d`, `bucket` = `d`, start and goal
/// the chain tips' positions), and the chain's own counters.
#[derive(Debug, Clone, Serialize)]
pub struct ChainResult {
    /// Links `d`.
    pub links: usize,
    /// `horn-d` (`horn-d-linear` in the linear space).
    pub map: String,
    /// Planner name.
    pub planner: String,
    /// Run (0-based).
    pub run: usize,
    /// The run's seed.
    pub seed: u64,
    /// Whether the path reaches the exact goal.
    pub solved: bool,
    /// How the plan ended (SPEC 5 spelling).
    #[serde(serialize_with = "crate::planning::status_name")]
    pub status: Status,
    /// Oracle calls: motion checks and standalone state checks (SPEC 8), and Grover iterates.
    pub oracle_calls: u64,
    /// The simulator's classical evaluations for phase masks.
    pub oracle_evaluations: u64,
    /// Motion checks the chain answered (the simulator's work included).
    pub motion_checks: u64,
    /// Standalone state checks the chain answered.
    pub state_checks: u64,
    /// Nodes over both trees.
    pub nodes: usize,
    /// The path's length in OMPL's chain distance (solved runs).
    pub path_length: Option<f64>,
    /// Legs of the path (solved runs).
    pub path_segments: Option<usize>,
    /// Legs the `f64` reference rejects (0 for a correct planner).
    pub infeasible_edges: u64,
    /// Goal bias in use (rrt, qrrt-goal).
    pub goal_bias: Option<f32>,
    /// Range in use.
    pub range: f32,
    /// The path's states, start to goal (the first `d` angles each).
    pub path: Vec<Vec<f32>>,
    /// Wall time of the run in seconds (not in results.json: it differs between runs).
    #[serde(skip)]
    pub time_s: f64,
}

fn seed_of(cfg: &ChainConfig, algo: Algo, run: usize) -> u64 {
    let name = algo
        .name()
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3));
    case_seed(cfg.seed ^ name, cfg.links, run)
}

/// The joint angles of a path of poses.
fn angles(path: Vec<ChainPose>) -> Vec<ChainState> {
    path.into_iter().map(|p| p.angles).collect()
}

/// Run `algo` once.
pub fn run_one(cfg: &ChainConfig, algo: Algo, run: usize) -> Result<ChainResult, ChainRunError> {
    let chain = KinematicChain::horn(cfg.links)?;
    let mut space =
        if cfg.linear { ChainSpace::linear(chain.clone()) } else { ChainSpace::new(chain.clone()) };
    let (start, goal) = (space.start(), space.goal());
    let defaults = SpaceConfig::ompl(&space, Some(goal));
    let goal_bias = cfg.goal_bias.unwrap_or(defaults.goal_bias);
    let range = cfg.range.unwrap_or(defaults.range);
    let budget = Budget { oracle_calls: cfg.max_oracle_calls, samples: u64::MAX, databases: u64::MAX };
    let c = SpaceConfig { goal_bias, range, search: Search::default(), budget, ..defaults };
    let seed = seed_of(cfg, algo, run);
    let mut rng = Rng::seed_from_u64(seed);
    let t = Instant::now();
    let limit = cfg.time_limit;
    let keep_going = |_: &PlanStats| limit.is_none_or(|l| t.elapsed().as_secs_f64() < l);
    let plan = SpacePlan {
        algo,
        config: c,
        rounds: QconnectRounds { greedy: cfg.greedy, ..QconnectRounds::default() },
        qfps: SpaceQfpsConfig { deviation: CHAIN_QFPS_DEVIATION, ..SpaceQfpsConfig::default() },
        qubits: cfg.qubits,
        max_nodes: cfg.max_nodes,
    };
    let out = plan_on(&mut space, &plan, start, &mut rng, keep_going).map_err(|e| match e {
        SpacePlanError::Plan(error) => ChainRunError::Plan { planner: algo.name(), error },
        _ => ChainRunError::Algo(algo.name()),
    })?;
    let (stats, path, nodes) = (out.stats, angles(out.path), out.nodes);
    let time_s = t.elapsed().as_secs_f64();
    let d = cfg.links;
    let env = reference::horn(d);
    let f64s = |s: &ChainState| s.iter().take(d).map(|&v| f64::from(v)).collect::<Vec<f64>>();
    let solved = !path.is_empty() && stats.status == Status::Complete;
    let motion_ok = |a: &[f64], b: &[f64]| {
        if cfg.linear {
            reference::check_motion_linear(a, b, &env)
        } else {
            reference::check_motion(a, b, &env)
        }
    };
    let dist = |a: &[f64], b: &[f64]| {
        if cfg.linear {
            a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
        } else {
            reference::distance(a, b)
        }
    };
    let infeasible = path.windows(2).filter(|w| !motion_ok(&f64s(&w[0]), &f64s(&w[1]))).count();
    let length: f64 = path.windows(2).map(|w| dist(&f64s(&w[0]), &f64s(&w[1]))).sum();
    Ok(ChainResult {
        links: d,
        map: if cfg.linear { format!("horn-{d}-linear") } else { format!("horn-{d}") },
        planner: algo.name().to_string(),
        run,
        seed,
        solved,
        status: stats.status,
        oracle_calls: stats.oracle_calls,
        oracle_evaluations: stats.oracle_evaluations,
        motion_checks: space.motion_checks(),
        state_checks: space.state_checks(),
        nodes,
        path_length: solved.then_some(length),
        path_segments: solved.then(|| path.len().saturating_sub(1)),
        infeasible_edges: infeasible as u64,
        goal_bias: matches!(algo, Algo::Rrt | Algo::QrrtGoal | Algo::RrtStar | Algo::QrrtStar)
            .then_some(goal_bias),
        range,
        path: path.iter().map(|s| s.iter().take(d).copied().collect()).collect(),
        time_s,
    })
}

/// Every planner's runs, in (planner, run) order whatever the thread count (rayon's current
/// pool); `tick` is called once per finished run.
pub fn run_all(cfg: &ChainConfig, tick: &(dyn Fn() + Sync)) -> Result<Vec<ChainResult>, ChainRunError> {
    if let Some(bad) = cfg.algos.iter().find(|a| !runs(**a)) {
        return Err(ChainRunError::Algo(bad.name()));
    }
    KinematicChain::horn(cfg.links)?;
    let jobs: Vec<(Algo, usize)> =
        cfg.algos.iter().flat_map(|&a| (0..cfg.runs).map(move |r| (a, r))).collect();
    jobs.par_iter()
        .map(|&(a, r)| {
            let out = run_one(cfg, a, r);
            tick();
            out
        })
        .collect()
}

/// The summary rows, in planner order (the path measure: its length).
pub fn summarize(cfg: &ChainConfig, results: &[ChainResult]) -> Vec<RunRow> {
    cfg.algos
        .iter()
        .map(|a| {
            let runs: Vec<RunSample> = results
                .iter()
                .filter(|r| r.planner == a.name())
                .map(|r| RunSample {
                    calls: r.oracle_calls,
                    solved: r.solved,
                    time_s: r.time_s,
                    length: r.path_length,
                })
                .collect();
            run_table::row(a.name(), &runs)
        })
        .collect()
}

/// The summary as a text table.
pub fn table(links: usize, rows: &[RunRow]) -> String {
    let columns = Columns { time_digits: 3, length_header: "length", length_width: 8 };
    run_table::table(&format!("kinematic chain, d = {links}"), columns, rows)
}

/// `qrrt scen`'s CSV columns, the chain in the problem's place.
pub fn csv(chain: &KinematicChain, results: &[ChainResult]) -> String {
    let mut out = String::from(
        "index,line,bucket,map,start_x,start_y,goal_x,goal_y,optimal,planner,seed,solved,status,oracle_calls,\
         oracle_evaluations,nodes,goal_attempts,path_length,length_ratio,infeasible_edges,simplified_length,\
         simplified_ratio,simplify_oracle_calls,run\n",
    );
    let d = chain.links();
    let tip = |s: &ChainState| chain.joints(s).get(d).copied().unwrap_or((0.0, 0.0));
    let ((sx, sy), (gx, gy)) = (tip(&chain.start()), tip(&chain.goal()));
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for r in results {
        out += &format!(
            "0,0,{d},{},{sx},{sy},{gx},{gy},,{},{},{},{},{},{},{},0,{},,{},,,0,{}\n",
            r.map,
            r.planner,
            r.seed,
            r.solved,
            r.status.as_str(),
            r.oracle_calls,
            r.oracle_evaluations,
            r.nodes,
            opt(r.path_length),
            r.infeasible_edges,
            r.run
        );
    }
    out
}

/// A motion `(a, b, valid)`: the first `d` angles of each state and the kernel's answer.
pub type Motion = (Vec<f32>, Vec<f32>, bool);

/// `n` random motions and the kernel's answers, for the Python checker's agreement test
/// (bench/chain): half from the benchmark's start perturbed by up to 0.4 per angle to a
/// copy perturbed again, half from a valid uniform state toward another, steered to a
/// uniform share of the default range. Each row is `(a, b, valid)`, the first `d` angles of each state.
pub fn random_motions(links: usize, linear: bool, n: usize, seed: u64) -> Result<Vec<Motion>, ChainError> {
    let chain = KinematicChain::horn(links)?;
    let space = if linear { ChainSpace::linear(chain.clone()) } else { ChainSpace::new(chain.clone()) };
    let range = sp::OMPL_RANGE_SHARE * qrrt_kernel::space::Space::max_extent(&space);
    let mut rng = Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b) = if i % 2 == 0 {
            let mut a = chain.start();
            a.iter_mut().take(links).for_each(|v| *v += (rng.unit_f32() - 0.5) * 0.8);
            let mut b = a;
            b.iter_mut().take(links).for_each(|v| *v += (rng.unit_f32() - 0.5) * 0.8);
            (a, b)
        } else {
            // A valid uniform state (OMPL's motion check assumes its first state valid; at
            // most 10,000 draws, else the start), toward another, a uniform share of the
            // range: a motion of exactly the range puts distance / segment on an integer,
            // where f32 and f64 can round the segment count apart (20 against 21 at d = 5).
            let mut a = space.start();
            for _ in 0..10_000 {
                let s = qrrt_kernel::space::Space::sample(&space, &mut rng);
                if chain.is_valid(&s.angles) {
                    a = s;
                    break;
                }
            }
            let to = qrrt_kernel::space::Space::sample(&space, &mut rng);
            let share = rng.unit_f32();
            (a.angles, qrrt_kernel::space::Space::steer(&space, &a, &to, range * share).angles)
        };
        let ok = if linear { chain.check_motion_linear(&a, &b) } else { chain.check_motion(&a, &b) };
        out.push((a.iter().take(links).copied().collect(), b.iter().take(links).copied().collect(), ok));
    }
    Ok(out)
}
