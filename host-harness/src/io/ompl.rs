//! OMPL's benchmark log, as OMPL writes it (`ompl::tools::Benchmark::saveResultsToStream`,
//! OMPL 2.0.1) and as `ompl_benchmark_statistics` reads it into the SQLite database Planner
//! Arena opens.
//!
//! A log file holds one experiment, so a scenario run writes one log per problem, with
//! `--runs` runs of each planner. What follows OMPL:
//! * the header: experiment properties (the problem), host, a start date SQLite's `datetime`
//!   parses (`YYYY-MM-DD HH:MM:SS`, UTC), the setup and CPU blocks, seed, time and memory
//!   limits, runs per planner, total time;
//! * OMPL's own enum, `status`, with OMPL's labels in OMPL's order (a solved run is
//!   `Exact solution`, any other `Timeout`; qrrt's own ending is `qrrt status`);
//! * per planner, its parameters as common properties (`goal_bias = 0.05`, `range = ...`,
//!   `rule = ...`, `qubits = ...`), sorted as OMPL sorts them;
//! * per run, OMPL's property names (`time`, `solved`, `status`, `solution length`,
//!   `solution segments`, `graph states`, `graph motions`, `memory`, `approximate solution`,
//!   `correct solution`, `simplification time`, `simplified solution length`,
//!   `simplified solution segments`, `simplified correct solution`, `valid segment
//!   fraction`), sorted, values separated by `"; "` with a trailing separator, an empty value
//!   where OMPL writes none (unsolved runs have no solution properties);
//! * qrrt's additions under names of their own: `oracle calls`, `parallel depth` (the
//!   parallel planners), `oracle evaluations`,
//!   `simplify oracle calls`, `goal attempts`, `optimal length`, `length ratio`,
//!   `simplified length ratio`, `qrrt status`, `run`, `seed`.
//!
//! `simplification time` is 0 for a run that simplified nothing (OMPL leaves it empty, and
//! then `bestPlannerConfigsPerExperiment` has no time for a planner that solved none of an
//! experiment's runs). `memory` and `valid segment fraction` are not measured: their values are empty (NULL in
//! the database), and the setup block says so. `time` is the planning time without the
//! simplification, whose time is `simplification time`, as OMPL reports them.

use crate::jobs::scen::{Problem, ScenConfig, ScenResult};
use crate::planning::Algo;
use qrrt_kernel::planner::qconnect::Interleave;
use qrrt_kernel::planner::qgoal::GoalBiasDesign;
use qrrt_kernel::planner::Status;
use std::collections::BTreeMap;

/// OMPL 2.0.1's `PlannerStatus` labels, in the order of its enum (`UNKNOWN` to
/// `INFEASIBLE`; its `asString` names `ABORT` and `INFEASIBLE` "Unknown status").
pub const STATUS_LABELS: [&str; 10] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Unknown status",
    "Unknown status",
];

/// OMPL's `TIMEOUT`.
pub(crate) const TIMEOUT: usize = 4;
/// OMPL's `EXACT_SOLUTION`.
pub(crate) const EXACT_SOLUTION: usize = 6;

/// The run-level facts of a scenario run's logs.
#[derive(Debug, Clone)]
pub struct LogHeader {
    /// Host name.
    pub host: String,
    /// Start of the run, seconds since the Unix epoch.
    pub started: u64,
    /// The scenario file, as given.
    pub scen: String,
    /// Its stem (the experiments are `<stem>-<problem index>`).
    pub stem: String,
    /// Worker threads.
    pub threads: usize,
}

/// `YYYY-MM-DD HH:MM:SS` (UTC) of a Unix time in seconds (civil-from-days, proleptic
/// Gregorian): what OMPL writes after `Starting at`, and what SQLite's `datetime` reads.
pub fn utc_date(unix: u64) -> String {
    let (days, secs) = ((unix / 86_400) as i64, unix % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}", secs / 3600, secs / 60 % 60, secs % 60)
}

/// One token: OMPL's parser keeps the last word of some header lines.
pub(crate) fn token(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join("_")
}

