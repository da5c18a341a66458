//! `qrrt bench growth`: cost against each dimension of the work, with fitted power-law
//! exponents (least squares on the logs, with R²) and log-log plots.
//!
//! * database qubits `n` (N = 2^n entries): q-RRT per-case time and oracle evaluations;
//! * lattice side `L` at the same `r`: q-RRT and RRT per-case time, evaluations, calls;
//! * tree size `M`: q-RRT and RRT per-case time;
//! * Grover time per iterate against `N = 2^n`.
//!
//! The planners run straight on the kernel (no reference check), timed around the plan alone.

use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
use crate::jobs::experiment::{case_seed, make_case};
use crate::stats::median;
use crate::trees::TreeBuffers;
use plotters::prelude::*;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::planner::qrrt::{self, Entry, QrrtConfig, QrrtWorkspace};
use qrrt_kernel::planner::rrt::{self, RrtConfig};
use qrrt_kernel::planner::rules::{Environment, IterationRule, Strategy};
use qrrt_kernel::planner::PlanStats;
use qrrt_kernel::quantum::{words_for, Amp, MarkedSet, StateVector};
use qrrt_kernel::Rng;
use serde::Serialize;
use std::time::Instant;

/// One measured point of a series.
#[derive(Debug, Clone, Serialize)]
pub struct GrowthPoint {
    /// The dimension's value (N, L, M).
    pub x: f64,
    /// The measured cost (median seconds, or mean counts).
    pub y: f64,
}

/// One series and its fit `y = c x^b`.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    /// What is measured against what.
    pub name: String,
    /// The x axis' name.
    pub x_name: String,
    /// The y axis' name.
    pub y_name: String,
    /// What theory expects of the exponent.
    pub expected: String,
    /// Points.
    pub points: Vec<GrowthPoint>,
    /// Fitted exponent `b`.
    pub exponent: f64,
    /// R² of the fit on the logs.
    pub r2: f64,
}

/// Least squares of `ln y` on `ln x`: (exponent, R²).
pub fn fit(points: &[GrowthPoint]) -> (f64, f64) {
    let pts: Vec<(f64, f64)> =
        points.iter().filter(|p| p.x > 0.0 && p.y > 0.0).map(|p| (p.x.ln(), p.y.ln())).collect();
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = pts.iter().map(|p| (p.1 - my).powi(2)).sum();
    let b = sxy / sxx;
    let r2 = if syy > 0.0 { (sxy * sxy) / (sxx * syy) } else { 1.0 };
    (b, r2)
}

fn series(name: &str, x_name: &str, y_name: &str, expected: &str, points: Vec<GrowthPoint>) -> Series {
    let (exponent, r2) = fit(&points);
    Series {
        name: name.into(),
        x_name: x_name.into(),
        y_name: y_name.into(),
        expected: expected.into(),
        points,
        exponent,
        r2,
    }
}

