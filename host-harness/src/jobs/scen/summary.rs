//! `qrrt scen`'s summaries: the rows by planner and bucket, the text table, the CSV of every
//! run and the plots.

use super::ScenResult;
use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
use crate::stats::{mean_se, quartiles};
use plotters::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One planner on one bucket.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BucketRow {
    /// Planner name.
    pub planner: String,
    /// First bucket of the group (`u32::MAX` for the row over all buckets).
    pub bucket: u32,
    /// Last bucket of the group.
    pub bucket_end: u32,
    /// Runs.
    pub runs: usize,
    /// Solved runs.
    pub solved: usize,
    /// Mean oracle calls over all runs, and its standard error.
    pub mean_oracle_calls: f64,
    /// Standard error of `mean_oracle_calls`.
    pub se_oracle_calls: f64,
    /// Mean oracle calls over the solved runs.
    pub mean_oracle_calls_solved: f64,
    /// Mean path length over optimal (solved runs).
    pub mean_length_ratio: f64,
    /// Quartiles of the oracle calls over all runs: first, median, third.
    pub quartile_oracle_calls: Option<(f64, f64, f64)>,
    /// Median simplified length over optimal (solved runs with simplification).
    pub median_simplified_ratio: Option<f64>,
    /// Mean planning time in seconds.
    pub mean_time_s: f64,
}

/// Rows by planner and group of `width` buckets (`width = 1`: by bucket), plus one
/// `bucket = u32::MAX` row per planner over all buckets.
pub fn summarize(results: &[ScenResult], width: u32) -> Vec<BucketRow> {
    let width = width.max(1);
    let mut groups: BTreeMap<(String, u32), Vec<&ScenResult>> = BTreeMap::new();
    for r in results {
        groups.entry((r.planner.clone(), r.problem.bucket / width * width)).or_default().push(r);
        groups.entry((r.planner.clone(), u32::MAX)).or_default().push(r);
    }
    groups
        .into_iter()
        .map(|((planner, bucket), rs)| {
            let calls: Vec<f64> = rs.iter().map(|r| r.oracle_calls as f64).collect();
            let solved: Vec<&&ScenResult> = rs.iter().filter(|r| r.solved).collect();
            let (mean, se) = mean_se(&calls);
            // The mean alone (NaN when empty), as `mean_se` computes it.
            let mean_of = |v: Vec<f64>| mean_se(&v).0;
            BucketRow {
                planner,
                bucket,
                bucket_end: if bucket == u32::MAX { u32::MAX } else { bucket + width - 1 },
                runs: rs.len(),
                solved: solved.len(),
                mean_oracle_calls: mean,
                se_oracle_calls: se,
                mean_oracle_calls_solved: mean_of(solved.iter().map(|r| r.oracle_calls as f64).collect()),
                mean_length_ratio: mean_of(solved.iter().filter_map(|r| r.length_ratio).collect()),
                quartile_oracle_calls: quartiles(calls.clone()),
                median_simplified_ratio: quartiles(
                    solved.iter().filter_map(|r| r.simplified_ratio).collect(),
                )
                .map(|q| q.1),
                mean_time_s: mean_of(rs.iter().map(|r| r.time_s).collect()),
            }
        })
        .collect()
}

/// The summary as a text table: one block per planner, one line per bucket, then all; with
/// the mean planning time when `with_time` (the printed table; `summary.txt` leaves it out
/// so that it depends on the inputs and seed alone).
pub fn table(rows: &[BucketRow], with_time: bool) -> String {
    let mut out = format!(
        "{:<18} {:>6} {:>5} {:>8} {:>20} {:>24} {:>14} {:>11} {:>11}{}\n",
        "planner",
        "bucket",
        "runs",
        "solved",
        "oracle calls (SE)",
        "median calls (q1-q3)",
        "calls, solved",
        "len/optimal",
        "simplified",
        if with_time { format!(" {:>9}", "time ms") } else { String::new() }
    );
    // An undefined statistic (no solved run, one run) prints as "-", never as NaN.
    let num = |v: f64, digits: usize| if v.is_finite() { format!("{v:.digits$}") } else { "-".into() };
    for r in rows {
        let bucket = match (r.bucket, r.bucket_end) {
            (u32::MAX, _) => "all".to_string(),
            (a, b) if a == b => a.to_string(),
            (a, b) => format!("{a}-{b}"),
        };
        let quartiles =
            r.quartile_oracle_calls.map_or("-".into(), |(a, m, b)| format!("{m:.0} ({a:.0}-{b:.0})"));
        out += &format!(
            "{:<18} {:>6} {:>5} {:>7.1}% {:>11} ({:>6}) {:>24} {:>14} {:>11} {:>11}{}\n",
            r.planner,
            bucket,
            r.runs,
            100.0 * r.solved as f64 / r.runs.max(1) as f64,
            num(r.mean_oracle_calls, 0),
            num(r.se_oracle_calls, 0),
            quartiles,
            if r.solved == 0 { "none solved".to_string() } else { num(r.mean_oracle_calls_solved, 0) },
            num(r.mean_length_ratio, 3),
            r.median_simplified_ratio.map_or("-".into(), |v| num(v, 3)),
            if with_time { format!(" {:>9.1}", r.mean_time_s * 1e3) } else { String::new() }
        );
    }
    out
}

