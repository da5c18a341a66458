//! The paper's section V-B and V-C experiments: q-RRT against classical RRT building an
//! `M = 11` node tree in random `L = 72` lattices over a sweep of concentrations, 50 cases
//! per point, both planners on the same lattice and start.

use crate::io::maps::HostLattice;
use crate::io::plot::{draw_legend, draw_series, PALETTE};
use crate::planning::{self, PlanRequest, QrrtRule};
use crate::stats::{fixed, fixed_or, mean_se, median};
use plotters::prelude::*;
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::planner::Status;
use qrrt_kernel::theory::{L1_A, L1_B, L1_C};
use qrrt_kernel::{Point, Rng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

mod figures;
mod maps;
mod summary;

pub use figures::*;
pub use maps::*;
pub use summary::*;

/// Why an experiment (or one of its figures) failed.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A case's plan.
    #[error(transparent)]
    Planning(#[from] planning::PlanningError),
    /// A map or a draw from it.
    #[error(transparent)]
    Map(#[from] crate::io::maps::MapFileError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
    /// A lattice without free cells.
    #[error("no free cell")]
    NoFreeCell,
    /// A kernel error, with its own message.
    #[error(transparent)]
    Kernel(#[from] qrrt_kernel::Error),
}

crate::from_kernel!(ExperimentError);

/// Experiment settings (defaults: the paper's configuration). Serialised as they are into a
/// run's `run.json` ([`crate::io::shard::Manifest`]), so the manifest holds every setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentConfig {
    /// Lattice side `L`.
    pub size: u32,
    /// Tree size `M`.
    pub nodes: usize,
    /// Database sizes to run q-RRT with (section V-C compares 8 and 9).
    pub qubits: Vec<u32>,
    /// q-RRT iteration rules, each run on the same cases and seeds.
    pub rules: Vec<QrrtRule>,
    /// Concentrations.
    pub concentrations: Vec<f32>,
    /// Cases per concentration.
    pub cases: usize,
    /// Master seed: case `c` at concentration index `i` uses its own seeded runs.
    pub seed: u64,
    /// Also run classical RRT.
    pub rrt: bool,
    /// Nearest-parent metric of both planners: the paper states Euclidean (`L2`, the
    /// default), the authors' code used `L1`.
    #[serde(with = "crate::io::names::metric")]
    pub metric: qrrt_kernel::planner::Metric,
    /// Random-lattice model (SPEC 1): `exact` by default, `authors` for the authors' code.
    #[serde(with = "crate::io::names::generator")]
    pub generator: Generator,
    /// Run only the cases with `job % n == k - 1` (`(k, n)`, 1-based `k`), where `job` counts
    /// the (concentration, case) pairs in order; `(1, 1)` runs them all. Seeds depend on the
    /// master seed and the case alone, so the shards together are the whole run.
    pub shard: (usize, usize),
    /// The adaptive rule's constants (`--drift`, `--optimism`); in `run.json` only when they
    /// are not the defaults, so a default run's manifest is what it was.
    #[serde(default, skip_serializing_if = "is_default_adaptive", with = "crate::io::names::adaptive")]
    pub adaptive: qrrt_kernel::planner::adaptive::AdaptiveConfig,
    /// Parallel workers (`--workers`): q-RRT runs as Pq-RRT and RRT as parallel
    /// RRT with this many; absent (the paper's serial planners) in a default run's manifest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workers: Option<usize>,
}

fn is_default_adaptive(a: &qrrt_kernel::planner::adaptive::AdaptiveConfig) -> bool {
    *a == qrrt_kernel::planner::adaptive::AdaptiveConfig::default()
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        ExperimentConfig {
            size: 72,
            nodes: 11,
            qubits: vec![9],
            rules: vec![QrrtRule::Reference],
            concentrations: vec![0.45, 0.5, 0.55, 0.6, 0.65, 0.7],
            cases: 50,
            seed: 2023,
            rrt: true,
            metric: qrrt_kernel::planner::Metric::L2,
            generator: Generator::Exact,
            shard: (1, 1),
            adaptive: Default::default(),
            workers: None,
        }
    }
}

/// One planner run on one case. Serialised without its wall time, so that `results.json`
/// depends on the inputs and seed alone (the times go to `timings.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseResult {
    /// Concentration.
    pub r: f32,
    /// Case index.
    pub case: usize,
    /// `qrrt` or `rrt`.
    pub algorithm: String,
    /// Database qubits (q-RRT).
    pub qubits: Option<u32>,
    /// Iteration rule (q-RRT; named in the series when several are compared).
    pub rule: Option<String>,
    /// Oracle calls.
    pub oracle_calls: u64,
    /// Databases (q-RRT).
    pub databases: u64,
    /// Failed final checks.
    pub failed_final_checks: u64,
    /// Marked entries over all database entries: the realised reachable share (q-RRT; NaN,
    /// written as null, for RRT).
    #[serde(deserialize_with = "null_is_nan")]
    pub reachable_share: f64,
    /// Nodes admitted (the tree's size less its root).
    pub nodes: u64,
    /// Planning wall time (not serialised).
    #[serde(skip)]
    pub seconds: f64,
    /// Status.
    #[serde(serialize_with = "planning::status_name", deserialize_with = "planning::status_from_name")]
    pub status: Status,
    /// Workers of a parallel run (`--workers`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workers: Option<usize>,
    /// Its parallel depth (the calls on the longest worker's path).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parallel_depth: Option<u64>,
}

