//! Pq-RRT's worker odds (Lathrop, Boardman and Martinez 2024): `P` workers each
//! measure the same amplified database once. The kernel's formulas
//! ([`qrrt_kernel::theory::workers`]: any, all, and the expected number of distinct
//! solutions, with and without oracle errors) against a simulation: the kernel's register
//! amplified once, then `P` Born-rule shots per trial from it.

use super::{Check, ReportError};
use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
use crate::jobs::experiment::case_seed;
use crate::stats::mean_se;
use plotters::prelude::*;
use qrrt_kernel::quantum::{words_for, Amp, BornSampler, MarkedSet, StateVector};
use qrrt_kernel::theory::workers::{worker_odds, SharedDatabase, WorkerOdds};
use qrrt_kernel::{theory, Rng};
use rayon::prelude::*;
use serde::Serialize;

/// Database qubits of every case (the paper's `n = 9`).
pub const QUBITS: u32 = 9;
/// Worker counts tried.
pub const WORKERS: [u32; 5] = [1, 2, 4, 8, 16];

/// One database of the grid: its tags and what it is called in the figure.
#[derive(Debug, Clone, Copy)]
pub struct Case {
    /// Figure label.
    pub name: &'static str,
    /// The tags.
    pub db: SharedDatabase,
}

const fn case(name: &'static str, t: u32, f: u32, g: u32) -> Case {
    Case {
        name,
        db: SharedDatabase {
            entries: 1 << QUBITS,
            tagged_solutions: t,
            false_positives: f,
            false_negatives: g,
        },
    }
}

/// The shares tried: one solution, a few, a tenth of the database, and two imperfect oracles
/// (false positives that take amplified share, false negatives found only unamplified).
pub const CASES: [Case; 6] = [
    case("m = 1", 1, 0, 0),
    case("m = 4", 4, 0, 0),
    case("m = 16", 16, 0, 0),
    case("m = 51 (a tenth)", 51, 0, 0),
    case("t = 4, f = 4 false positives", 4, 4, 0),
    case("t = 6, g = 2 false negatives", 6, 0, 2),
];

/// One (case, `P`) point: the formulas and the simulation.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Case label.
    pub case: &'static str,
    /// Workers.
    pub workers: u32,
    /// Iterates: Eq. (imax) for the tagged count.
    pub k: u32,
    /// Trials (databases amplified, `P` shots each).
    pub trials: usize,
    /// Simulated `P(any)`, `P(all)` and distinct solutions, each with its SE.
    pub sim: [(f64, f64); 3],
    /// The formulas' `P(any)`, `P(all)` and expected distinct solutions.
    pub formula: [f64; 3],
}

/// Trials per point.
pub fn trials(cfg: &super::ReportConfig) -> usize {
    cfg.scale.pick(100_000, 5_000)
}

/// Progress units: points.
pub fn units(_cfg: &super::ReportConfig) -> u64 {
    (CASES.len() * WORKERS.len()) as u64
}

/// Simulate `trials` rounds of `workers` shots on `db` after `k` iterates: the tagged
/// entries come first (solutions, then false positives), then the untagged solutions.
/// Returns the per-trial any, all and distinct-solution counts.
pub fn simulate(
    db: &SharedDatabase,
    k: u32,
    workers: u32,
    trials: usize,
    rng: &mut Rng,
) -> Result<[Vec<f64>; 3], ReportError> {
    let n = db.entries as usize;
    let (t, f, g) = (db.tagged_solutions as usize, db.false_positives as usize, db.false_negatives as usize);
    let mut words = vec![0u32; words_for(n)];
    let mut tags = MarkedSet::new(&mut words, n)?;
    for i in 0..t + f {
        tags.insert(i)?;
    }
    let solution = |i: usize| i < t || (t + f..t + f + g).contains(&i);
    let mut buf = vec![Amp::new(0.0, 0.0); n];
    let mut state = StateVector::new(&mut buf, n.trailing_zeros())?;
    state.uniform();
    state.grover(&tags, k)?;
    let mut cum = vec![0.0f64; n];
    let sampler = BornSampler::new(&state, &mut cum)?;
    let mut out = [Vec::with_capacity(trials), Vec::with_capacity(trials), Vec::with_capacity(trials)];
    let mut found = Vec::with_capacity(workers as usize);
    for _ in 0..trials {
        found.clear();
        for _ in 0..workers {
            let i = sampler.sample(rng);
            if solution(i) && !found.contains(&i) {
                found.push(i);
            }
        }
        let [any, all, distinct] = &mut out;
        any.push(f64::from(u8::from(!found.is_empty())));
        all.push(f64::from(u8::from(found.len() == t + g)));
        distinct.push(found.len() as f64);
    }
    Ok(out)
}

/// The iterates of a case: Eq. (imax) for its tagged count.
fn iterates(db: &SharedDatabase) -> Result<u32, ReportError> {
    let tagged = db.tagged_solutions + db.false_positives;
    Ok(if tagged == 0 { 0 } else { theory::i_max(db.entries as f32, tagged as f32)? })
}

