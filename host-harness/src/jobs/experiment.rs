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
                    .with_qrrt(|x| x.adaptive = cfg.adaptive);
                let (rep, s) = run_planner(&lattice, start, r, &req, seed.wrapping_add(1 + u64::from(q)))?;
                out.push(CaseResult {
                    r,
                    case,
                    algorithm: "qrrt".into(),
                    qubits: Some(q),
                    rule: (cfg.rules.len() > 1).then(|| rule.name().to_string()),
                    oracle_calls: rep.oracle_calls,
                    databases: rep.databases,
                    failed_final_checks: rep.failed_final_checks,
                    reachable_share: rep.reachable_share.unwrap_or(f64::NAN),
                    nodes: rep.nodes.len().saturating_sub(1) as u64,
                    seconds: s,
                    status: rep.status,
                });
            }
            if cfg.rrt {
                let req = PlanRequest::rrt(cfg.nodes).with_tree(|t| t.metric = cfg.metric);
                let (rep, s) = run_planner(&lattice, start, r, &req, seed.wrapping_add(100))?;
                out.push(CaseResult {
                    r,
                    case,
                    algorithm: "rrt".into(),
                    qubits: None,
                    rule: None,
                    oracle_calls: rep.oracle_calls,
                    databases: 0,
                    failed_final_checks: 0,
                    reachable_share: f64::NAN,
                    nodes: rep.nodes.len().saturating_sub(1) as u64,
                    seconds: s,
                    status: rep.status,
                });
            }
            tick();
            Ok(out)
        })
        .collect();
    Ok(results?.into_iter().flatten().collect())
}

/// One row of the summary table.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    /// Concentration.
    pub r: f32,
    /// `qrrt n=9` or `rrt`.
    pub series: String,
    /// Runs.
    pub runs: usize,
    /// Runs that completed the tree.
    pub complete: usize,
    /// Mean oracle calls.
    pub mean_oracle_calls: f64,
    /// Standard error of the mean oracle calls (sample standard deviation over sqrt(runs)).
    pub se_oracle_calls: f64,
    /// Final checks that failed, over databases built (q-RRT).
    pub failed_check_share: f64,
    /// Mean realised reachable share of the databases (q-RRT; NaN for RRT).
    pub reachable_share: f64,
    /// Its standard error.
    pub se_reachable_share: f64,
    /// Mean oracle calls per admitted node.
    pub calls_per_node: f64,
    /// Its standard error.
    pub se_calls_per_node: f64,
    /// Median oracle calls.
    pub median_oracle_calls: f64,
    /// Mean planning time (ms).
    pub mean_ms: f64,
    /// Standard error of the mean planning time (ms).
    pub se_ms: f64,
    /// Median planning time (ms).
    pub median_ms: f64,
}

/// A series label: `qrrt n=9`, `qrrt n=9 adaptive` when rules are compared, `rrt`.
pub fn series_label(qubits: Option<u32>, rule: Option<&str>) -> String {
    match (qubits, rule) {
        (Some(q), Some(rule)) => format!("qrrt n={q} {rule}"),
        (Some(q), None) => format!("qrrt n={q}"),
        (None, _) => "rrt".to_string(),
    }
}

/// Series label of a result ([`series_label`]).
pub fn series(c: &CaseResult) -> String {
    series_label(c.qubits, c.rule.as_deref())
}

