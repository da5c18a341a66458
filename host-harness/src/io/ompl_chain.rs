//! OMPL's benchmark log of a `qrrt chain` run: one experiment `KinematicChain-d`, as OMPL's
//! `demos/KinematicChainBenchmark.cpp` names its own, so that `ompl_benchmark_statistics`
//! merges qrrt's planners and OMPL's into one database.

use crate::io::ompl::{log_header, planner_block, LogHeader, RunFacts, EXACT_SOLUTION, TIMEOUT};
use crate::jobs::chain::{ChainConfig, ChainResult};
use qrrt_kernel::planner::Status;

/// Run properties, sorted by name as OMPL sorts them. `oracle calls` is the comparison's
/// count (motion checks and standalone state checks, and Grover iterates); `motion checks`
/// and `state checks` are what the chain answered, the simulator's phase masks included.
fn properties(r: &ChainResult) -> Vec<(&'static str, String)> {
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let solved = r.solved;
    let if_solved = |s: String| if solved { s } else { String::new() };
    let mut v = vec![
        ("approximate solution BOOLEAN", if_solved("0".into())),
        ("correct solution BOOLEAN", if_solved(u8::from(r.infeasible_edges == 0).to_string())),
        ("graph states INTEGER", r.nodes.to_string()),
        ("memory REAL", String::new()),
        ("motion checks INTEGER", r.motion_checks.to_string()),
        ("oracle calls INTEGER", r.oracle_calls.to_string()),
        ("oracle evaluations INTEGER", r.oracle_evaluations.to_string()),
        ("qrrt status TEXT", r.status.as_str().to_string()),
        ("run INTEGER", r.run.to_string()),
        ("seed INTEGER", r.seed.to_string()),
        ("solution length REAL", opt(r.path_length)),
        ("solution segments INTEGER", r.path_segments.map_or(String::new(), |n| n.to_string())),
        ("solved BOOLEAN", u8::from(solved).to_string()),
        ("state checks INTEGER", r.state_checks.to_string()),
        (
            "status ENUM",
            (if r.status == Status::Complete && solved { EXACT_SOLUTION } else { TIMEOUT }).to_string(),
        ),
        ("time REAL", format!("{}", r.time_s)),
    ];
    v.sort_by(|a, b| a.0.cmp(b.0));
    v
}

/// The log of one chain benchmark (every planner's runs, in `cfg.algos` order).
pub fn chain_log(cfg: &ChainConfig, results: &[ChainResult], h: &LogHeader) -> String {
    let props = [
        format!("num_links INTEGER = {}", cfg.links),
        format!("space TEXT = {}", cfg.space_name()),
        format!("max_nodes INTEGER = {}", cfg.max_nodes),
        format!("max_oracle_calls INTEGER = {}", cfg.max_oracle_calls),
    ];
    let description = "qrrt chain: OMPL's KinematicChain benchmark (horn environment), qrrt's planners over its space seam.\n\
                       oracle calls = motion checks + standalone state checks (+ Grover iterates). Dates are UTC.";
    let total: f64 = results.iter().map(|r| r.time_s).sum();
    let run =
        RunFacts { seed: cfg.seed, time_limit: cfg.time_limit.unwrap_or(0.0), runs: cfg.runs.max(1), total };
    let mut out = log_header(&format!("KinematicChain-{}", cfg.links), &props, description, h, &run);
    out += &format!("{} planners\n", cfg.algos.len());
    for algo in &cfg.algos {
        let name = algo.name();
        let mine: Vec<&ChainResult> = results.iter().filter(|r| r.planner == algo.name()).collect();
        let mut common = vec![format!("range = {}", mine.first().map_or(0.0, |r| r.range))];
        if let Some(b) = mine.first().and_then(|r| r.goal_bias) {
            common.push(format!("goal_bias = {b}"));
        }
        common.sort();
        let runs: Vec<Vec<(&'static str, String)>> = mine.iter().map(|r| properties(r)).collect();
        out += &planner_block(name, &common, &runs);
    }
    out
}