/// Every point, in (case, workers) order.
pub fn measure(trials: usize, seed: u64, tick: &(dyn Fn() + Sync)) -> Result<Vec<Row>, ReportError> {
    let grid: Vec<(usize, usize)> =
        (0..CASES.len()).flat_map(|c| (0..WORKERS.len()).map(move |w| (c, w))).collect();
    grid.par_iter()
        .map(|&(ci, wi)| {
            let (c, workers) = (CASES[ci], WORKERS[wi]);
            let k = iterates(&c.db)?;
            let mut rng = Rng::seed_from_u64(case_seed(seed, ci, wi));
            let sim = simulate(&c.db, k, workers, trials, &mut rng)?;
            let WorkerOdds { any, all, expected_distinct, .. } = worker_odds(&c.db, k, workers)?;
            tick();
            Ok(Row {
                case: c.name,
                workers,
                k,
                trials,
                sim: [mean_se(&sim[0]), mean_se(&sim[1]), mean_se(&sim[2])],
                formula: [f64::from(any), f64::from(all), f64::from(expected_distinct)],
            })
        })
        .collect()
}

/// The checks of one point: each quantity within 3 SE of the simulation. A probability's SE
/// is the larger of the sample's and the binomial SE at the formula's value (a rare event
/// the trials never saw has a sample SE of 0).
fn checks(r: &Row) -> Vec<Check> {
    let names = ["P(any)", "P(all)", "E(distinct)"];
    (0..3)
        .map(|q| {
            let (mean, se) = r.sim[q];
            let p = r.formula[q];
            let binomial = if q < 2 { (p * (1.0 - p) / r.trials as f64).sqrt() } else { 0.0 };
            let tol = 3.0 * se.max(binomial) + 1e-6;
            Check::new(
                &format!("Pq-RRT {} of {} workers, {} (k = {})", names[q], r.workers, r.case, r.k),
                p,
                mean,
                tol,
                "3 SE of the simulation",
            )
        })
        .collect()
}

/// The figure group.
pub fn run(
    cfg: &super::ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<super::Entry, ReportError> {
    let trials = trials(cfg);
    let rows = measure(trials, cfg.seed, tick)?;
    write_svg(&out.join("workers.svg"), (760, 560), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let top = rows.iter().map(|r| r.formula[2].max(r.sim[2].0)).fold(1.0, f64::max) * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption("Pq-RRT: distinct solutions found by P workers on one database", ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..17.0, 0.0..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("workers P")
            .y_desc("distinct solutions (line: formula; dots: simulation +- 1.96 SE)")
            .draw()
            .map_err(e)?;
        for (ci, c) in CASES.iter().enumerate() {
            let color = PALETTE[ci % PALETTE.len()];
            let mine: Vec<&Row> = rows.iter().filter(|r| r.case == c.name).collect();
            let line: Vec<(f64, f64)> = mine.iter().map(|r| (f64::from(r.workers), r.formula[2])).collect();
            draw_series(&mut chart, &line, c.name, color, 0)?;
            chart
                .draw_series(mine.iter().map(|r| {
                    let (m, se) = r.sim[2];
                    let x = f64::from(r.workers);
                    ErrorBar::new_vertical(x, m - 1.96 * se, m, m + 1.96 * se, color.stroke_width(1), 6)
                }))
                .map_err(e)?;
            chart
                .draw_series(
                    mine.iter().map(|r| Circle::new((f64::from(r.workers), r.sim[2].0), 3, color.filled())),
                )
                .map_err(e)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })?;
    let mut csv = String::from(
        "case,workers,k,trials,any,any_se,any_formula,all,all_se,all_formula,distinct,distinct_se,distinct_formula\n",
    );
    for r in &rows {
        csv += &format!("\"{}\",{},{},{}", r.case, r.workers, r.k, r.trials);
        for q in 0..3 {
            csv += &format!(",{:.5},{:.5},{:.5}", r.sim[q].0, r.sim[q].1, r.formula[q]);
        }
        csv += "\n";
    }
    crate::io::output::write_atomic(&out.join("workers.csv"), csv.as_bytes())?;
    let checks: Vec<Check> = rows.iter().flat_map(checks).collect();
    let passed = checks.iter().filter(|c| c.pass).count();
    Ok(super::Entry {
        figure: "Pq-RRT (follow-up paper)".into(),
        title: "Parallel workers on one shared database".into(),
        files: vec!["workers.svg".into()],
        settings: format!(
            "N = 512, k = Eq. (imax) for the tagged count, P in {WORKERS:?}, {trials} trials per point, 6 databases; \
             every point in workers.csv"
        ),
        paper: "the probabilities that P workers find any and all solutions of a shared database, \
                with and without reachability errors (its body was not readable here: the formulas are \
                the standard derivations, book chapter \"Parallel workers\")"
            .into(),
        ours: format!("{passed} of {} formula values within 3 SE of the simulation", checks.len()),
        difference: "none expected: the formulas are exact for independent shots of one amplified register".into(),
        checks,
    })
}