/// Per (concentration, series) means and medians, plus an `all` row per series over the
/// whole sweep (the paper's headline averages).
pub fn summarize(results: &[CaseResult], concentrations: &[f32]) -> Vec<SummaryRow> {
    let mut names: Vec<String> = results.iter().map(series).collect();
    names.sort();
    names.dedup();
    let mut rows = Vec::new();
    let mut row = |r: f32, name: &str, sel: Vec<&CaseResult>| {
        let calls: Vec<f64> = sel.iter().map(|c| c.oracle_calls as f64).collect();
        let ms: Vec<f64> = sel.iter().map(|c| c.seconds * 1e3).collect();
        let (_, se) = mean_se(&calls);
        let databases: u64 = sel.iter().map(|c| c.databases).sum();
        let failed: u64 = sel.iter().map(|c| c.failed_final_checks).sum();
        let shares: Vec<f64> = sel.iter().map(|c| c.reachable_share).filter(|v| v.is_finite()).collect();
        let per_node: Vec<f64> = sel.iter().map(|c| c.oracle_calls as f64 / c.nodes.max(1) as f64).collect();
        let (share, per_node) = (mean_se(&shares), mean_se(&per_node));
        rows.push(SummaryRow {
            r,
            series: name.to_string(),
            reachable_share: share.0,
            se_reachable_share: share.1,
            calls_per_node: per_node.0,
            se_calls_per_node: per_node.1,
            runs: sel.len(),
            complete: sel.iter().filter(|c| c.status == Status::Complete).count(),
            se_oracle_calls: se,
            failed_check_share: if databases == 0 { 0.0 } else { failed as f64 / databases as f64 },
            mean_oracle_calls: calls.iter().sum::<f64>() / calls.len().max(1) as f64,
            median_oracle_calls: median(calls),
            mean_ms: ms.iter().sum::<f64>() / ms.len().max(1) as f64,
            se_ms: mean_se(&ms).1,
            median_ms: median(ms),
        });
    };
    for &r in concentrations {
        for name in &names {
            row(r, name, results.iter().filter(|c| c.r == r && &series(c) == name).collect());
        }
    }
    for name in &names {
        row(f32::NAN, name, results.iter().filter(|c| &series(c) == name).collect());
    }
    rows
}

/// The summary as CSV: one row per (concentration, series), `all` for the sweep. It holds no
/// wall times (those are in [`timing_csv`]), so it depends on the inputs and seed alone.
pub fn csv(rows: &[SummaryRow]) -> String {
    let mut csv = String::from(
        "r,series,runs,complete,mean_oracle_calls,se_oracle_calls,ci95_low,ci95_high,median_oracle_calls,failed_check_share,reachable_share,se_reachable_share,calls_per_node,se_calls_per_node\n",
    );
    for r in rows {
        let ci = 1.96 * r.se_oracle_calls;
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r_label(r.r),
            r.series,
            r.runs,
            r.complete,
            fixed(r.mean_oracle_calls, 3),
            fixed(r.se_oracle_calls, 3),
            fixed(r.mean_oracle_calls - ci, 3),
            fixed(r.mean_oracle_calls + ci, 3),
            fixed(r.median_oracle_calls, 3),
            fixed(r.failed_check_share, 4),
            fixed(r.reachable_share, 5),
            fixed(r.se_reachable_share, 5),
            fixed(r.calls_per_node, 3),
            fixed(r.se_calls_per_node, 3),
        ));
    }
    csv
}

fn r_label(r: f32) -> String {
    if r.is_nan() {
        "all".to_string()
    } else {
        r.to_string()
    }
}

/// The planning times of the summary as CSV (`timing.csv`): mean with SE and 95 % CI, and
/// median, in milliseconds.
pub fn timing_csv(rows: &[SummaryRow]) -> String {
    let mut csv = String::from("r,series,runs,mean_ms,se_ms,ci95_low_ms,ci95_high_ms,median_ms\n");
    for r in rows {
        let ci = 1.96 * r.se_ms;
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            r_label(r.r),
            r.series,
            r.runs,
            fixed(r.mean_ms, 4),
            fixed(r.se_ms, 4),
            fixed(r.mean_ms - ci, 4),
            fixed(r.mean_ms + ci, 4),
            fixed(r.median_ms, 4)
        ));
    }
    csv
}

/// The summary as an aligned text table: mean oracle calls with SE and 95 % CI
/// (mean +- 1.96 SE).
pub fn table(rows: &[SummaryRow]) -> String {
    let width = rows.iter().map(|r| r.series.len()).max().unwrap_or(6).max(11);
    let mut s = format!(
        "    r  {:<width$} runs  done  mean calls +- SE      95 % CI         median calls  failed checks   mean ms  median ms\n",
        "series"
    );
    for r in rows {
        let rl = if r.r.is_nan() { " all".to_string() } else { format!("{:.2}", r.r) };
        let (se, ci) = if r.se_oracle_calls.is_nan() {
            ("    -".to_string(), format!("{:>19}", "-"))
        } else {
            let (m, e) = (r.mean_oracle_calls, 1.96 * r.se_oracle_calls);
            (format!("{:5.1}", r.se_oracle_calls), format!("[{:>8.1}, {:>8.1}]", m - e, m + e))
        };
        s.push_str(&format!(
            "{rl:>5}  {:<width$} {:5} {:5} {:>10} +- {se}  {ci} {:>12} {:>14} {:>9} {:>10}\n",
            r.series,
            r.runs,
            r.complete,
            fixed_or(r.mean_oracle_calls, 1, "-"),
            fixed_or(r.median_oracle_calls, 1, "-"),
            fixed_or(r.failed_check_share, 3, "-"),
            fixed_or(r.mean_ms, 3, "-"),
            fixed_or(r.median_ms, 3, "-")
        ));
    }
    s
}

