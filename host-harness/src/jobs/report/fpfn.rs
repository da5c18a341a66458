//! Fig. falseposfalseneg and Proposition 1: an oracle that tags a good entry bad with
//! probability `v` and a bad entry good with probability `q`, a database optimally amplified
//! for the tagged count, one measurement; how often the measured entry is truly good,
//! against Eq. (probEbar).
//!
//! Eq. (probEbar), `P(G) = (-1 + q + v) P(E) + 1 - q`, comes from its proof's Eq. (propproof):
//! of the tagged-good entries a share `q` is bad, of the tagged-bad a share `v` is good. The
//! proposition's statement instead calls `q` and `v` the chances that a state is tagged
//! wrongly. Both readings are computed: with per-state rates (the statement) and with the
//! realised shares of the tagged sets (the proof).

use super::ReportError;
use crate::io::plot::{draw_legend, write_svg, PALETTE};
use crate::jobs::experiment::case_seed;
use crate::stats::mean_se;
use plotters::prelude::*;
use qrrt_kernel::quantum::{words_for, Amp, MarkedSet, StateVector};
use qrrt_kernel::{theory, Rng};
use rayon::prelude::*;
use serde::Serialize;

/// False-positive rates of the grid.
pub const Q: [f64; 5] = [0.0, 0.02, 0.05, 0.1, 0.2];
/// False-negative rates of the grid.
pub const V: [f64; 4] = [0.0, 0.1, 0.25, 0.5];
/// Database qubits.
pub const QUBITS: u32 = 9;
/// Truly good entries of each database (a tenth of 512).
pub const GOOD: usize = 51;

/// One grid point.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// Per-state false-positive rate.
    pub q: f64,
    /// Per-state false-negative rate.
    pub v: f64,
    /// Databases simulated.
    pub trials: usize,
    /// Share of measurements that were truly good.
    pub measured: f64,
    /// Its standard error.
    pub se: f64,
    /// Eq. (probEbar) with `q`, `v` as per-state rates, mean over the trials.
    pub predicted_statement: f64,
    /// Eq. (probEbar) with the tagged sets' realised impurities, mean over the trials.
    pub predicted_proof: f64,
}

/// Trials per grid point.
pub fn trials(cfg: &super::ReportConfig) -> usize {
    cfg.scale.pick(4000, 400)
}

/// Progress units: grid points.
pub fn units(_cfg: &super::ReportConfig) -> u64 {
    (Q.len() * V.len()) as u64
}

/// One database: `(truly good measured, statement prediction, proof prediction)`.
fn trial(q: f64, v: f64, rng: &mut Rng) -> Result<(bool, f64, f64), ReportError> {
    let n = 1usize << QUBITS;
    // GOOD distinct good entries (Floyd), then the oracle's tags.
    let mut good = vec![false; n];
    for j in (n - GOOD)..n {
        let t = rng.below(j as u64 + 1)? as usize;
        let pick = if good[t] { j } else { t };
        good[pick] = true;
    }
    let mut words = vec![0u32; words_for(n)];
    let mut tags = MarkedSet::new(&mut words, n)?;
    let (mut tagged_bad_entries, mut untagged_good_entries) = (0usize, 0usize);
    for (i, &g) in good.iter().enumerate() {
        let tag = if g { !rng.chance(v as f32) } else { rng.chance(q as f32) };
        if tag {
            tags.insert(i)?;
            tagged_bad_entries += usize::from(!g);
        } else {
            untagged_good_entries += usize::from(g);
        }
    }
    let m = tags.count();
    let k = if m == 0 { 0 } else { theory::i_max(n as f32, m as f32)? };
    let mut buf = vec![Amp::new(0.0, 0.0); n];
    let mut state = StateVector::new(&mut buf, QUBITS)?;
    state.uniform();
    state.grover(&tags, k)?;
    let i = state.measure(rng)?;
    let hit = good.get(i).copied().unwrap_or(false);
    // P(E), the chance of measuring an untagged entry, at the integer k applied: 1 -
    // sin^2((2k + 1) theta) (Eq. ThmPE is this at the real-valued optimum, which the floor in
    // Eq. imax misses by up to a third of an iterate when m/N is large).
    let p_e = if m == 0 { 1.0 } else { 1.0 - f64::from(theory::success_probability(n as f32, m as f32, k)?) };
    let eq = |q: f64, v: f64| (-1.0 + q + v) * p_e + 1.0 - q;
    let q_real = if m == 0 { 0.0 } else { tagged_bad_entries as f64 / m as f64 };
    let v_real = if m == n { 0.0 } else { untagged_good_entries as f64 / (n - m) as f64 };
    Ok((hit, eq(q, v), eq(q_real, v_real)))
}

