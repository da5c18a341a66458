//! The paper's experiment (section V-B) on `D`-dimensional random lattices (SPEC 7):
//! q-RRT against classical RRT growing an `M`-node tree from a random voxel of the largest
//! component, both on the same lattice and start, over a sweep of concentrations `r`.
//!
//! Both planners connect a sample straight to its nearest node (no range), as Algorithm 2
//! does. Every tree edge is checked with the plain `f64` reference. Beside the measured ratio
//! of RRT's calls over q-RRT's stands the ratio that the measured reachable share `p`
//! predicts: RRT spends `1/p` calls per node, q-RRT `(pi/4) sqrt(1/p) + 1` (the iterates of
//! an optimal Grover search and its final check).
//!
//! Several q-RRT rules (the ones that need no model of the map: adaptive, exact, counting,
//! bbht) run on the same lattices, starts and seeds, as the plane's experiment runs its rules.

use super::voxel::{plan_once, reference_of, VoxelPlanConfig, VoxelRunError};
use crate::io::voxels::{voxels, HostVoxels};
use crate::planning::Algo;
use crate::stats::{fixed, mean_se};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::planner::quantum::qround::Search;
use qrrt_kernel::voxel::components::Components;
use qrrt_kernel::voxel::generate::random_voxels;
use qrrt_kernel::voxel::VoxelPoint;
use qrrt_kernel::Rng;
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// One `D`-dimensional experiment's settings.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelExperimentConfig {
    /// Lattice side `L` (every axis).
    pub size: u32,
    /// Tree size `M`.
    pub nodes: usize,
    /// Database qubits.
    pub qubits: u32,
    /// Concentrations `r` (blocked share).
    pub concentrations: Vec<f32>,
    /// Cases per concentration.
    pub cases: usize,
    /// Master seed.
    pub seed: u64,
    /// How q-RRT chooses `k`, one run per rule on every case (`adaptive`, `exact`,
    /// `counting:BITS`, `bbht`).
    #[serde(serialize_with = "search_names")]
    pub searches: Vec<Search>,
    /// Whether to run classical RRT too.
    pub rrt: bool,
    /// Random-lattice model (SPEC 1's, by row-major voxel index).
    #[serde(with = "crate::io::names::generator")]
    pub generator: Generator,
}

/// One planner's run on one case.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelCaseResult {
    /// Dimension `D`.
    pub dim: usize,
    /// Concentration.
    pub r: f32,
    /// Case index at this `r`.
    pub case: usize,
    /// `qrrt` or `rrt`.
    pub algorithm: String,
    /// q-RRT's rule ([`search_label`]); empty for RRT.
    pub rule: String,
    /// Oracle calls to the full tree.
    pub oracle_calls: u64,
    /// Databases built (q-RRT) or samples drawn (RRT).
    pub rounds: u64,
    /// Mean share of reachable entries over q-RRT's databases (NaN for RRT).
    pub reachable_share: f64,
    /// Whether the largest component spans the lattice along the first axis.
    pub spans: bool,
    /// Whether the tree reached `M` nodes.
    pub complete: bool,
    /// Tree edges the `f64` reference rejects (0 for a correct planner).
    pub infeasible_edges: u64,
}

/// A search's name in the outputs: `adaptive`, `exact`, `counting:BITS` or `bbht`.
pub fn search_label(s: &Search) -> String {
    match s {
        Search::Counting { bits } => format!("counting:{bits}"),
        s => s.name().to_string(),
    }
}

fn search_names<S: serde::Serializer>(searches: &[Search], ser: S) -> Result<S::Ok, S::Error> {
    ser.collect_seq(searches.iter().map(search_label))
}

fn sweep_seed(master: u64, dim: usize, ri: usize, case: usize) -> u64 {
    super::experiment::case_seed(master ^ ((dim as u64) << 56), ri, case)
}

