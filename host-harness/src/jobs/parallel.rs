//! Pq-RRT's efficiency figures: on the paper's random lattices, Pq-RRT and
//! parallel RRT at `P = 1, 2, 4, 8, 16` workers grow the same `M`-node trees from the same
//! starts. `P = 1` is q-RRT and RRT themselves (the kernel's parallel planners reduce to them
//! bit for bit). Measured: nodes per total oracle call and nodes per unit of parallel depth,
//! and where the added nodes land around the root (the heatmap).

use crate::io::plot::{draw_legend, draw_series, write_svg, PlotError, PALETTE};
use crate::jobs::experiment::{case_seed, ExperimentError};
use crate::planning::{self, PlanRequest, QrrtRule};
use crate::stats::mean_se;
use plotters::prelude::*;
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::Rng;
use rayon::prelude::*;
use serde::Serialize;

/// The sweep's settings.
#[derive(Debug, Clone, Serialize)]
pub struct ParallelConfig {
    /// Lattice side `L` (the paper's 72).
    pub size: u32,
    /// Concentration `r`.
    pub concentration: f32,
    /// Tree size `M`.
    pub nodes: usize,
    /// Database qubits `n`.
    pub qubits: u32,
    /// Pq-RRT's rule (every worker uses the manager's `k`).
    pub rule: QrrtRule,
    /// Worker counts.
    pub workers: Vec<usize>,
    /// Cases (lattice and start).
    pub cases: usize,
    /// Master seed.
    pub seed: u64,
}

/// One planner at one worker count, over the cases.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// `pqrrt` or `parallel-rrt`.
    pub planner: &'static str,
    /// Workers `P`.
    pub workers: usize,
    /// Cases.
    pub cases: usize,
    /// Mean admitted nodes.
    pub nodes: f64,
    /// Mean oracle calls (total over all workers) and its SE.
    pub calls: (f64, f64),
    /// Mean parallel depth and its SE.
    pub depth: (f64, f64),
    /// Nodes per total call (ratio of the means).
    pub nodes_per_call: f64,
    /// Nodes per unit of depth (ratio of the means).
    pub nodes_per_depth: f64,
}

/// The added nodes' offsets from the root, over a row's runs.
pub type Offsets = Vec<[f32; 2]>;

/// One run: admitted nodes, calls, depth and the nodes' offsets from the root.
struct Run {
    admitted: f64,
    calls: f64,
    depth: f64,
    offsets: Vec<[f32; 2]>,
}

/// Every (planner, workers) row and the node offsets of each, in (planner, workers) order.
pub fn run(
    cfg: &ParallelConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<(Vec<Row>, Vec<Offsets>), ExperimentError> {
    let planners: [&'static str; 2] = ["pqrrt", "parallel-rrt"];
    let per_case: Vec<Vec<Run>> = (0..cfg.cases)
        .into_par_iter()
        .map(|case| {
            let mut rng = Rng::seed_from_u64(case_seed(cfg.seed, 0, case));
            let lattice = planning::random_lattice(cfg.size, cfg.concentration, Generator::Exact, &mut rng)?;
            let start = planning::default_start(&lattice, &mut rng)?;
            let prep = planning::MapPrep::new(&lattice)?;
            let mut out = Vec::new();
            for (pi, name) in planners.iter().enumerate() {
                for (wi, &workers) in cfg.workers.iter().enumerate() {
                    let base = if *name == "pqrrt" {
                        PlanRequest::qrrt(cfg.nodes, cfg.qubits, cfg.rule)
                    } else {
                        PlanRequest::rrt(cfg.nodes)
                    };
                    let req = PlanRequest { start: Some(start), ..base.with_workers(Some(workers)) };
                    let mut r =
                        Rng::seed_from_u64(case_seed(cfg.seed, 1 + pi * cfg.workers.len() + wi, case));
                    let report = planning::run_prepared(&lattice, &prep, &req, &mut r)?;
                    let root = report.nodes.first().copied().unwrap_or([0.0, 0.0]);
                    out.push(Run {
                        admitted: report.nodes.len().saturating_sub(1) as f64,
                        calls: report.oracle_calls as f64,
                        depth: report.parallel_depth.unwrap_or(report.oracle_calls) as f64,
                        offsets: report
                            .nodes
                            .iter()
                            .skip(1)
                            .map(|n| [n[0] - root[0], n[1] - root[1]])
                            .collect(),
                    });
                }
            }
            tick();
            Ok(out)
        })
        .collect::<Result<_, ExperimentError>>()?;
    let mut rows = Vec::new();
    let mut offsets = Vec::new();
    for (pi, name) in planners.iter().enumerate() {
        for (wi, &workers) in cfg.workers.iter().enumerate() {
            let j = pi * cfg.workers.len() + wi;
            let runs: Vec<&Run> = per_case.iter().filter_map(|c| c.get(j)).collect();
            let pick = |f: fn(&Run) -> f64| mean_se(&runs.iter().map(|r| f(r)).collect::<Vec<_>>());
            let (nodes, calls, depth) = (pick(|r| r.admitted).0, pick(|r| r.calls), pick(|r| r.depth));
            rows.push(Row {
                planner: name,
                workers,
                cases: runs.len(),
                nodes,
                calls,
                depth,
                nodes_per_call: nodes / calls.0,
                nodes_per_depth: nodes / depth.0,
            });
            offsets.push(runs.iter().flat_map(|r| r.offsets.iter().copied()).collect());
        }
    }
    Ok((rows, offsets))
}

/// The table: one line per row, and at each `P` Pq-RRT's depth per node over q-RRT's and
/// over parallel RRT's.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| planner | P | cases | nodes | calls (SE) | depth (SE) | nodes/call | nodes/depth |\n|---|---|---|---|---|---|---|---|\n",
    );
    // One case has no SE, and a run with no call no ratio: "-", never NaN.
    let num = |v: f64, digits: usize| if v.is_finite() { format!("{v:.digits$}") } else { "-".into() };
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {} | {} ({}) | {} ({}) | {} | {} |\n",
            r.planner,
            r.workers,
            r.cases,
            num(r.nodes, 2),
            num(r.calls.0, 1),
            num(r.calls.1, 1),
            num(r.depth.0, 1),
            num(r.depth.1, 1),
            num(r.nodes_per_call, 4),
            num(r.nodes_per_depth, 4)
        );
    }
    let find = |p: &str, w: usize| rows.iter().find(|r| r.planner == p && r.workers == w);
    if let Some(q1) = find("pqrrt", 1) {
        s += "\n| P | Pq-RRT depth/node over q-RRT's | over parallel RRT's at P |\n|---|---|---|\n";
        for r in rows.iter().filter(|r| r.planner == "pqrrt") {
            let vs_rrt = find("parallel-rrt", r.workers).map(|c| c.nodes_per_depth / r.nodes_per_depth);
            s += &format!(
                "| {} | {} | {} |\n",
                r.workers,
                num(q1.nodes_per_depth / r.nodes_per_depth, 3),
                vs_rrt.map_or("-".into(), |v| num(v, 3))
            );
        }
    }
    s
}