/// Every grid point, `trials` databases each; `tick` once per point.
pub fn measure(trials: usize, seed: u64, tick: &(dyn Fn() + Sync)) -> Result<Vec<Point>, ReportError> {
    let grid: Vec<(f64, f64)> = Q.iter().flat_map(|&q| V.iter().map(move |&v| (q, v))).collect();
    grid.par_iter()
        .enumerate()
        .map(|(gi, &(q, v))| {
            let mut rng = Rng::seed_from_u64(case_seed(seed, gi, 0));
            let (mut hits, mut stmt, mut proof) = (Vec::new(), Vec::new(), Vec::new());
            for _ in 0..trials {
                let (h, a, b) = trial(q, v, &mut rng)?;
                hits.push(f64::from(u8::from(h)));
                stmt.push(a);
                proof.push(b);
            }
            tick();
            let (measured, se) = mean_se(&hits);
            Ok(Point {
                q,
                v,
                trials,
                measured,
                se,
                predicted_statement: mean_se(&stmt).0,
                predicted_proof: mean_se(&proof).0,
            })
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
    let points = measure(trials, cfg.seed, tick)?;
    write_svg(&out.join("falseposfalseneg.svg"), (720, 560), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Proposition 1: measured P(G) against Eq. probEbar, 20 (q, v) points",
                ("sans-serif", 16),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..1.02, 0.0..1.02)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("predicted P(G)")
            .y_desc("measured P(G) (+- 1.96 SE)")
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(vec![(0.0, 0.0), (1.02, 1.02)], BLACK.stroke_width(1)))
            .map_err(e)?;
        for (ci, (label, pick)) in [
            (
                "q, v as the tagged sets' impurity (the proof)",
                (|p: &Point| p.predicted_proof) as fn(&Point) -> f64,
            ),
            ("q, v as per-state error rates (the statement)", |p: &Point| p.predicted_statement),
        ]
        .into_iter()
        .enumerate()
        {
            let c = PALETTE[ci];
            chart
                .draw_series(points.iter().map(|p| Circle::new((pick(p), p.measured), 4, c.filled())))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
            chart
                .draw_series(points.iter().map(|p| {
                    let h = 1.96 * p.se;
                    ErrorBar::new_vertical(
                        pick(p),
                        p.measured - h,
                        p.measured,
                        p.measured + h,
                        c.stroke_width(1),
                        5,
                    )
                }))
                .map_err(e)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })?;
    let mut csv = String::from("q,v,trials,measured,se,predicted_statement,predicted_proof\n");
    for p in &points {
        csv += &format!(
            "{},{},{},{:.5},{:.5},{:.5},{:.5}\n",
            p.q, p.v, p.trials, p.measured, p.se, p.predicted_statement, p.predicted_proof
        );
    }
    crate::io::output::write_atomic(&out.join("falseposfalseneg.csv"), csv.as_bytes())?;
    // In units of the binomial SE at the predicted value (the measured SE is 0 at P = 1).
    let z = |pick: fn(&Point) -> f64| {
        points
            .iter()
            .map(|p| {
                let e = pick(p).clamp(0.0, 1.0);
                let se = (e * (1.0 - e) / p.trials as f64).sqrt().max(0.5 / p.trials as f64);
                (p.measured - pick(p)).abs() / se
            })
            .fold(0.0f64, f64::max)
    };
    let gap =
        |pick: fn(&Point) -> f64| points.iter().map(|p| (p.measured - pick(p)).abs()).fold(0.0f64, f64::max);
    let (z_proof, z_stmt) = (z(|p| p.predicted_proof), z(|p| p.predicted_statement));
    let (g_proof, g_stmt) = (gap(|p| p.predicted_proof), gap(|p| p.predicted_statement));
    let worst = points
        .iter()
        .max_by(|a, b| {
            (a.measured - a.predicted_statement).abs().total_cmp(&(b.measured - b.predicted_statement).abs())
        })
        .ok_or(ReportError::Missing("grid points"))?;
    Ok(super::Entry {
        figure: "fig:falseposfalseneg, prop:fpfnerror".into(),
        title: "False positives and false negatives of the oracle (Proposition 1)".into(),
        files: vec!["falseposfalseneg.svg".into()],
        settings: format!(
            "2^{QUBITS} entries, {GOOD} truly good (a share of 0.1); q in {Q:?}, v in {V:?}; the kernel's state vector \
             amplified floor(pi/4 sqrt(N/m)) times for the tagged count m, one Born measurement; {trials} databases per \
             point; P(E) in Eq. probEbar is the untagged share measured at that integer k. Values in \
             `falseposfalseneg.csv`."
        ),
        paper: "No numbers: Eq. probEbar, P(G) = (-1 + q + v) P(E) + 1 - q, with P(E) from Eq. ThmPE.".into(),
        ours: format!(
            "With q and v read as the proof uses them (the bad share of the tagged-good set, the good share of the \
             tagged-bad set) Eq. probEbar agrees at every point: largest gap {g_proof:.4}, at most {z_proof:.1} SE. With q and v \
             read as per-state error rates, as the statement words them, it misses by up to {g_stmt:.3} ({z_stmt:.1} SE): at \
             q = {}, v = {} it predicts {:.3} and we measure {:.3} +- {:.3}.",
            worst.q, worst.v, worst.predicted_statement, worst.measured, worst.se
        ),
        difference: match (z_proof <= 3.0, z_stmt > 3.0) {
            (true, true) => format!(
                "The proposition holds for the shares inside the tagged sets (at most {z_proof:.1} SE off), not for \
                 per-state rates ({z_stmt:.1} SE off): with few good entries even a small per-state q makes most \
                 tagged-good entries bad. The statement should define q and v as conditional on the tag."
            ),
            (proof, statement) => format!(
                "As the proof reads q and v, Eq. probEbar is {} ({z_proof:.1} SE at worst); as the statement reads them, it \
                 is {} ({z_stmt:.1} SE).",
                if proof { "within 3 SE" } else { "off by more than 3 SE" },
                if statement { "off by more than 3 SE" } else { "within 3 SE" }
            ),
        },
        checks: vec![
            super::Check::new(
                "Eq. probEbar, q and v as the tagged sets' impurities (the proof): largest |z| over the grid",
                0.0,
                z_proof,
                3.0,
                "3 binomial SE of the measured share at each point",
            ),
            super::Check::refutes(
                "Eq. probEbar, q and v as per-state error rates (the statement): largest |z| over the grid",
                0.0,
                z_stmt,
                3.0,
                "3 binomial SE of the measured share at each point",
            ),
        ],
    })
}