/// Why a growth measurement failed.
#[derive(Debug, thiserror::Error)]
pub enum GrowthError {
    /// A case's lattice or start.
    #[error(transparent)]
    Experiment(#[from] crate::jobs::experiment::ExperimentError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
    /// A kernel error, with its own message.
    #[error(transparent)]
    Kernel(#[from] qrrt_kernel::Error),
}

crate::from_kernel!(GrowthError);

/// One q-RRT (`reference` rule, the paper's r and L model) or RRT case, timed.
fn plan_case(
    size: u32,
    r: f32,
    nodes: usize,
    qubits: Option<u32>,
    seed: u64,
) -> Result<(f64, PlanStats), GrowthError> {
    let (lattice, start) = make_case(size, r, seed)?;
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
    let mut buffers = TreeBuffers::new(nodes, size, size);
    let mut tree = buffers.tree(start)?;
    let mut rng = Rng::seed_from_u64(seed.wrapping_add(1));
    let budget = qrrt_kernel::planner::Budget {
        databases: 1_000_000,
        samples: 100_000_000,
        oracle_calls: 1_000_000_000,
    };
    match qubits {
        Some(q) => {
            let n = 1usize << q;
            let (mut amps, mut entries, mut mask) =
                (vec![Amp::new(0.0, 0.0); n], vec![Entry::default(); n], vec![0u32; words_for(n)]);
            let ws = QrrtWorkspace::new(&mut amps, &mut entries, &mut mask)?;
            let env = Environment { concentration: r, length: size as f32 };
            let cfg = QrrtConfig {
                nodes,
                strategy: Strategy::Fixed(IterationRule::Reference(env)),
                budget,
                ..QrrtConfig::paper(env)
            };
            let t = Instant::now();
            let s = qrrt::plan(&mut oracle, &cfg, ws, &mut tree, &mut rng)?;
            Ok((t.elapsed().as_secs_f64(), s))
        }
        None => {
            let cfg = RrtConfig { nodes, budget, ..RrtConfig::paper() };
            let t = Instant::now();
            let s = rrt::plan(&mut oracle, &cfg, &mut tree, &mut rng)?;
            Ok((t.elapsed().as_secs_f64(), s))
        }
    }
}

/// Median time and mean evaluations / calls over `cases` cases.
fn cases(
    size: u32,
    r: f32,
    nodes: usize,
    qubits: Option<u32>,
    cases: usize,
    seed: u64,
) -> Result<(f64, f64, f64), GrowthError> {
    let (mut times, mut evals, mut calls) = (Vec::new(), 0.0, 0.0);
    for c in 0..cases {
        let (t, s) = plan_case(size, r, nodes, qubits, case_seed(seed, size as usize, c))?;
        times.push(t);
        evals += s.oracle_evaluations as f64;
        calls += s.oracle_calls as f64;
    }
    let n = cases.max(1) as f64;
    Ok((median(times), evals / n, calls / n))
}

/// Median seconds per Grover iterate on an arbitrary state of `2^n` amplitudes.
fn grover_iterate(n: u32, reps: usize) -> Result<f64, GrowthError> {
    let big = 1usize << n;
    let mut words = vec![0u32; words_for(big)];
    let mut set = MarkedSet::new(&mut words, big)?;
    set.insert(big / 3)?;
    let mut buf = vec![Amp::new(0.0, 0.0); big];
    let mut sv = StateVector::new(&mut buf, n)?;
    sv.grover(&set, 1)?;
    let mut t = Vec::new();
    for _ in 0..reps.max(1) {
        let s = Instant::now();
        sv.grover(&set, 1)?;
        t.push(s.elapsed().as_secs_f64());
    }
    Ok(median(t))
}

/// The sizes of one run (`quick` for a fast check of the machinery).
#[derive(Debug, Clone)]
pub struct GrowthConfig {
    /// Database qubits for the n series.
    pub qubits: Vec<u32>,
    /// Lattice sides for the L series.
    pub sides: Vec<u32>,
    /// Tree sizes for the M series.
    pub nodes: Vec<usize>,
    /// Qubits for the Grover series.
    pub grover_qubits: Vec<u32>,
    /// Cases per point.
    pub cases: usize,
    /// Seed.
    pub seed: u64,
}

impl GrowthConfig {
    /// The ranges: n 8..20, L 32..1024, M 11..4096, Grover n 10..26.
    pub fn full() -> Self {
        GrowthConfig {
            qubits: vec![8, 10, 12, 14, 16, 18, 20],
            sides: vec![32, 64, 128, 256, 512, 1024],
            nodes: vec![11, 44, 176, 704, 2816, 4096],
            grover_qubits: vec![10, 12, 14, 16, 18, 20, 22, 24, 26],
            cases: 5,
            seed: 7,
        }
    }

    /// Small ranges, one case per point.
    pub fn quick() -> Self {
        GrowthConfig {
            qubits: vec![8, 10, 12],
            sides: vec![32, 64, 128],
            nodes: vec![11, 44, 176],
            grover_qubits: vec![10, 12, 14, 16],
            cases: 1,
            seed: 7,
        }
    }
}

/// Every series; `tick(label)` is called before each point.
pub fn run(cfg: &GrowthConfig, tick: &dyn Fn(&str)) -> Result<Vec<Series>, GrowthError> {
    let r = 0.55;
    let mut out = Vec::new();
    // n: the paper's L = 72, M = 11.
    let (mut t_n, mut e_n) = (Vec::new(), Vec::new());
    for &q in &cfg.qubits {
        tick(&format!("q-RRT n = {q}"));
        let cases_here = if q >= 18 { cfg.cases.min(2) } else { cfg.cases };
        let (t, e, _) = cases(72, r, 11, Some(q), cases_here, cfg.seed)?;
        let x = (1u64 << q) as f64;
        t_n.push(GrowthPoint { x, y: t });
        e_n.push(GrowthPoint { x, y: e });
    }
    out.push(series(
        "q-RRT time per case vs N = 2^n",
        "N",
        "seconds",
        "1: each database costs N (fill) + k N (iterates), k ~ sqrt(1/p) does not grow with N",
        t_n,
    ));
    out.push(series(
        "q-RRT oracle evaluations per case vs N",
        "N",
        "evaluations",
        "1 (N per database, databases roughly fixed)",
        e_n,
    ));
    // L: n = 9, M = 11, r = 0.55.
    let (mut tq, mut eq, mut tr, mut cr) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &l in &cfg.sides {
        tick(&format!("L = {l}"));
        let (t, e, _) = cases(l, r, 11, Some(9), cfg.cases, cfg.seed)?;
        let (t2, _, c2) = cases(l, r, 11, None, cfg.cases, cfg.seed)?;
        let x = f64::from(l);
        tq.push(GrowthPoint { x, y: t });
        eq.push(GrowthPoint { x, y: e });
        tr.push(GrowthPoint { x, y: t2 });
        cr.push(GrowthPoint { x, y: c2 });
    }
    out.push(series("q-RRT time per case vs L", "L", "seconds", "evaluations x query cost", tq));
    out.push(series(
        "q-RRT oracle evaluations per case vs L",
        "L",
        "evaluations",
        "0 if p does not depend on L",
        eq,
    ));
    out.push(series("RRT time per case vs L", "L", "seconds", "calls x query cost", tr));
    out.push(series("RRT oracle calls per case vs L", "L", "calls", "1/p, 0 if p does not depend on L", cr));
    // M: L = 72, n = 9.
    let (mut tqm, mut trm, mut cqm, mut crm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &m in &cfg.nodes {
        tick(&format!("M = {m}"));
        let (t, _, c) =
            cases(72, r, m, Some(9), cfg.cases.min(if m > 1000 { 2 } else { cfg.cases }), cfg.seed)?;
        let (t2, _, c2) = cases(72, r, m, None, cfg.cases, cfg.seed)?;
        tqm.push(GrowthPoint { x: m as f64, y: t });
        trm.push(GrowthPoint { x: m as f64, y: t2 });
        cqm.push(GrowthPoint { x: m as f64, y: c });
        crm.push(GrowthPoint { x: m as f64, y: c2 });
    }
    out.push(series(
        "q-RRT time per case vs M",
        "M",
        "seconds",
        "1 (rounds ~ M; the index keeps the parent search O(1))",
        tqm,
    ));
    out.push(series("RRT time per case vs M", "M", "seconds", "1", trm));
    out.push(series(
        "q-RRT oracle calls per case vs M",
        "M",
        "calls",
        "1 if the reachable share stays put",
        cqm,
    ));
    out.push(series(
        "RRT oracle calls per case vs M",
        "M",
        "calls",
        "1 if the reachable share stays put",
        crm,
    ));
    // Grover.
    let mut tg = Vec::new();
    for &q in &cfg.grover_qubits {
        tick(&format!("Grover n = {q}"));
        let reps = if q >= 24 {
            3
        } else if q >= 20 {
            7
        } else {
            31
        };
        tg.push(GrowthPoint { x: (1u64 << q) as f64, y: grover_iterate(q, reps)? });
    }
    out.push(series(
        "Grover time per iterate vs N",
        "N",
        "seconds",
        "1 (one pass; slower per entry above the last-level cache)",
        tg,
    ));
    Ok(out)
}

/// The exponents as a text table.
pub fn table(series: &[Series]) -> String {
    let mut s = format!("{:<42} {:>9} {:>7}  {:<}\n", "series", "exponent", "R²", "points (x: y)");
    for x in series {
        let pts: Vec<String> = x.points.iter().map(|p| format!("{}: {:.3e}", p.x, p.y)).collect();
        s += &format!("{:<42} {:>9.3} {:>7.4}  {}\n", x.name, x.exponent, x.r2, pts.join(", "));
    }
    s
}

/// One log-log plot per series group (by x axis), into `dir`.
pub fn plot(series: &[Series], dir: &std::path::Path) -> Result<Vec<String>, GrowthError> {
    let mut written = Vec::new();
    let mut groups: Vec<(&str, &str, Vec<&Series>)> = Vec::new();
    for s in series {
        let key = (s.x_name.as_str(), s.y_name.as_str());
        match groups.iter_mut().find(|g| (g.0, g.1) == key) {
            Some(g) => g.2.push(s),
            None => groups.push((key.0, key.1, vec![s])),
        }
    }
    for (x_name, y_name, ss) in groups {
        let file = format!("growth-{}-{}.svg", x_name.to_lowercase(), y_name.to_lowercase());
        let pts: Vec<&GrowthPoint> =
            ss.iter().flat_map(|s| s.points.iter()).filter(|p| p.x > 0.0 && p.y > 0.0).collect();
        if pts.is_empty() {
            continue;
        }
        let (x0, x1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.x), b.max(p.x)));
        let (y0, y1) = pts.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.y), b.max(p.y)));
        write_svg(&dir.join(&file), (720, 440), |root| {
            let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
            let mut chart = ChartBuilder::on(root)
                .caption(format!("{y_name} against {x_name} (log-log)"), ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(72)
                .build_cartesian_2d((x0 / 1.5..x1 * 1.5).log_scale(), (y0 / 2.0..y1 * 2.0).log_scale())
                .map_err(e)?;
            chart.configure_mesh().x_desc(x_name).y_desc(y_name).draw().map_err(e)?;
            for (i, s) in ss.iter().enumerate() {
                let color = PALETTE[i % PALETTE.len()];
                let line: Vec<(f64, f64)> =
                    s.points.iter().filter(|p| p.y > 0.0).map(|p| (p.x, p.y)).collect();
                let label = format!("{} (exponent {:.2}, R² {:.3})", s.name, s.exponent, s.r2);
                draw_series(&mut chart, &line, &label, color, 3)?;
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
        })?;
        written.push(file);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_a_power_law() {
        let pts: Vec<GrowthPoint> = (1..8)
            .map(|i| GrowthPoint { x: f64::from(1 << i), y: 3.0 * f64::from(1 << i).powf(1.5) })
            .collect();
        let (b, r2) = fit(&pts);
        assert!((b - 1.5).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12, "{b} {r2}");
    }
}