/// `parallel.svg`: nodes per call and nodes per depth against `P`, both planners.
pub fn plot(rows: &[Row], cfg: &ParallelConfig, path: &std::path::Path) -> Result<(), PlotError> {
    write_svg(path, (1000, 460), |root| {
        let panels = root.split_evenly((1, 2));
        let max_p = cfg.workers.iter().copied().max().unwrap_or(1) as f64;
        type Pick = fn(&Row) -> f64;
        let sides: [(&str, Pick); 2] = [
            ("nodes per total oracle call", |r: &Row| r.nodes_per_call),
            ("nodes per unit of parallel depth", |r: &Row| r.nodes_per_depth),
        ];
        for (panel, (label, pick)) in panels.iter().zip(sides) {
            let top = rows.iter().map(pick).fold(0.0, f64::max) * 1.15;
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("{label}, L = {}, r = {}, M = {}", cfg.size, cfg.concentration, cfg.nodes),
                    ("sans-serif", 14),
                )
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..max_p + 1.0, 0.0..top.max(1e-6))?;
            chart.configure_mesh().x_desc("workers P").y_desc(label).draw()?;
            for (i, name) in ["pqrrt", "parallel-rrt"].iter().enumerate() {
                let line: Vec<(f64, f64)> =
                    rows.iter().filter(|r| r.planner == *name).map(|r| (r.workers as f64, pick(r))).collect();
                let label =
                    if *name == "pqrrt" { "Pq-RRT (P = 1: q-RRT)" } else { "parallel RRT (P = 1: RRT)" };
                draw_series(&mut chart, &line, label, PALETTE[i], 4)?;
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    })
}

/// `parallel_heatmap.svg`: where the added nodes land around the root, for q-RRT, Pq-RRT at
/// the largest `P`, RRT and parallel RRT at the largest `P` (share of nodes per 3 x 3 cells).
pub fn heatmap(
    rows: &[Row],
    offsets: &[Offsets],
    cfg: &ParallelConfig,
    path: &std::path::Path,
) -> Result<(), PlotError> {
    let max_p = cfg.workers.iter().copied().max().unwrap_or(1);
    let picks: Vec<usize> = [("pqrrt", 1), ("pqrrt", max_p), ("parallel-rrt", 1), ("parallel-rrt", max_p)]
        .iter()
        .filter_map(|&(p, w)| rows.iter().position(|r| r.planner == p && r.workers == w))
        .collect();
    let half = cfg.size as f64 / 2.0;
    let bin = 3.0;
    let bins = (2.0 * half / bin).ceil() as usize;
    write_svg(path, (1000, 290), |root| {
        let panels = root.split_evenly((1, picks.len().max(1)));
        for (panel, &j) in panels.iter().zip(&picks) {
            let (r, pts) = (&rows[j], &offsets[j]);
            let mut counts = vec![0u32; bins * bins];
            for p in pts {
                let (bx, by) =
                    (((f64::from(p[0]) + half) / bin).floor(), ((f64::from(p[1]) + half) / bin).floor());
                if bx >= 0.0 && by >= 0.0 && (bx as usize) < bins && (by as usize) < bins {
                    counts[by as usize * bins + bx as usize] += 1;
                }
            }
            let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
            let name = match (r.planner, r.workers) {
                ("pqrrt", 1) => "q-RRT".to_string(),
                ("pqrrt", w) => format!("Pq-RRT, P = {w}"),
                (_, 1) => "RRT".to_string(),
                (_, w) => format!("parallel RRT, P = {w}"),
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{name}: {} nodes", pts.len()), ("sans-serif", 13))
                .margin(8)
                .x_label_area_size(24)
                .y_label_area_size(30)
                .build_cartesian_2d(-half..half, -half..half)?;
            chart.configure_mesh().disable_mesh().draw()?;
            chart.draw_series(counts.iter().enumerate().filter(|(_, &c)| c > 0).map(|(i, &c)| {
                let (x, y) = ((i % bins) as f64 * bin - half, (i / bins) as f64 * bin - half);
                let shade = 1.0 - c as f64 / top;
                let color = RGBColor((30.0 + 225.0 * shade) as u8, (60.0 + 195.0 * shade) as u8, 255);
                Rectangle::new([(x, y), (x + bin, y + bin)], color.filled())
            }))?;
        }
        Ok(())
    })
}
