//! When the goal-directed quantum planners pay: per scenario set, each quantum
//! planner's oracle calls over those of the best classical planner with the same oracle
//! (RRT-Connect, qrrt's own or OMPL's, whichever has the lower median), problem by problem,
//! against the realised share of its amplified search, with the ideal curve of SPEC 6's
//! accounting.
//!
//! The ideal curve: a bridge, a point reachable from the start tree (share `p_A`) that also
//! reaches the goal tree (share `p` of all draws), costs a classical planner about
//! `1 / p` draws with `1 + p_A` queries each (the second query only when the first passes),
//! `(1 + p_A) / p` calls; amplified it costs `2 (pi/4 sqrt(1/p) + 1)` calls (iterates and the
//! check at 2 calls each). Their ratio is `2 (pi/4 sqrt(1/p) + 1) p / (1 + p_A)`.

use crate::io::plot::{draw_legend, write_svg, PALETTE};
use crate::jobs::scen::ScenResult;
use crate::stats;

/// The median, `None` when empty.
fn median(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| stats::median(v.to_vec()))
}
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// One classical run from OMPL's side (a line of `bench/ompl/ompl_scen.py`'s JSON output).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct OmplRun {
    /// Problem index in the scenario file.
    pub index: usize,
    /// OMPL's planner name (`RRTConnect`, ...).
    pub planner: String,
    /// Whether it solved the problem.
    pub solved: bool,
    /// Planning checks (simplification excluded).
    pub checks: u64,
}

/// Why the goal-advantage figure failed.
#[derive(Debug, thiserror::Error)]
pub enum GoalAdvantageError {
    /// A log could not be read.
    #[error("cannot read {}: {source}", .path.display())]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A log line is not the JSON it should be.
    #[error("{}: line {line}: {source}", .path.display())]
    Json {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based line.
        line: usize,
        /// Why.
        source: serde_json::Error,
    },
    /// A set whose runs do not fit (the message says how).
    #[error("set {set}: {problem}")]
    Set {
        /// The set's name.
        set: String,
        /// What does not fit.
        problem: String,
    },
    /// Its figure.
    #[error(transparent)]
    Plot(#[from] crate::io::plot::PlotError),
}

/// Read the OMPL runs of a JSON-lines file (lines that are not JSON objects are skipped).
pub fn read_ompl(path: &Path) -> Result<Vec<OmplRun>, GoalAdvantageError> {
    let text = std::fs::read_to_string(path)
        .map_err(|source| GoalAdvantageError::Read { path: path.into(), source })?;
    let mut runs = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| l.starts_with('{')) {
        runs.push(serde_json::from_str(line).map_err(|source| GoalAdvantageError::Json {
            path: path.into(),
            line: i + 1,
            source,
        })?);
    }
    Ok(runs)
}

/// The ideal ratio of amplified to classical calls for a bridge of share `p`, with a share
/// `p_a` reachable from the start tree: `pi/4 sqrt(1/p)` iterates at 3 calls and a check of
/// both queries (SPEC 6) against `1 / p` classical draws at `1 + p_a` calls each (the second
/// query is asked only when the first passes).
pub fn ideal_ratio(p: f64, p_a: f64) -> f64 {
    (3.0 * std::f64::consts::FRAC_PI_4 * (1.0 / p).sqrt() + 2.0) * p / (1.0 + p_a)
}

/// One quantum run against the baseline on the same problem.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalPoint {
    /// Quantum planner.
    pub planner: String,
    /// Problem index.
    pub index: usize,
    /// Realised share of its amplified search (bridge rounds for q-RRT-Connect, its rounds for
    /// goal-biased q-RRT).
    pub share: f64,
    /// Its planning calls over the baseline's (median over runs on the problem).
    pub ratio: f64,
}

/// One quantum planner on one set.
#[derive(Debug, Clone, PartialEq)]
pub struct SetRow {
    /// Set name.
    pub set: String,
    /// Quantum planner.
    pub planner: String,
    /// The baseline (`qrrt rrt-connect` or `OMPL RRTConnect`).
    pub baseline: String,
    /// Problems compared.
    pub problems: usize,
    /// Solved runs of the quantum planner and of the baseline, and their runs.
    pub solved: (usize, usize, usize, usize),
    /// Median planning calls of the quantum planner.
    pub median_calls: f64,
    /// Median planning checks of the baseline.
    pub median_baseline: f64,
    /// Median realised share of the amplified search.
    pub median_share: f64,
    /// Median share of the start tree's grow rounds (`p_A`).
    pub median_start_share: f64,
}

/// Planning calls of a qrrt run (simplification excluded).
fn planning_calls(r: &ScenResult) -> u64 {
    r.oracle_calls - r.simplify_oracle_calls
}

