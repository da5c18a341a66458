//! When does q-RRT pay? RRT's oracle calls over q-RRT's against the measured reachable share
//! `p` (`qrrt figure advantage`), for several rules, on random lattices and real maps, with
//! the ideal curve.
//!
//! Classical RRT needs `1 / p` samples per node (one call each). Amplitude amplification finds
//! a reachable entry in about `pi/4 sqrt(1/p)` iterates plus one final check. So the best
//! q-RRT can hope for is the ratio `(1/p) / (pi/4 sqrt(1/p) + 1)`, which falls below 1 above
//! the break-even share [`breakeven`] (about 0.465). Above it, q-RRT cannot win.

use crate::io::maps::HostLattice;
use crate::jobs::experiment::{self, ExperimentConfig};
use crate::planning::QrrtRule;
use crate::stats::mean_se;
use plotters::prelude::*;
use serde::Serialize;

/// The rules the figure compares.
pub const RULES: [QrrtRule; 4] = [QrrtRule::Exact, QrrtRule::Bbht, QrrtRule::Adaptive, QrrtRule::Reference];

/// One point: a rule on a set of cases (a concentration, or a map).
#[derive(Debug, Clone, Serialize)]
pub struct AdvantagePoint {
    /// `r = 0.45` or a map name.
    pub source: String,
    /// Whether the cases were random lattices (else a real map).
    pub random: bool,
    /// The q-RRT rule.
    pub rule: &'static str,
    /// Mean realised reachable share of the rule's databases.
    pub p: f64,
    /// Mean q-RRT oracle calls.
    pub qrrt_calls: f64,
    /// Mean RRT oracle calls on the same cases.
    pub rrt_calls: f64,
    /// `rrt_calls / qrrt_calls`.
    pub ratio: f64,
}

/// The ideal advantage `(1/p) / (pi/4 sqrt(1/p) + 1)`.
pub fn ideal_ratio(p: f64) -> f64 {
    (1.0 / p) / (std::f64::consts::FRAC_PI_4 * (1.0 / p).sqrt() + 1.0)
}

/// The share where the ideal advantage is 1: `p = 1/u^2`, `u^2 - (pi/4) u - 1 = 0`.
pub fn breakeven() -> f64 {
    let a = std::f64::consts::FRAC_PI_4;
    let u = (a + (a * a + 4.0).sqrt()) / 2.0;
    1.0 / (u * u)
}

fn point(
    source: String,
    random: bool,
    rule: &'static str,
    calls: &[f64],
    shares: &[f64],
    rrt: &[f64],
) -> AdvantagePoint {
    let (q, _) = mean_se(calls);
    let (c, _) = mean_se(rrt);
    let shares: Vec<f64> = shares.iter().copied().filter(|v| v.is_finite()).collect();
    AdvantagePoint { source, random, rule, p: mean_se(&shares).0, qrrt_calls: q, rrt_calls: c, ratio: c / q }
}

