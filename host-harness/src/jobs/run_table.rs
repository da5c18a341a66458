//! The per-planner summary that `qrrt chain` and `qrrt scen` on a 3-D scenario both print:
//! runs, solved share, median calls (all runs and solved runs), median wall time and a median
//! path measure. An undefined median (no solved run) prints as `-`, never NaN.

use crate::stats::{fixed_or, median};
use serde::Serialize;

/// One run, as the summary reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSample {
    /// Oracle calls.
    pub calls: u64,
    /// Whether it solved its problem.
    pub solved: bool,
    /// Wall time, seconds.
    pub time_s: f64,
    /// The path measure of a solved run (length, or length over the optimal cost).
    pub length: Option<f64>,
}

/// One planner's summary row.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    /// Planner.
    pub planner: String,
    /// Runs.
    pub runs: usize,
    /// Solved runs.
    pub solved: usize,
    /// Median oracle calls over all runs.
    pub median_calls: f64,
    /// Median oracle calls over the solved runs (NaN without one).
    pub median_calls_solved: f64,
    /// Median wall time per run, seconds.
    pub median_time_s: f64,
    /// Median path measure over the solved runs (NaN without one).
    pub median_length: f64,
}

/// The row of `planner`'s runs.
pub fn row(planner: &str, runs: &[RunSample]) -> RunRow {
    let solved: Vec<&RunSample> = runs.iter().filter(|r| r.solved).collect();
    RunRow {
        planner: planner.to_string(),
        runs: runs.len(),
        solved: solved.len(),
        median_calls: median(runs.iter().map(|r| r.calls as f64).collect()),
        median_calls_solved: median(solved.iter().map(|r| r.calls as f64).collect()),
        median_time_s: median(runs.iter().map(|r| r.time_s).collect()),
        median_length: median(solved.iter().filter_map(|r| r.length).collect()),
    }
}

/// How the table prints wall time and the path measure.
#[derive(Debug, Clone, Copy)]
pub struct Columns<'a> {
    /// Decimals of the median time.
    pub time_digits: usize,
    /// Header of the path measure's column.
    pub length_header: &'a str,
    /// Its width.
    pub length_width: usize,
}

/// The rows as a text table under `title`.
pub fn table(title: &str, c: Columns<'_>, rows: &[RunRow]) -> String {
    let w = c.length_width;
    let mut out = format!(
        "{title}\n{:<14} {:>5} {:>7} {:>13} {:>16} {:>11} {:>w$}\n",
        "planner", "runs", "solved", "median calls", "median (solved)", "median s", c.length_header
    );
    for r in rows {
        out += &format!(
            "{:<14} {:>5} {:>6.0}% {:>13} {:>16} {:>11} {:>w$}\n",
            r.planner,
            r.runs,
            100.0 * r.solved as f64 / r.runs.max(1) as f64,
            fixed_or(r.median_calls, 0, "-"),
            fixed_or(r.median_calls_solved, 0, "-"),
            fixed_or(r.median_time_s, c.time_digits, "-"),
            fixed_or(r.median_length, 3, "-"),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planner_that_solves_nothing_prints_dashes_not_nan() {
        let runs = [
            RunSample { calls: 10, solved: false, time_s: 0.5, length: None },
            RunSample { calls: 30, solved: false, time_s: 1.5, length: None },
        ];
        let r = row("rrt", &runs);
        assert_eq!((r.runs, r.solved, r.median_calls, r.median_time_s), (2, 0, 20.0, 1.0));
        let c = Columns { time_digits: 3, length_header: "length", length_width: 8 };
        let t = table("t", c, &[r]);
        assert!(!t.to_lowercase().contains("nan"), "{t}");
        assert_eq!(
            t.lines().nth(2),
            Some("rrt                2      0%            20                -       1.000        -")
        );
    }
}