/// serde_json writes NaN as null: read null back as NaN.
fn null_is_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The seed of case `case` at concentration index `ri` (SplitMix-style mixing).
pub fn case_seed(master: u64, ri: usize, case: usize) -> u64 {
    let mut z = master ^ ((ri as u64) << 32) ^ (case as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The lattice (SPEC 1 `exact` model) and start of one case.
pub fn make_case(size: u32, r: f32, seed: u64) -> Result<(HostLattice, Point), ExperimentError> {
    make_case_with(size, r, Generator::Exact, seed)
}

/// The lattice and start of one case, from the given random-lattice model.
pub fn make_case_with(
    size: u32,
    r: f32,
    generator: Generator,
    seed: u64,
) -> Result<(HostLattice, Point), ExperimentError> {
    let mut rng = Rng::seed_from_u64(seed);
    let lattice = planning::random_lattice(size, r, generator, &mut rng)?;
    let start = planning::default_start(&lattice, &mut rng)?;
    Ok((lattice, start))
}

/// Run one planner on one case, timing the planning alone.
pub fn run_planner(
    lattice: &HostLattice,
    start: Point,
    r: f32,
    req: &PlanRequest,
    seed: u64,
) -> Result<(planning::PlanReport, f64), ExperimentError> {
    let req = PlanRequest { start: Some(start), concentration: Some(r), seed, ..req.clone() };
    let mut rng = Rng::seed_from_u64(seed);
    let t = Instant::now();
    let report = planning::run(lattice, &req, &mut rng)?;
    Ok((report, t.elapsed().as_secs_f64()))
}

/// The (concentration index, case) pairs of `cfg`'s shard, in order.
pub fn shard_jobs(cfg: &ExperimentConfig) -> Vec<(usize, usize)> {
    let (k, n) = cfg.shard;
    (0..cfg.concentrations.len())
        .flat_map(|ri| (0..cfg.cases).map(move |c| (ri, c)))
        .enumerate()
        .filter(|(job, _)| n > 0 && job % n == k.wrapping_sub(1))
        .map(|(_, jc)| jc)
        .collect()
}

/// All runs of the experiment (of its shard), in parallel over cases; `tick` is called once
/// per case.
pub fn run(cfg: &ExperimentConfig, tick: &(dyn Fn() + Sync)) -> Result<Vec<CaseResult>, ExperimentError> {
    let jobs = shard_jobs(cfg);
    let results: Result<Vec<Vec<CaseResult>>, ExperimentError> = jobs
        .par_iter()
        .map(|&(ri, case)| {
            let r = cfg.concentrations[ri];
            let seed = case_seed(cfg.seed, ri, case);
            let (lattice, start) = make_case_with(cfg.size, r, cfg.generator, seed)?;
            let mut out = Vec::new();
            for (&q, &rule) in cfg.qubits.iter().flat_map(|q| cfg.rules.iter().map(move |r| (q, r))) {
                let req = PlanRequest::qrrt(cfg.nodes, q, rule)
                    .with_tree(|t| t.metric = cfg.metric)
                    .with_qrrt(|x| x.adaptive = cfg.adaptive)
                    .with_workers(cfg.workers);
                let (rep, s) = run_planner(&lattice, start, r, &req, seed.wrapping_add(1 + u64::from(q)))?;
                out.push(CaseResult {
                    r,
                    case,
                    algorithm: if cfg.workers.is_some() { "pqrrt" } else { "qrrt" }.into(),
                    qubits: Some(q),
                    rule: (cfg.rules.len() > 1).then(|| rule.name().to_string()),
                    oracle_calls: rep.oracle_calls,
                    databases: rep.databases,
                    failed_final_checks: rep.failed_final_checks,
                    reachable_share: rep.reachable_share.unwrap_or(f64::NAN),
                    nodes: rep.nodes.len().saturating_sub(1) as u64,
                    seconds: s,
                    status: rep.status,
                    workers: cfg.workers,
                    parallel_depth: rep.parallel_depth,
                });
            }
            if cfg.rrt {
                let req = PlanRequest::rrt(cfg.nodes)
                    .with_tree(|t| t.metric = cfg.metric)
                    .with_workers(cfg.workers);
                let (rep, s) = run_planner(&lattice, start, r, &req, seed.wrapping_add(100))?;
                out.push(CaseResult {
                    r,
                    case,
                    algorithm: if cfg.workers.is_some() { "parallel-rrt" } else { "rrt" }.into(),
                    qubits: None,
                    rule: None,
                    oracle_calls: rep.oracle_calls,
                    databases: 0,
                    failed_final_checks: 0,
                    reachable_share: f64::NAN,
                    nodes: rep.nodes.len().saturating_sub(1) as u64,
                    seconds: s,
                    status: rep.status,
                    workers: cfg.workers,
                    parallel_depth: rep.parallel_depth,
                });
            }
            tick();
            Ok(out)
        })
        .collect();
    Ok(results?.into_iter().flatten().collect())
}