/// The planner's parameters, OMPL's common properties (`name = value`), sorted.
fn common_properties(cfg: &ScenConfig, algo: Algo, first: Option<&ScenResult>) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(r) = first {
        if let Some(b) = r.goal_bias {
            v.push(format!("goal_bias = {b}"));
        }
        // An unlimited range has no number OMPL would show: the property is left out
        // (docs/ompl.md).
        if let Some(range) = r.range.filter(|x| x.is_finite()) {
            if algo.is_classical_tree() || algo.is_quantum_goal() {
                v.push(format!("range = {range}"));
            }
        }
    }
    match algo {
        Algo::Qrrt
        | Algo::Pqrrt
        | Algo::QrrtGoal
        | Algo::QrrtConnect
        | Algo::PqrrtConnect
        | Algo::QrrtStar => {
            v.push(format!("qubits = {}", cfg.qubits));
            v.push(format!("rule = {}", cfg.rule.name()));
            if matches!(algo, Algo::QrrtConnect | Algo::PqrrtConnect) {
                v.push(match cfg.interleave {
                    Interleave::Balanced { percent } => format!("bridge_percent = {percent}"),
                    Interleave::Every { grows } => format!("bridge_every = {grows}"),
                });
                v.push(format!("direct_connections = {}", u8::from(cfg.direct)));
            } else if !matches!(algo, Algo::Qrrt | Algo::Pqrrt) {
                let design = if cfg.design == GoalBiasDesign::Entries { "entries" } else { "attempt" };
                v.push(format!("goal_bias_design = {design}"));
            }
        }
        Algo::Qfps => v.push(format!("qubits = {}", cfg.qubits)),
        _ => {}
    }
    if algo.is_parallel() {
        v.push(format!("workers = {}", cfg.workers));
    }
    v.push(format!("simplify = {}", u8::from(cfg.simplify && algo != Algo::Qfps)));
    if cfg.simplify && algo != Algo::Qfps {
        v.push(format!("simplify_max_calls = {}", cfg.simplify_budget));
    }
    v.sort();
    v
}

/// Run properties, sorted by name as OMPL sorts them, with each run's value.
fn properties(r: &ScenResult) -> Vec<(&'static str, String)> {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let opt_n = |v: Option<usize>| v.map_or(String::new(), |v| v.to_string());
    let solved = r.solved;
    let if_solved = |s: String| if solved { s } else { String::new() };
    let correct = u8::from(r.infeasible_edges == 0).to_string();
    let simplified = r.simplified_length.is_some();
    let mut v = vec![
        ("approximate solution BOOLEAN", if_solved("0".into())),
        ("correct solution BOOLEAN", if_solved(correct.clone())),
        ("goal attempts INTEGER", r.goal_attempts.to_string()),
        (
            "graph motions INTEGER",
            r.nodes.saturating_sub(if r.planner.contains("-connect") { 2 } else { 1 }).to_string(),
        ),
        ("graph states INTEGER", r.nodes.to_string()),
        ("length ratio REAL", opt(r.length_ratio)),
        ("memory REAL", String::new()),
        ("optimal length REAL", format!("{}", r.problem.optimal)),
        ("oracle calls INTEGER", r.oracle_calls.to_string()),
        ("oracle evaluations INTEGER", r.oracle_evaluations.to_string()),
        ("qrrt status TEXT", r.status.as_str().to_string()),
        ("run INTEGER", r.run.to_string()),
        ("seed INTEGER", r.seed.to_string()),
        // The time spent simplifying, 0 when nothing was (OMPL leaves it out then, which makes
        // its views' total time NULL for a planner that solved no run of an experiment).
        ("simplification time REAL", format!("{}", r.simplify_time_s)),
        ("simplified correct solution BOOLEAN", if simplified { correct } else { String::new() }),
        ("simplified length ratio REAL", opt(r.simplified_ratio)),
        ("simplified solution length REAL", opt(r.simplified_length)),
        ("simplified solution segments INTEGER", opt_n(r.simplified_segments)),
        ("simplify oracle calls INTEGER", r.simplify_oracle_calls.to_string()),
        ("solution length REAL", opt(r.path_length)),
        ("solution segments INTEGER", opt_n(r.path_segments)),
        ("solved BOOLEAN", u8::from(solved).to_string()),
        (
            "status ENUM",
            (if r.status == Status::Complete && solved { EXACT_SOLUTION } else { TIMEOUT }).to_string(),
        ),
        ("time REAL", format!("{}", (r.time_s - r.simplify_time_s).max(0.0))),
        ("valid segment fraction REAL", String::new()),
    ];
    // The parallel planners' depth: the calls on the longest worker's path.
    if let Some(depth) = r.parallel_depth {
        v.push(("parallel depth INTEGER", depth.to_string()));
    }
    // The goal-directed quantum planners' realised shares by kind of round.
    if let Some(shares) = &r.shares {
        for (kind, name) in [
            ("bridge", "share bridge REAL"),
            ("grow_goal", "share grow_goal REAL"),
            ("grow_start", "share grow_start REAL"),
        ] {
            v.push((name, shares.get(kind).map_or(String::new(), |s| format!("{s}"))));
        }
    }
    v.sort_by(|a, b| a.0.cmp(b.0));
    v
}

/// The facts of a log's runs: the master seed, the time limit per run (0: none), the runs
/// per planner and the seconds they took together.
pub(crate) struct RunFacts {
    pub(crate) seed: u64,
    pub(crate) time_limit: f64,
    pub(crate) runs: usize,
    pub(crate) total: f64,
}

