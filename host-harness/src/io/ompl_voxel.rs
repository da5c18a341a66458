//! OMPL benchmark logs of 3-D scenario runs (`qrrt scen X.3dscen --ompl-log DIR`):
//! one experiment per problem, as for the plane ([`crate::io::ompl`], whose header and planner
//! block they share), with the problem's voxels `x, y, z` among the experiment's properties.

use super::ompl::{log_header, planner_block, token, LogHeader, RunFacts, EXACT_SOLUTION, TIMEOUT};
use crate::jobs::voxel_scen::{VoxelScenConfig, VoxelScenResult};
use crate::planning::Algo;
use qrrt_kernel::planner::Status;
use std::collections::BTreeMap;

/// A planner's settings that every run shares.
fn common(cfg: &VoxelScenConfig, algo: Algo, first: Option<&VoxelScenResult>) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(r) = first {
        if let Some(b) = r.plan.goal_bias {
            v.push(format!("goal_bias = {b}"));
        }
        if let Some(range) = r.plan.range.filter(|x| x.is_finite()) {
            v.push(format!("range = {range}"));
        }
    }
    if matches!(algo, Algo::QrrtGoal | Algo::QrrtConnect) {
        v.push(format!("qubits = {}", cfg.plan.qubits));
        v.push(format!("rule = {}", cfg.plan.search.name()));
    }
    v.push("simplify = 0".to_string());
    v.sort();
    v
}

/// One run's values, by OMPL's property names.
fn properties(r: &VoxelScenResult) -> Vec<(&'static str, String)> {
    let p = &r.plan;
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let if_solved = |s: String| if p.solved { s } else { String::new() };
    let ratio = p.path_length.filter(|_| r.optimal > 0.0).map(|l| l / r.optimal);
    let connect = p.planner.contains("connect");
    let mut v = vec![
        ("approximate solution BOOLEAN", if_solved("0".into())),
        ("correct solution BOOLEAN", if_solved(u8::from(p.infeasible_edges == 0).to_string())),
        ("graph motions INTEGER", p.nodes.saturating_sub(if connect { 2 } else { 1 }).to_string()),
        ("graph states INTEGER", p.nodes.to_string()),
        ("length ratio REAL", opt(ratio)),
        ("memory REAL", String::new()),
        ("optimal length REAL", format!("{}", r.optimal)),
        ("oracle calls INTEGER", p.oracle_calls.to_string()),
        ("oracle evaluations INTEGER", p.oracle_evaluations.to_string()),
        ("qrrt status TEXT", p.status.as_str().to_string()),
        ("run INTEGER", r.run.to_string()),
        ("seed INTEGER", p.seed.to_string()),
        ("solution length REAL", opt(p.path_length)),
        ("solution segments INTEGER", if_solved(p.path.len().saturating_sub(1).to_string())),
        ("solved BOOLEAN", u8::from(p.solved).to_string()),
        (
            "status ENUM",
            (if p.status == Status::Complete && p.solved { EXACT_SOLUTION } else { TIMEOUT }).to_string(),
        ),
        ("time REAL", format!("{}", p.time_s)),
        ("valid segment fraction REAL", String::new()),
    ];
    if p.planner == Algo::QrrtConnect.name() {
        v.push(("connect calls INTEGER", p.connect_calls.map_or(String::new(), |c| c.to_string())));
    }
    v.sort_by(|a, b| a.0.cmp(b.0));
    v
}

/// One log per problem of `results`, in problem order: `(file name, text)`, each named
/// `<stem>-<index>.log`; `scen` is the scenario file as given.
pub fn voxel_problem_logs(
    cfg: &VoxelScenConfig,
    results: &[VoxelScenResult],
    h: &LogHeader,
) -> Vec<(String, String)> {
    let mut by_problem: BTreeMap<usize, Vec<&VoxelScenResult>> = BTreeMap::new();
    for r in results {
        by_problem.entry(r.index).or_default().push(r);
    }
    let description = "qrrt scen: a 3-D Moving AI scenario problem (SPEC 7), the LTI oracle diag(-2.7, -4, -2.7).\n\
                       A run is solved when its path reaches the exact goal voxel's centre, every leg joined by the oracle.\n\
                       Limits are tree nodes, oracle calls and (if given) time. memory and valid segment fraction\n\
                       are not measured (NULL). Dates are UTC.";
    by_problem
        .into_values()
        .filter_map(|rs| {
            let p = *rs.first()?;
            let props = [
                format!("scenario_file TEXT = {}", token(&h.scen)),
                format!("scenario_line INTEGER = {}", p.line),
                format!("problem_index INTEGER = {}", p.index),
                format!("map TEXT = {}", token(&p.map)),
                format!("start_x INTEGER = {}", p.start[0]),
                format!("start_y INTEGER = {}", p.start[1]),
                format!("start_z INTEGER = {}", p.start[2]),
                format!("goal_x INTEGER = {}", p.goal[0]),
                format!("goal_y INTEGER = {}", p.goal[1]),
                format!("goal_z INTEGER = {}", p.goal[2]),
                format!("optimal_length REAL = {}", p.optimal),
                format!("max_nodes INTEGER = {}", cfg.plan.max_nodes),
                format!("max_oracle_calls INTEGER = {}", cfg.plan.max_oracle_calls),
            ];
            let run = RunFacts {
                seed: cfg.seed,
                time_limit: cfg.plan.time_limit.unwrap_or(0.0),
                runs: cfg.runs.max(1),
                total: rs.iter().map(|r| r.plan.time_s).sum(),
            };
            let mut out =
                log_header(&format!("{}-{}", token(&h.stem), p.index), &props, description, h, &run);
            out += &format!("{} planners\n", cfg.algos.len());
            for &algo in &cfg.algos {
                let mine: Vec<&VoxelScenResult> =
                    rs.iter().copied().filter(|r| r.plan.planner == algo.name()).collect();
                let runs: Vec<Vec<(&'static str, String)>> = mine.iter().map(|r| properties(r)).collect();
                out += &planner_block(algo.name(), &common(cfg, algo, mine.first().copied()), &runs);
            }
            Some((format!("{}-{}.log", token(&h.stem), p.index), out))
        })
        .collect()
}