fn decade_below(v: f64) -> f64 {
    10f64.powf(v.log10().floor())
}

fn decade_above(v: f64) -> f64 {
    10f64.powf(v.log10().ceil())
}

/// Oracle calls of a row: mean and SE.
pub fn calls_of(r: &SummaryRow) -> (f64, f64) {
    (r.mean_oracle_calls, r.se_oracle_calls)
}

/// Planning time of a row (ms): mean and SE.
pub fn ms_of(r: &SummaryRow) -> (f64, f64) {
    (r.mean_ms, r.se_ms)
}

/// Draw one figure (mean per concentration, one line per series, error bars of the 95 % CI,
/// mean +- 1.96 SE) to an SVG file. `value` gives a row's mean and SE.
pub fn plot(
    rows: &[SummaryRow],
    path: &std::path::Path,
    title: &str,
    y_desc: &str,
    value: fn(&SummaryRow) -> (f64, f64),
) -> Result<(), ExperimentError> {
    let pts: Vec<&SummaryRow> = rows.iter().filter(|r| !r.r.is_nan()).collect();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for r in &pts {
        let v = value(r).0;
        if v > 0.0 {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        lo = 0.1;
        hi = 1.0;
    }
    let (rmin, rmax) =
        pts.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), r| (a.min(r.r), b.max(r.r)));
    crate::io::plot::write_svg(path, (720, 440), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(format!("{title} (bars: 95 % CI)"), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(
                (rmin as f64 - 0.02)..(rmax as f64 + 0.02),
                (decade_below(lo)..decade_above(hi)).log_scale(),
            )
            .map_err(e)?;
        chart.configure_mesh().x_desc("concentration r").y_desc(y_desc).draw().map_err(e)?;
        let mut names: Vec<&str> = pts.iter().map(|r| r.series.as_str()).collect();
        names.sort();
        names.dedup();
        let palette = PALETTE;
        for (i, name) in names.iter().enumerate() {
            let color = palette[i % palette.len()];
            let line: Vec<(f64, f64)> = pts
                .iter()
                .filter(|r| r.series == *name)
                .map(|r| (r.r as f64, value(r).0.max(decade_below(lo))))
                .collect();
            draw_series(&mut chart, &line, name, color, 4)?;
            let bars: Vec<(f64, f64, f64, f64)> = pts
                .iter()
                .filter(|r| r.series == *name && value(r).1.is_finite())
                .map(|r| {
                    let (m, se) = value(r);
                    let h = 1.96 * se;
                    (r.r as f64, (m - h).max(decade_below(lo)), m, m + h)
                })
                .collect();
            chart
                .draw_series(
                    bars.iter()
                        .map(|&(x, a, m, b)| ErrorBar::new_vertical(x, a, m, b, color.stroke_width(1), 6)),
                )
                .map_err(e)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })?;
    Ok(())
}