/// The points and rows of one set: `results` of `qrrt scen` (with `rrt-connect` and at least
/// one quantum goal planner), and optionally OMPL's runs of the same problems.
pub fn set_points(
    set: &str,
    results: &[ScenResult],
    ompl: &[OmplRun],
) -> Result<(Vec<GoalPoint>, Vec<SetRow>), GoalAdvantageError> {
    // Baselines: problem -> (planning checks, solved) of each run.
    let mut ours: BTreeMap<usize, Vec<(f64, bool)>> = BTreeMap::new();
    for r in results.iter().filter(|r| r.planner == "rrt-connect") {
        ours.entry(r.problem.index).or_default().push((planning_calls(r) as f64, r.solved));
    }
    let mut theirs: BTreeMap<usize, Vec<(f64, bool)>> = BTreeMap::new();
    for r in ompl.iter().filter(|r| r.planner == "RRTConnect") {
        theirs.entry(r.index).or_default().push((r.checks as f64, r.solved));
    }
    // The baseline's median over the problems the quantum planners ran.
    let quantum: std::collections::BTreeSet<usize> = results
        .iter()
        .filter(|r| r.planner.starts_with("qrrt-connect") || r.planner.starts_with("qrrt-goal"))
        .map(|r| r.problem.index)
        .collect();
    let med_of = |m: &BTreeMap<usize, Vec<(f64, bool)>>| {
        let v: Vec<f64> =
            m.iter().filter(|(i, _)| quantum.contains(i)).flat_map(|(_, v)| v.iter().map(|x| x.0)).collect();
        median(&v)
    };
    let (base_name, base) = match (med_of(&ours), med_of(&theirs)) {
        (Some(a), Some(b)) if b < a => ("OMPL RRTConnect", &theirs),
        (Some(_), _) => ("qrrt rrt-connect", &ours),
        (None, Some(_)) => ("OMPL RRTConnect", &theirs),
        (None, None) => {
            return Err(GoalAdvantageError::Set {
                set: set.to_string(),
                problem: "no RRT-Connect runs (qrrt's rrt-connect or OMPL's RRTConnect) on the quantum planners' problems"
                    .into(),
            })
        }
    };
    let mut by_planner: BTreeMap<&str, Vec<&ScenResult>> = BTreeMap::new();
    for r in
        results.iter().filter(|r| r.planner.starts_with("qrrt-connect") || r.planner.starts_with("qrrt-goal"))
    {
        by_planner.entry(&r.planner).or_default().push(r);
    }
    if by_planner.is_empty() {
        return Err(GoalAdvantageError::Set {
            set: set.to_string(),
            problem: "no qrrt-connect or qrrt-goal runs".into(),
        });
    }
    let (mut points, mut rows) = (Vec::new(), Vec::new());
    for (planner, runs) in by_planner {
        let kind = if planner.starts_with("qrrt-connect") { "bridge" } else { "grow_start" };
        let mut per_problem: BTreeMap<usize, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
        let (mut calls, mut shares, mut start_shares, mut solved) = (Vec::new(), Vec::new(), Vec::new(), 0);
        for r in &runs {
            let share = r.shares.as_ref().and_then(|s| s.get(kind)).copied();
            let e = per_problem.entry(r.problem.index).or_default();
            e.0.push(planning_calls(r) as f64);
            if let Some(s) = share {
                e.1.push(s);
                shares.push(s);
            }
            if let Some(s) = r.shares.as_ref().and_then(|s| s.get("grow_start")) {
                start_shares.push(*s);
            }
            calls.push(planning_calls(r) as f64);
            solved += usize::from(r.solved);
        }
        let (mut compared, mut base_all, mut base_runs, mut base_solved) = (0, Vec::new(), 0, 0);
        for (index, (c, s)) in &per_problem {
            let Some(b) = base.get(index) else { continue };
            base_all.extend(b.iter().map(|x| x.0));
            base_runs += b.len();
            base_solved += b.iter().filter(|x| x.1).count();
            let b: Vec<f64> = b.iter().map(|x| x.0).collect();
            let (Some(b), Some(c), Some(s)) = (median(&b), median(c), median(s)) else {
                continue;
            };
            compared += 1;
            if b > 0.0 && s > 0.0 {
                points.push(GoalPoint {
                    planner: planner.to_string(),
                    index: *index,
                    share: s,
                    ratio: c.max(1.0) / b,
                });
            }
        }
        rows.push(SetRow {
            set: set.to_string(),
            planner: planner.to_string(),
            baseline: base_name.to_string(),
            problems: compared,
            solved: (solved, runs.len(), base_solved, base_runs),
            median_calls: median(&calls).unwrap_or(f64::NAN),
            median_baseline: median(&base_all).unwrap_or(f64::NAN),
            median_share: median(&shares).unwrap_or(f64::NAN),
            median_start_share: median(&start_shares).unwrap_or(f64::NAN),
        });
    }
    Ok((points, rows))
}

