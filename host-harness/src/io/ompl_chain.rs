//! OMPL's benchmark log of a `qrrt chain` run: one experiment `KinematicChain-d`, as OMPL's
//! `demos/KinematicChainBenchmark.cpp` names its own, so that `ompl_benchmark_statistics`
//! merges qrrt's planners and OMPL's into one database.

use crate::io::ompl::{token, utc_date, LogHeader, EXACT_SOLUTION, STATUS_LABELS, TIMEOUT};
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
    let mut out = String::new();
    out += &format!("qrrt version {}\n", env!("CARGO_PKG_VERSION"));
    out += &format!("Experiment KinematicChain-{}\n", cfg.links);
    let props = [
        format!("num_links INTEGER = {}", cfg.links),
        format!("space TEXT = {}", cfg.space_name()),
        format!("max_nodes INTEGER = {}", cfg.max_nodes),
        format!("max_oracle_calls INTEGER = {}", cfg.max_oracle_calls),
    ];
    out += &format!("{} experiment properties\n", props.len());
    for line in &props {
        out += line;
        out += "\n";
    }
    out += &format!("Running on {}\n", token(&h.host));
    out += &format!("Starting at {}\n", utc_date(h.started));
    out += "<<<|\n";
    out += "qrrt chain: OMPL's KinematicChain benchmark (horn environment), qrrt's planners over its space seam.\n";
    out += "oracle calls = motion checks + standalone state checks (+ Grover iterates). Dates are UTC.\n";
    out += "|>>>\n";
    out += "<<<|\n";
    out += &format!("{} threads\n", h.threads);
    out += "|>>>\n";
    out += &format!("{} is the random seed\n", cfg.seed);
    out += &format!("{} seconds per run\n", cfg.time_limit.unwrap_or(0.0));
    out += "0 MB per run\n";
    out += &format!("{} runs per planner\n", cfg.runs.max(1));
    let total: f64 = results.iter().map(|r| r.time_s).sum();
    out += &format!("{total} seconds spent to collect the data\n");
    out += "1 enum type\nstatus";
    for label in STATUS_LABELS {
        out += "|";
        out += label;
    }
    out += "\n";
    out += &format!("{} planners\n", cfg.algos.len());
    for algo in &cfg.algos {
        let name = algo.name();
        let mine: Vec<&ChainResult> = results.iter().filter(|r| r.planner == algo.name()).collect();
        out += &format!("{name}\n");
        let mut common = vec![format!("range = {}", mine.first().map_or(0.0, |r| r.range))];
        if let Some(b) = mine.first().and_then(|r| r.goal_bias) {
            common.push(format!("goal_bias = {b}"));
        }
        common.sort();
        out += &format!("{} common properties\n", common.len());
        for c in &common {
            out += c;
            out += "\n";
        }
        let names: Vec<&str> =
            mine.first().map(|r| properties(r)).unwrap_or_default().iter().map(|p| p.0).collect();
        out += &format!("{} properties for each run\n", names.len());
        for n in &names {
            out += n;
            out += "\n";
        }
        out += &format!("{} runs\n", mine.len());
        for r in mine {
            for (_, value) in properties(r) {
                out += &value;
                out += "; ";
            }
            out += "\n";
        }
        out += ".\n";
    }
    out
}