/// Why the advantage figure failed.
#[derive(Debug, thiserror::Error)]
pub enum AdvantageError {
    /// Its experiments.
    #[error(transparent)]
    Experiment(#[from] experiment::ExperimentError),
    /// Its figure.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
}

/// Points on random `L x L` lattices at each concentration (`cfg.rules` are replaced by
/// [`RULES`]; RRT always runs).
pub fn random_points(
    cfg: &ExperimentConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<AdvantagePoint>, AdvantageError> {
    let cfg = ExperimentConfig { rules: RULES.to_vec(), rrt: true, ..cfg.clone() };
    let results = experiment::run(&cfg, tick)?;
    let mut out = Vec::new();
    for &r in &cfg.concentrations {
        let rrt: Vec<f64> = results
            .iter()
            .filter(|c| c.r == r && c.algorithm == "rrt")
            .map(|c| c.oracle_calls as f64)
            .collect();
        for rule in RULES {
            let sel: Vec<_> =
                results.iter().filter(|c| c.r == r && c.rule.as_deref() == Some(rule.name())).collect();
            let calls: Vec<f64> = sel.iter().map(|c| c.oracle_calls as f64).collect();
            let shares: Vec<f64> = sel.iter().map(|c| c.reachable_share).collect();
            out.push(point(format!("r = {r}"), true, rule.name(), &calls, &shares, &rrt));
        }
    }
    Ok(out)
}

/// Points on real maps (random starts in each map's largest component).
pub fn map_points(
    maps: &[(String, HostLattice)],
    cfg: &ExperimentConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<AdvantagePoint>, AdvantageError> {
    let cfg = ExperimentConfig { rules: RULES.to_vec(), rrt: true, ..cfg.clone() };
    let results = experiment::run_maps(maps, &cfg, tick)?;
    let mut out = Vec::new();
    for (name, _) in maps {
        let rrt: Vec<f64> = results
            .iter()
            .filter(|c| &c.map == name && c.series == experiment::series_label(None, None))
            .map(|c| c.oracle_calls as f64)
            .collect();
        for rule in RULES {
            let series = experiment::series_label(cfg.qubits.first().copied(), Some(rule.name()));
            let sel: Vec<_> = results.iter().filter(|c| &c.map == name && c.series == series).collect();
            let calls: Vec<f64> = sel.iter().map(|c| c.oracle_calls as f64).collect();
            let shares: Vec<f64> = sel.iter().map(|c| c.reachable_share).collect();
            out.push(point(
                name.trim_end_matches(".map").to_string(),
                false,
                rule.name(),
                &calls,
                &shares,
                &rrt,
            ));
        }
    }
    Ok(out)
}

/// The points as an aligned table.
pub fn table(points: &[AdvantagePoint]) -> String {
    let mut s = format!(
        "{:<18} {:<10} {:>9} {:>12} {:>12} {:>10} {:>10}\n",
        "cases", "rule", "share p", "q-RRT calls", "RRT calls", "RRT/q-RRT", "ideal"
    );
    for p in points {
        // An undefined value (no database, no call) prints as "-", never as NaN.
        let v = |x: f64, digits: usize| crate::stats::fixed_or(x, digits, "-");
        s.push_str(&format!(
            "{:<18} {:<10} {:>9} {:>12} {:>12} {:>10} {:>10}\n",
            p.source,
            p.rule,
            v(p.p, 4),
            v(p.qrrt_calls, 1),
            v(p.rrt_calls, 1),
            v(p.ratio, 2),
            v(ideal_ratio(p.p), 2)
        ));
    }
    s
}

/// The figure: the ratio against p on log axes, one colour per rule (circles: random lattices,
/// triangles: maps), the ideal curve, and the break-even share.
pub fn plot(points: &[AdvantagePoint], path: &std::path::Path) -> Result<(), AdvantageError> {
    let finite: Vec<&AdvantagePoint> = points
        .iter()
        .filter(|p| p.p.is_finite() && p.p > 0.0 && p.ratio.is_finite() && p.ratio > 0.0)
        .collect();
    let (pmin, pmax) = (1e-3f64, 1.0f64);
    let rmin = finite.iter().map(|p| p.ratio).fold(1.0f64, f64::min).min(0.1) * 0.8;
    let rmax = finite.iter().map(|p| p.ratio).fold(1.0f64, f64::max).max(ideal_ratio(pmin)) * 1.3;
    crate::io::plot::write_svg(path, (820, 520), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(
                "RRT calls / q-RRT calls against the reachable share (circles: random lattices, triangles: maps)",
                ("sans-serif", 15),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((pmin..pmax).log_scale(), (rmin..rmax).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("measured reachable share p of the databases")
            .y_desc("RRT calls / q-RRT calls")
            .draw()
            .map_err(e)?;
        let ideal: Vec<(f64, f64)> = (0..=200)
            .map(|i| pmin * (pmax / pmin).powf(i as f64 / 200.0))
            .map(|p| (p, ideal_ratio(p)))
            .collect();
        let black = RGBColor(40, 40, 40);
        chart
            .draw_series(LineSeries::new(ideal, black.stroke_width(2)))
            .map_err(e)?
            .label("ideal (1/p) / (pi/4 sqrt(1/p) + 1)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], black.stroke_width(2)));
        chart
            .draw_series(LineSeries::new(vec![(pmin, 1.0), (pmax, 1.0)], black.mix(0.4).stroke_width(1)))
            .map_err(e)?;
        let b = breakeven();
        chart
            .draw_series(DashedLineSeries::new(
                vec![(b, rmin), (b, rmax)],
                6,
                4,
                RGBColor(120, 120, 120).stroke_width(1),
            ))
            .map_err(e)?
            .label(format!("break-even p = {b:.3}"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(120, 120, 120).stroke_width(1))
            });
        let palette =
            [RGBColor(0, 137, 123), RGBColor(255, 143, 0), RGBColor(30, 136, 229), RGBColor(216, 27, 96)];
        for (rule, color) in RULES.iter().zip(palette) {
            let name = rule.name();
            let pts: Vec<(f64, f64, bool)> =
                finite.iter().filter(|p| p.rule == name).map(|p| (p.p, p.ratio, p.random)).collect();
            chart
                .draw_series(
                    pts.iter().filter(|p| p.2).map(|&(x, y, _)| Circle::new((x, y), 4, color.filled())),
                )
                .map_err(e)?
                .label(name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| !p.2)
                        .map(|&(x, y, _)| TriangleMarker::new((x, y), 6, color.stroke_width(2))),
                )
                .map_err(e)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.85))
            .draw()
            .map_err(e)?;
        Ok(())
    })?;
    Ok(())
}