/// The rows as a Markdown table.
pub fn table(rows: &[SetRow]) -> String {
    let mut s = String::from(
        "| set | quantum planner | solved | median calls | baseline | solved | median checks | ratio of medians | median share | ideal ratio at it |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    // A share of 0 (no bridge round held a marked entry: a direct connection ended most runs)
    // has no ideal ratio; a value that is not a number is written "-", never NaN.
    let num = |v: f64, f: &dyn Fn(f64) -> String| if v.is_finite() { f(v) } else { "-".to_string() };
    for r in rows {
        let p_a = if r.median_start_share.is_finite() { r.median_start_share } else { 0.0 };
        let ideal = if r.median_share > 0.0 { ideal_ratio(r.median_share, p_a) } else { f64::NAN };
        s.push_str(&format!(
            "| {} | {} | {}/{} | {:.0} | {} | {}/{} | {:.0} | {} | {} | {} |\n",
            r.set,
            r.planner,
            r.solved.0,
            r.solved.1,
            r.median_calls,
            r.baseline,
            r.solved.2,
            r.solved.3,
            r.median_baseline,
            num(r.median_calls / r.median_baseline, &|v| format!("{v:.2}")),
            num(r.median_share, &|v| if v == 0.0 { "0".into() } else { format!("{v:.2e}") }),
            num(ideal, &|v| format!("{v:.2}")),
        ));
    }
    s
}

/// Plot one set's points (log-log) with the ideal curve at the set's median `p_A` and the
/// break-even line.
pub fn plot(set: &str, points: &[GoalPoint], rows: &[SetRow], path: &Path) -> Result<(), GoalAdvantageError> {
    let p_a = rows
        .iter()
        .find(|r| r.planner.starts_with("qrrt-connect"))
        .map(|r| r.median_start_share)
        .filter(|p| p.is_finite())
        .unwrap_or(0.0);
    let baseline = rows.first().map(|r| r.baseline.clone()).unwrap_or_default();
    let (x0, x1) = (1e-5f64, 1.0f64);
    let (y0, y1) = (1e-2f64, 1e2f64);
    let clamp = |v: f64, lo: f64, hi: f64| v.clamp(lo, hi);
    write_svg(path, (900, 600), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{set}: quantum planners' calls over {baseline}'s, per problem"),
                ("sans-serif", 20),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("realised share of the amplified search (bridge rounds; qrrt-goal: its rounds)")
            .y_desc("oracle calls / baseline's checks")
            .draw()
            .map_err(e)?;
        let ideal: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let p = 10f64.powf(-5.0 + 5.0 * f64::from(i) / 100.0);
                (p, clamp(ideal_ratio(p, p_a), y0, y1))
            })
            .collect();
        let black = RGBColor(0, 0, 0);
        chart
            .draw_series(LineSeries::new(ideal, black.stroke_width(2)))
            .map_err(e)?
            .label(format!("ideal, bridge: (3 pi/4 sqrt(1/p)+2) p/(1+p_A), p_A = {p_a:.3}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], black.stroke_width(2)));
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(LineSeries::new(vec![(x0, 1.0), (x1, 1.0)], grey.stroke_width(1)))
            .map_err(e)?
            .label("break-even")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1)));
        let planners: Vec<&str> = rows.iter().map(|r| r.planner.as_str()).collect();
        for (i, planner) in planners.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.planner == *planner)
                .map(|p| (clamp(p.share, x0, x1), clamp(p.ratio, y0, y1)))
                .collect();
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(e)?
                .label(format!("{planner} ({} problems)", pts.len()))
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ideal ratio: (3 pi/4 sqrt(1/p) + 2) p / (1 + p_A), below 1 for small bridges and
    /// above 1 once the bridge share is large (at p_A = 0.1 it crosses near p = 0.12).
    #[test]
    fn ideal_ratio_crosses_one_where_the_bridge_share_is_large() {
        let r = ideal_ratio(1e-4, 0.0);
        assert!((r - (3.0 * std::f64::consts::FRAC_PI_4 * 100.0 + 2.0) * 1e-4).abs() < 1e-12);
        assert!(ideal_ratio(0.1, 0.1) < 1.0 && ideal_ratio(0.15, 0.1) > 1.0);
        assert!(ideal_ratio(1e-3, 0.5) < ideal_ratio(1e-3, 0.0));
    }

    #[test]
    fn ompl_lines_parse_and_other_lines_are_skipped() {
        let dir = std::env::temp_dir().join(format!("qrrt-goal-adv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("o.jsonl");
        std::fs::write(
            &f,
            "Info: something\n{\"index\": 3, \"planner\": \"RRTConnect\", \"solved\": true, \"checks\": 12, \"time_s\": 0.1}\n",
        )
        .unwrap();
        let runs = read_ompl(&f).unwrap();
        assert_eq!(runs, vec![OmplRun { index: 3, planner: "RRTConnect".into(), solved: true, checks: 12 }]);
        std::fs::write(&f, "{\"index\": \"x\"}\n").unwrap();
        assert!(read_ompl(&f).unwrap_err().to_string().contains("line 1"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