/// Every result as CSV, one line per (problem, planner); the times are in `timings.json`.
pub fn csv(results: &[ScenResult]) -> String {
    let mut out = String::from(
        "index,line,bucket,map,start_x,start_y,goal_x,goal_y,optimal,planner,seed,solved,status,oracle_calls,\
         oracle_evaluations,nodes,goal_attempts,path_length,length_ratio,infeasible_edges,simplified_length,\
         simplified_ratio,simplify_oracle_calls,run\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
    for r in results {
        let p = &r.problem;
        out += &format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            p.index,
            p.line,
            p.bucket,
            p.map,
            p.start.x,
            p.start.y,
            p.goal.x,
            p.goal.y,
            p.optimal,
            r.planner,
            r.seed,
            r.solved,
            r.status.as_str(),
            r.oracle_calls,
            r.oracle_evaluations,
            r.nodes,
            r.goal_attempts,
            opt(r.path_length),
            opt(r.length_ratio),
            r.infeasible_edges,
            opt(r.simplified_length),
            opt(r.simplified_ratio),
            r.simplify_oracle_calls,
            r.run
        );
    }
    out
}

/// Draw one per-bucket figure: one line per planner.
pub fn plot(
    rows: &[BucketRow],
    path: &Path,
    title: &str,
    y_desc: &str,
    log: bool,
    value: fn(&BucketRow) -> f64,
) -> Result<(), crate::io::plot::PlotError> {
    let pts: Vec<&BucketRow> = rows.iter().filter(|r| r.bucket != u32::MAX).collect();
    let (bmin, bmax) = pts.iter().fold((u32::MAX, 0), |(a, b), r| (a.min(r.bucket), b.max(r.bucket)));
    let x_range = f64::from(bmin.min(bmax)) - 0.5..f64::from(bmax) + 0.5;
    let values: Vec<f64> = pts.iter().map(|r| value(r)).filter(|v| v.is_finite() && *v > 0.0).collect();
    let hi = values.iter().cloned().fold(1.0f64, f64::max);
    let lo = values.iter().cloned().fold(hi, f64::min);
    let mut names: Vec<&str> = pts.iter().map(|r| r.planner.as_str()).collect();
    names.sort();
    names.dedup();
    write_svg(path, (760, 440), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut builder = ChartBuilder::on(root);
        builder.caption(title, ("sans-serif", 20)).margin(12).x_label_area_size(36).y_label_area_size(64);
        if log {
            let lo = 10f64.powf(lo.log10().floor());
            let hi = 10f64.powf(hi.log10().ceil()).max(lo * 10.0);
            let mut chart = builder.build_cartesian_2d(x_range.clone(), (lo..hi).log_scale()).map_err(e)?;
            draw_lines(&mut chart, y_desc, &pts, &names, log, value, SeriesLabelPosition::UpperLeft)
        } else {
            let mut chart = builder.build_cartesian_2d(x_range.clone(), 0.0..(hi * 1.05)).map_err(e)?;
            draw_lines(&mut chart, y_desc, &pts, &names, log, value, SeriesLabelPosition::LowerLeft)
        }
    })?;
    Ok(())
}

/// The bucket axis and grid, one line per planner with its points, and the legend.
#[allow(clippy::too_many_arguments)]
fn draw_lines<'a, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    y_desc: &str,
    pts: &[&BucketRow],
    names: &[&str],
    log: bool,
    value: fn(&BucketRow) -> f64,
    legend: SeriesLabelPosition,
) -> Result<(), crate::io::plot::PlotError>
where
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc("bucket (optimal length / 4)")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_desc(y_desc)
        .draw()?;
    for (i, name) in names.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let line: Vec<(f64, f64)> = pts
            .iter()
            .filter(|r| r.planner == *name)
            .map(|r| (f64::from(r.bucket), value(r)))
            .filter(|p| p.1.is_finite() && (!log || p.1 > 0.0))
            .collect();
        draw_series(chart, &line, name, color, 3)?;
    }
    draw_legend(chart, legend)
}