/// A random voxel of the largest component as a point at the voxel's centre, and whether
/// that component touches both faces of the first axis.
pub fn start_in_largest<const D: usize>(
    grid: &HostVoxels<D>,
    rng: &mut Rng,
) -> Result<(VoxelPoint<D>, bool), VoxelRunError> {
    let n = grid.cells();
    let (mut parent, mut size) = (vec![0u32; n], vec![0u32; n]);
    let setup = |e: qrrt_kernel::grid::GridError| VoxelRunError::Setup(e.to_string());
    let mut comps = Components::label(grid, &mut parent, &mut size).map_err(setup)?;
    let members: Vec<usize> = (0..n).filter(|&i| comps.in_largest(i)).collect();
    if members.is_empty() {
        return Err(VoxelRunError::Setup("no free voxel".into()));
    }
    let last = grid.dims()[0].saturating_sub(1);
    let cells: Vec<_> = members.iter().filter_map(|&i| grid.cell_at(i)).collect();
    let spans = cells.iter().any(|c| c[0] == 0) && cells.iter().any(|c| c[0] == last);
    let k = rng.below(cells.len() as u64).map_err(|e| VoxelRunError::Setup(e.to_string()))?;
    let pick = cells.get(k as usize).copied();
    let cell = pick.ok_or_else(|| VoxelRunError::Setup("no free voxel".into()))?;
    Ok((cell.map(|c| c as f32 + 0.5), spans))
}