/// Section V-A (Fig. pstarest): the share of reachable entries in one fresh `2^n` database
/// after growing an `M`-node tree, over many random lattices, against `p*` and `p2*`.
pub fn pstar_shares(
    size: u32,
    r: f32,
    nodes: usize,
    qubits: u32,
    cases: usize,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<f64>, ExperimentError> {
    use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
    use qrrt_kernel::planner::{candidate, Metric, Sampling, Tree, TreeStore};
    (0..cases)
        .into_par_iter()
        .map(|case| {
            let s = case_seed(seed, 0, case);
            let (lattice, start) = make_case(size, r, s)?;
            // Grow the tree with q-RRT (reference rule), then rebuild it for sampling.
            let req = PlanRequest::qrrt(nodes, 9, QrrtRule::Reference);
            let (report, _) = run_planner(&lattice, start, r, &req, s.wrapping_add(1))?;
            let mut tree: Tree<64> = Tree::new(start);
            for (n, &p) in report.nodes.iter().zip(&report.parents).skip(1) {
                tree.push(Point::new(n[0], n[1]), p)?;
            }
            let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
            let mut rng = Rng::seed_from_u64(s.wrapping_add(2));
            let n = 1usize << qubits;
            let mut good = 0usize;
            for _ in 0..n {
                let (t, parent) = candidate(
                    &tree,
                    Metric::L2,
                    Sampling::Uniform,
                    lattice.width(),
                    lattice.height(),
                    &mut rng,
                )?;
                let from = tree.nodes()[parent as usize];
                good += usize::from(oracle.reachable(from, t, &mut rng)?);
            }
            tick();
            Ok(good as f64 / n as f64)
        })
        .collect()
}

/// Section V-D (Fig. L1Connectivity): for each concentration, the share of targets at L1
/// distance `D` from a random free point that the LTI oracle reaches, and the share that
/// lies in the same component (the paper's "connectivity"). The point is uniform in the
/// largest component, or with `any_free` uniform over all free cells (the paper's
/// "free-random point"). Rows are `(r, D, reachable, connected)`.
#[allow(clippy::too_many_arguments)]
pub fn l1_connectivity(
    size: u32,
    concentrations: &[f32],
    distances: &[f32],
    lattices: usize,
    pairs: usize,
    any_free: bool,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<(f32, f32, f64, f64)>, ExperimentError> {
    use qrrt_kernel::grid::components::{label_components, max_components};
    use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
    let jobs: Vec<(usize, usize)> =
        (0..concentrations.len()).flat_map(|ri| (0..distances.len()).map(move |di| (ri, di))).collect();
    jobs.par_iter()
        .map(|&(ri, di)| {
            let (r, d) = (concentrations[ri], distances[di]);
            let (mut reach, mut conn, mut total) = (0usize, 0usize, 0usize);
            for l in 0..lattices {
                let s = case_seed(seed, ri, l);
                let (lattice, _) = make_case(size, r, s)?;
                let mut labels = vec![0u32; lattice.cells()];
                let mut sizes = vec![0u32; max_components(lattice.cells())];
                let comps = label_components(&lattice, &mut labels, &mut sizes)?;
                let (largest, _) = comps.largest().ok_or(ExperimentError::NoFreeCell)?;
                let free = any_free
                    .then(|| crate::io::maps::FreeCells::of(&comps, lattice.width(), lattice.height()));
                let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
                let mut rng = Rng::seed_from_u64(s ^ (di as u64) << 40);
                let (w, h) = (lattice.width() as f32, lattice.height() as f32);
                for _ in 0..pairs {
                    let (Point { x: px, y: py }, id) = match &free {
                        Some(free) => {
                            let (p, cell) = free.random_point(&mut rng)?;
                            (p, comps.label(cell.0, cell.1).unwrap_or(largest))
                        }
                        None => (comps.random_point(largest, &mut rng)?, largest),
                    };
                    // Uniform on the L1 sphere: a uniform point of the diamond's perimeter.
                    let u = rng.unit_f32() * 4.0;
                    let (side, f) = (u as u32, u.fract());
                    let (dx, dy) = match side {
                        0 => (d * (1.0 - f), d * f),
                        1 => (-d * f, d * (1.0 - f)),
                        2 => (-d * (1.0 - f), -d * f),
                        _ => (d * f, -d * (1.0 - f)),
                    };
                    let (tx, ty) = (px + dx, py + dy);
                    total += 1;
                    if tx < 0.0 || ty < 0.0 || tx >= w || ty >= h {
                        continue;
                    }
                    let t = Point::new(tx, ty);
                    reach += usize::from(oracle.query(Point::new(px, py), t)?);
                    conn += usize::from(comps.label(tx as u32, ty as u32) == Some(id));
                }
            }
            tick();
            Ok((r, d, reach as f64 / total as f64, conn as f64 / total as f64))
        })
        .collect()
}

/// Histogram of shares with `p*` and `p2*` marked (Fig. pstarest).
pub fn plot_pstar(
    shares: &[f64],
    p_star: f64,
    p2_star: f64,
    path: &std::path::Path,
    title: &str,
) -> Result<(), ExperimentError> {
    let bins = 20usize;
    let hi = shares.iter().copied().fold(p2_star.max(p_star), f64::max) * 1.1;
    let width = hi / bins as f64;
    let mut counts = vec![0u32; bins];
    for &s in shares {
        let b = ((s / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1) as f64 * 1.15;
    crate::io::plot::write_svg(path, (720, 440), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..hi, 0.0..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("share of reachable database entries")
            .y_desc("cases")
            .draw()
            .map_err(e)?;
        let blue = RGBColor(30, 136, 229);
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                Rectangle::new(
                    [(i as f64 * width, 0.0), ((i + 1) as f64 * width, c as f64)],
                    blue.mix(0.6).filled(),
                )
            }))
            .map_err(e)?;
        for (x, name, color) in
            [(p_star, "p*", RGBColor(216, 27, 96)), (p2_star, "p2*", RGBColor(0, 137, 123))]
        {
            chart
                .draw_series(LineSeries::new(vec![(x, 0.0), (x, top)], color.stroke_width(2)))
                .map_err(e)?
                .label(format!("{name} = {x:.3}"))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(e)?;
        Ok(())
    })?;
    Ok(())
}

/// Measured L1 connectivity and reachability against Eq. (L1) (Fig. L1Connectivity).
pub fn plot_l1(rows: &[(f32, f32, f64, f64)], path: &std::path::Path) -> Result<(), ExperimentError> {
    crate::io::plot::write_svg(path, (760, 480), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let dmax = rows.iter().map(|r| r.1 as f64).fold(1.0, f64::max);
        let mut chart = ChartBuilder::on(root)
        .caption(
            "L1 distance vs connectivity (dashed: Eq. L1; circles: same component; squares: LTI reachable)",
            ("sans-serif", 14),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..dmax + 0.5, (1e-3f64..1.0).log_scale())
        .map_err(e)?;
        chart.configure_mesh().x_desc("L1 distance D").y_desc("share").draw().map_err(e)?;
        let mut rs: Vec<f32> = rows.iter().map(|r| r.0).collect();
        rs.sort_by(f32::total_cmp);
        rs.dedup();
        let palette = PALETTE;
        for (i, &r) in rs.iter().enumerate() {
            let c = palette[i % palette.len()];
            let pts: Vec<&(f32, f32, f64, f64)> = rows.iter().filter(|x| x.0 == r).collect();
            // 400 steps over [0, dmax], whatever dmax is (issue 27: a step of 1/4 allocated
            // 4 dmax points, and overflowed for huge D).
            let model: Vec<(f64, f64)> = (0..=400u32)
                .map(|k| f64::from(k) * dmax / 400.0)
                .map(|d| {
                    let (a, b, c) = (f64::from(L1_A), f64::from(L1_B), f64::from(L1_C));
                    (d, (a * ((b * f64::from(r) + c) * d).exp()).clamp(1e-3, 1.0))
                })
                .collect();
            chart
                .draw_series(DashedLineSeries::new(model, 6, 4, c.stroke_width(1)))
                .map_err(e)?
                .label(format!("r = {r}"))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], c.stroke_width(2)));
            chart
                .draw_series(pts.iter().map(|p| Circle::new((p.1 as f64, p.3.max(1e-3)), 4, c.filled())))
                .map_err(e)?;
            chart
                .draw_series(pts.iter().map(|p| {
                    let (x, y) = (p.1 as f64, p.2.max(1e-3));
                    Rectangle::new([(x - 0.08, y * 0.93), (x + 0.08, y / 0.93)], c.stroke_width(1))
                }))
                .map_err(e)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(e)?;
        Ok(())
    })?;
    Ok(())
}