/// A log's header, as OMPL's `Benchmark::saveResultsToStream` writes it: the version, the
/// experiment and its properties, the host and date, the setup text (`description`, one or
/// more lines), the threads, the run facts, and the status enum.
pub(crate) fn log_header(
    experiment: &str,
    props: &[String],
    description: &str,
    h: &LogHeader,
    run: &RunFacts,
) -> String {
    let mut out = format!("qrrt version {}\nExperiment {experiment}\n", env!("CARGO_PKG_VERSION"));
    out += &format!("{} experiment properties\n", props.len());
    for line in props {
        out += line;
        out += "\n";
    }
    out += &format!("Running on {}\nStarting at {}\n", token(&h.host), utc_date(h.started));
    out += &format!("<<<|\n{description}\n|>>>\n<<<|\n{} threads\n|>>>\n", h.threads);
    out += &format!("{} is the random seed\n{} seconds per run\n0 MB per run\n", run.seed, run.time_limit);
    out += &format!("{} runs per planner\n{} seconds spent to collect the data\n", run.runs, run.total);
    out += "1 enum type\nstatus";
    for label in STATUS_LABELS {
        out += "|";
        out += label;
    }
    out += "\n";
    out
}

/// One planner's block: its name, common properties, run property names and one line of
/// values per run.
pub(crate) fn planner_block(name: &str, common: &[String], runs: &[Vec<(&'static str, String)>]) -> String {
    let mut out = format!("{name}\n{} common properties\n", common.len());
    for c in common {
        out += c;
        out += "\n";
    }
    let names: Vec<&str> = runs.first().map(|r| r.iter().map(|p| p.0).collect()).unwrap_or_default();
    out += &format!("{} properties for each run\n", names.len());
    for n in &names {
        out += n;
        out += "\n";
    }
    out += &format!("{} runs\n", runs.len());
    for r in runs {
        for (_, value) in r {
            out += value;
            out += "; ";
        }
        out += "\n";
    }
    out += ".\n";
    out
}

/// One problem's log: its experiment, with every planner's runs in `cfg.algos` order.
fn problem_log(cfg: &ScenConfig, p: &Problem, results: &[&ScenResult], h: &LogHeader) -> String {
    let props = [
        format!("scenario_file TEXT = {}", token(&h.scen)),
        format!("scenario_line INTEGER = {}", p.line),
        format!("problem_index INTEGER = {}", p.index),
        format!("bucket INTEGER = {}", p.bucket),
        format!("map TEXT = {}", token(&p.map)),
        format!("start_x REAL = {}", p.start.x),
        format!("start_y REAL = {}", p.start.y),
        format!("goal_x REAL = {}", p.goal.x),
        format!("goal_y REAL = {}", p.goal.y),
        format!("optimal_length REAL = {}", p.optimal),
        format!("max_nodes INTEGER = {}", cfg.max_nodes),
        format!("max_oracle_calls INTEGER = {}", cfg.max_oracle_calls),
        format!("goal_radius REAL = {}", cfg.goal_radius),
    ];
    let total: f64 = results.iter().map(|r| r.time_s).sum();
    let description = "qrrt scen: a Moving AI scenario problem, the LTI reachability oracle of the paper (SPEC 2).\n\
                       A run is solved when its path reaches the exact goal point, every leg joined by the oracle.\n\
                       Limits are tree nodes, oracle calls and (if given) time. memory and valid segment fraction\n\
                       are not measured (NULL). Dates are UTC.";
    let run =
        RunFacts { seed: cfg.seed, time_limit: cfg.time_limit.unwrap_or(0.0), runs: cfg.runs.max(1), total };
    let mut out = log_header(&format!("{}-{}", token(&h.stem), p.index), &props, description, h, &run);
    out += &format!("{} planners\n", cfg.algos.len());
    for &algo in &cfg.algos {
        let name = cfg.planner_name(algo);
        let mine: Vec<&&ScenResult> = results.iter().filter(|r| r.planner == name).collect();
        let common = common_properties(cfg, algo, mine.first().map(|r| **r));
        let runs: Vec<Vec<(&'static str, String)>> = mine.iter().map(|r| properties(r)).collect();
        out += &planner_block(&name, &common, &runs);
    }
    out
}

/// One log per problem of `results`, in problem order: `(file name, text)`, the file named
/// `<stem>-<index>.log`.
pub fn problem_logs(cfg: &ScenConfig, results: &[ScenResult], h: &LogHeader) -> Vec<(String, String)> {
    let mut by_problem: BTreeMap<usize, Vec<&ScenResult>> = BTreeMap::new();
    for r in results {
        by_problem.entry(r.problem.index).or_default().push(r);
    }
    by_problem
        .into_values()
        .filter_map(|rs| {
            let p = &rs.first()?.problem;
            Some((format!("{}-{}.log", token(&h.stem), p.index), problem_log(cfg, p, &rs, h)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(utc_date(0), "1970-01-01 00:00:00");
        assert_eq!(utc_date(951_782_400), "2000-02-29 00:00:00");
        assert_eq!(utc_date(1_797_278_027), "2026-12-14 19:53:47");
    }
}