/// Run the sweep in `D` dimensions; `tick` is called once per finished case.
pub fn run<const D: usize>(
    cfg: &VoxelExperimentConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<VoxelCaseResult>, VoxelRunError> {
    let jobs: Vec<(usize, usize)> =
        (0..cfg.concentrations.len()).flat_map(|ri| (0..cfg.cases).map(move |c| (ri, c))).collect();
    let diagonal = (D as f32).sqrt() * cfg.size as f32 + 1.0;
    let plan = VoxelPlanConfig {
        max_oracle_calls: u64::MAX,
        nodes: cfg.nodes,
        max_nodes: cfg.nodes,
        qubits: cfg.qubits,
        time_limit: None,
        goal_bias: None,
        range: Some(diagonal),
        search: Search::default(),
        qfps: Default::default(),
        stop: None,
        rounds: Default::default(),
    };
    let per_case: Result<Vec<Vec<VoxelCaseResult>>, VoxelRunError> = jobs
        .par_iter()
        .map(|&(ri, case)| {
            let r = cfg.concentrations.get(ri).copied().unwrap_or(0.0);
            let seed = sweep_seed(cfg.seed, D, ri, case);
            let mut rng = Rng::seed_from_u64(seed);
            let setup = |e: qrrt_kernel::grid::GridError| VoxelRunError::Setup(e.to_string());
            let mut grid = voxels([cfg.size; D]).map_err(setup)?;
            random_voxels(&mut grid, [cfg.size; D], r, cfg.generator, &mut rng).map_err(setup)?;
            let (start, spans) = start_in_largest(&grid, &mut rng)?;
            let table = super::voxel::table(&grid)?;
            let refv = reference_of(&grid);
            // Every rule's q-RRT draws from the same seed, as the plane's rules do.
            let mut algos: Vec<_> =
                cfg.searches.iter().map(|&s| (Algo::Qrrt, Some(s), seed.wrapping_add(1))).collect();
            if cfg.rrt {
                algos.push((Algo::Rrt, None, seed.wrapping_add(100)));
            }
            let mut out = Vec::new();
            for (algo, search, s) in algos {
                let plan = VoxelPlanConfig { search: search.unwrap_or_default(), ..plan.clone() };
                let run = plan_once(&grid, &table, &refv, start, None, algo, &plan, s)?;
                out.push(VoxelCaseResult {
                    dim: D,
                    r,
                    case,
                    algorithm: algo.name().to_string(),
                    rule: search.as_ref().map(search_label).unwrap_or_default(),
                    oracle_calls: run.oracle_calls,
                    rounds: run.rounds,
                    reachable_share: run.reachable_share.unwrap_or(f64::NAN),
                    spans,
                    complete: run.solved,
                    infeasible_edges: run.infeasible_edges,
                });
            }
            tick();
            Ok(out)
        })
        .collect();
    Ok(per_case?.into_iter().flatten().collect())
}

/// One row of the summary: a concentration's and a q-RRT rule's means.
#[derive(Debug, Clone, Serialize)]
pub struct VoxelExperimentRow {
    /// Dimension.
    pub dim: usize,
    /// Concentration.
    pub r: f32,
    /// q-RRT's rule.
    pub rule: String,
    /// Cases.
    pub cases: usize,
    /// Share of cases whose largest component spans the first axis.
    pub spanning_share: f64,
    /// q-RRT's mean calls and SE.
    pub qrrt_calls: (f64, f64),
    /// RRT's mean calls and SE.
    pub rrt_calls: (f64, f64),
    /// Mean reachable share over q-RRT's databases.
    pub reachable_share: f64,
    /// RRT's mean calls over q-RRT's.
    pub ratio: f64,
    /// The ratio `p` predicts: `(1/p) / ((pi/4) sqrt(1/p) + 1)`.
    pub predicted_ratio: f64,
    /// Tree edges the reference rejected, over this rule's q-RRT and RRT.
    pub infeasible_edges: u64,
}

/// The prediction of the ratio from the reachable share `p`.
pub fn predicted_ratio(p: f64) -> f64 {
    if p.is_nan() || p <= 0.0 {
        return f64::NAN;
    }
    let inv = 1.0 / p;
    inv / (std::f64::consts::FRAC_PI_4 * inv.sqrt() + 1.0)
}

/// Means by concentration and rule (in the order of `concentrations` and `rules`), each
/// against RRT's mean at that concentration.
pub fn summarize(
    results: &[VoxelCaseResult],
    concentrations: &[f32],
    rules: &[Search],
) -> Vec<VoxelExperimentRow> {
    let pairs = concentrations.iter().flat_map(|&r| rules.iter().map(move |s| (r, search_label(s))));
    pairs
        .map(|(r, rule)| {
            let at: Vec<_> = results.iter().filter(|c| c.r == r).collect();
            let rrt: Vec<_> = at.iter().filter(|c| c.algorithm == "rrt").collect();
            let q: Vec<_> = at.iter().filter(|c| c.algorithm == "qrrt" && c.rule == rule).collect();
            let calls =
                |runs: &[&&VoxelCaseResult]| runs.iter().map(|c| c.oracle_calls as f64).collect::<Vec<_>>();
            let shares: Vec<f64> = q.iter().map(|c| c.reachable_share).filter(|p| p.is_finite()).collect();
            let (qc, rc) = (mean_se(&calls(&q)), mean_se(&calls(&rrt)));
            let p = mean_se(&shares).0;
            let bad = q.iter().chain(&rrt).map(|c| c.infeasible_edges).sum::<u64>();
            VoxelExperimentRow {
                dim: at.first().map_or(0, |c| c.dim),
                r,
                rule,
                cases: q.len(),
                spanning_share: q.iter().filter(|c| c.spans).count() as f64 / q.len().max(1) as f64,
                qrrt_calls: qc,
                rrt_calls: rc,
                reachable_share: p,
                ratio: rc.0 / qc.0,
                predicted_ratio: predicted_ratio(p),
                infeasible_edges: bad,
            }
        })
        .collect()
}

/// The summary as a text table.
pub fn table(rows: &[VoxelExperimentRow]) -> String {
    let mut s = String::from(
        "  D      r  rule         cases  spans   q-RRT calls (SE)     RRT calls (SE)       p   RRT/q-RRT  predicted  bad edges\n",
    );
    for x in rows {
        let _ = writeln!(
            s,
            "{:>3} {:>6.3}  {:<11} {:>6} {:>5.0}% {:>10} ({:>6}) {:>10} ({:>7}) {:>7} {:>9} {:>10} {:>10}",
            x.dim,
            x.r,
            x.rule,
            x.cases,
            100.0 * x.spanning_share,
            fixed(x.qrrt_calls.0, 1),
            fixed(x.qrrt_calls.1, 1),
            fixed(x.rrt_calls.0, 1),
            fixed(x.rrt_calls.1, 1),
            fixed(x.reachable_share, 4),
            fixed(x.ratio, 2),
            fixed(x.predicted_ratio, 2),
            x.infeasible_edges
        );
    }
    s
}

/// One line per run, with a header.
pub fn csv(results: &[VoxelCaseResult]) -> String {
    let mut s = String::from(
        "dim,r,case,algorithm,rule,oracle_calls,rounds,reachable_share,spans,complete,infeasible_edges\n",
    );
    for c in results {
        let p =
            if c.reachable_share.is_finite() { format!("{:.6}", c.reachable_share) } else { String::new() };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            c.dim,
            c.r,
            c.case,
            c.algorithm,
            c.rule,
            c.oracle_calls,
            c.rounds,
            p,
            c.spans,
            c.complete,
            c.infeasible_edges
        );
    }
    s
}