/// One planner run on a real map (`qrrt experiment --maps`).
#[derive(Debug, Clone, Serialize)]
pub struct MapCaseResult {
    /// Map file name.
    pub map: String,
    /// Case index.
    pub case: usize,
    /// `qrrt n=9 <rule>` or `rrt`.
    pub series: String,
    /// Oracle calls.
    pub oracle_calls: u64,
    /// Databases (q-RRT).
    pub databases: u64,
    /// Failed final checks.
    pub failed_final_checks: u64,
    /// Marked entries over all database entries (the realised reachable share; q-RRT).
    pub reachable_share: f64,
    /// Status.
    #[serde(serialize_with = "planning::status_name")]
    pub status: Status,
}

/// The maps experiment: on each map, `cases` random starts (cell centres of the largest
/// component), each grown to `nodes` nodes by every q-RRT rule and by RRT, on the same seeds.
/// The `p*` rules get the map's blocked share as `r` and `sqrt(W H)` as `L`, as `qrrt plan`
/// gives them; the other rules read nothing of the map.
pub fn run_maps(
    maps: &[(String, HostLattice)],
    cfg: &ExperimentConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<MapCaseResult>, ExperimentError> {
    let jobs: Vec<(usize, usize)> =
        (0..maps.len()).flat_map(|mi| (0..cfg.cases).map(move |c| (mi, c))).collect();
    let results: Result<Vec<Vec<MapCaseResult>>, ExperimentError> = jobs
        .par_iter()
        .map(|&(mi, case)| {
            let (name, lattice) = &maps[mi];
            let seed = case_seed(cfg.seed, mi, case);
            let start = planning::default_start(lattice, &mut Rng::seed_from_u64(seed))?;
            let r = lattice.blocked_count() as f32 / lattice.cells() as f32;
            let mut reqs: Vec<(String, PlanRequest)> = Vec::new();
            for &q in &cfg.qubits {
                for &rule in &cfg.rules {
                    reqs.push((
                        series_label(Some(q), Some(rule.name())),
                        PlanRequest::qrrt(cfg.nodes, q, rule).with_tree(|t| t.metric = cfg.metric),
                    ));
                }
            }
            if cfg.rrt {
                reqs.push((
                    series_label(None, None),
                    PlanRequest::rrt(cfg.nodes).with_tree(|t| t.metric = cfg.metric),
                ));
            }
            let mut out = Vec::new();
            for (series, req) in reqs {
                let (rep, _) = run_planner(lattice, start, r, &req, seed.wrapping_add(1))?;
                out.push(MapCaseResult {
                    map: name.clone(),
                    case,
                    series,
                    oracle_calls: rep.oracle_calls,
                    databases: rep.databases,
                    failed_final_checks: rep.failed_final_checks,
                    reachable_share: rep.reachable_share.unwrap_or(f64::NAN),
                    status: rep.status,
                });
            }
            tick();
            Ok(out)
        })
        .collect();
    Ok(results?.into_iter().flatten().collect())
}

/// The maps experiment as a table: per map and series, mean oracle calls with SE and 95 % CI,
/// the share of failed final checks, the realised reachable share, and completed runs.
pub fn maps_table(results: &[MapCaseResult]) -> String {
    let mut keys: Vec<(String, String)> = results.iter().map(|c| (c.map.clone(), c.series.clone())).collect();
    keys.sort();
    keys.dedup();
    let width = keys.iter().map(|k| k.1.len()).max().unwrap_or(6);
    let mut s = format!(
        "{:<20} {:<width$} {:>5} {:>5} {:>18} {:>21} {:>14} {:>16}\n",
        "map", "series", "runs", "done", "mean calls +- SE", "95 % CI", "failed checks", "reachable share"
    );
    for (map, series) in keys {
        let sel: Vec<&MapCaseResult> =
            results.iter().filter(|c| c.map == map && c.series == series).collect();
        let calls: Vec<f64> = sel.iter().map(|c| c.oracle_calls as f64).collect();
        let (mean, se) = mean_se(&calls);
        let databases: u64 = sel.iter().map(|c| c.databases).sum();
        let failed: u64 = sel.iter().map(|c| c.failed_final_checks).sum();
        let shares: Vec<f64> = sel.iter().map(|c| c.reachable_share).filter(|v| v.is_finite()).collect();
        let share = if shares.is_empty() { "-".to_string() } else { format!("{:.4}", mean_se(&shares).0) };
        let failed =
            if databases == 0 { "-".to_string() } else { format!("{:.3}", failed as f64 / databases as f64) };
        let done = sel.iter().filter(|c| c.status == Status::Complete).count();
        let ci = if se.is_finite() {
            format!("[{:.1}, {:.1}]", mean - 1.96 * se, mean + 1.96 * se)
        } else {
            "-".to_string()
        };
        s.push_str(&format!(
            "{map:<20} {series:<width$} {:>5} {done:>5} {:>9} +- {:>5} {ci:>21} {failed:>14} {share:>16}\n",
            sel.len(),
            fixed_or(mean, 1, "-"),
            fixed_or(se, 1, "-")
        ));
    }
    s
}