/// The figure: RRT's calls over q-RRT's against `r`, measured and predicted, one pair of
/// lines per dimension in `rows`.
pub fn plot(rows: &[VoxelExperimentRow], path: &std::path::Path) -> Result<(), crate::io::plot::PlotError> {
    use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
    use plotters::prelude::*;
    let finite = |v: f64| v.is_finite().then_some(v);
    let top =
        rows.iter().flat_map(|r| [finite(r.ratio), finite(r.predicted_ratio)]).flatten().fold(1.0, f64::max);
    let (lo, hi) =
        rows.iter().fold((1.0f64, 0.0f64), |(a, b), r| (a.min(f64::from(r.r)), b.max(f64::from(r.r))));
    let (lo, hi) = if lo < hi { (lo - 0.02, hi + 0.02) } else { (0.0, 1.0) };
    write_svg(path, (760, 480), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption("RRT's oracle calls over q-RRT's (dashed: predicted from p)", ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, 0.0..top * 1.1)?;
        chart.configure_mesh().x_desc("concentration r").y_desc("RRT calls / q-RRT calls").draw()?;
        let mut lines: Vec<(usize, String)> = Vec::new();
        for r in rows {
            if !lines.iter().any(|(d, rule)| *d == r.dim && *rule == r.rule) {
                lines.push((r.dim, r.rule.clone()));
            }
        }
        let rules = rows.iter().map(|r| r.rule.as_str()).collect::<std::collections::BTreeSet<_>>().len();
        for (i, (d, rule)) in lines.iter().enumerate() {
            let color = PALETTE.get(i % PALETTE.len()).copied().unwrap_or(BLACK);
            let at = |f: fn(&VoxelExperimentRow) -> f64| -> Vec<(f64, f64)> {
                rows.iter()
                    .filter(|r| r.dim == *d && r.rule == *rule && f(r).is_finite())
                    .map(|r| (f64::from(r.r), f(r)))
                    .collect()
            };
            let name = if rules > 1 { format!("D = {d}, {rule}") } else { format!("D = {d}") };
            draw_series(&mut chart, &at(|r| r.ratio), &format!("{name} measured"), color, 4)?;
            // One prediction per dimension, from its first rule's p (the rules' p lie close).
            if lines.iter().position(|(e, _)| e == d) != Some(i) {
                continue;
            }
            let predicted = at(|r| r.predicted_ratio);
            chart
                .draw_series(DashedLineSeries::new(predicted, 6, 4, color.stroke_width(2)))?
                .label(format!("D = {d} predicted from {rule}'s p"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(1)));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_d_sweep_runs_with_valid_trees_and_a_real_prediction() {
        let cfg = VoxelExperimentConfig {
            size: 10,
            nodes: 6,
            qubits: 6,
            concentrations: vec![0.3, 0.5],
            cases: 3,
            seed: 7,
            searches: vec![Search::default(), Search::Bbht],
            rrt: true,
            generator: Generator::Exact,
        };
        let res = run::<3>(&cfg, &|| {}).unwrap();
        assert_eq!(res.len(), 18);
        assert!(res.iter().all(|c| c.infeasible_edges == 0 && c.complete));
        assert!(res.iter().filter(|c| c.algorithm == "qrrt").all(|c| c.reachable_share > 0.0));
        let rows = summarize(&res, &cfg.concentrations, &cfg.searches);
        assert_eq!(rows.len(), 4);
        assert_eq!(
            rows.iter().map(|r| r.rule.as_str()).collect::<Vec<_>>(),
            ["adaptive", "bbht", "adaptive", "bbht"]
        );
        assert!(rows.iter().all(|r| r.cases == 3));
        assert!(rows.iter().all(|r| r.ratio.is_finite() && r.predicted_ratio > 0.0));
        assert!((predicted_ratio(1.0) - 1.0 / (std::f64::consts::FRAC_PI_4 + 1.0)).abs() < 1e-12);
        let again = run::<3>(&cfg, &|| {}).unwrap();
        assert_eq!(csv(&res), csv(&again));
    }
}
