//! `qrrt scen FILE.3dscen`: Moving AI 3-D scenarios (SPEC 7) with the voxel planners
//! (`rrt`, `rrt-connect`, `qrrt-goal`, `qrrt-connect`), `qrrt scen`'s outputs. The plane's own
//! options (rules that need a 2-D fit, the goal radius, simplification, RRT*'s
//! insert, parallel workers) are refused on a 3-D scenario with one line each.

use super::super::{emit, emitln, to_json, write_file, Failure};
use super::ScenArgs;
use qrrt_harness::io::ompl_voxel::voxel_problem_logs;
use qrrt_harness::io::voxels;
use qrrt_harness::jobs::voxel::{goal_config, runs};
use qrrt_harness::jobs::voxel_scen::{self, VoxelScenConfig};
use qrrt_harness::planning::registry::{self, Surface};
use qrrt_harness::planning::Algo;
use qrrt_kernel::space::planners::qconnect::QconnectRounds;
use std::path::Path;
use std::process::ExitCode;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// Whether a path names a 3-D scenario (`.3dscen`).
pub(super) fn is_3dscen(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("3dscen"))
}

/// The first plane-only option given, as the refusal's words.
fn plane_only(a: &ScenArgs) -> Option<&'static str> {
    let checks = [
        (
            !a.rule.is_model_free(),
            "--rule (3-D maps take adaptive, exact, counting or bbht: the others are 2-D fits)",
        ),
        (a.goal_radius != super::super::args::DEFAULT_GOAL_RADIUS, "--goal-radius"),
        (a.simplify, "--simplify"),
        (a.max_simplify_calls != 10_000, "--max-simplify-calls"),
        (a.bias_design.is_some(), "--bias-design"),
        (a.amplified_insert, "--amplified-insert"),
        (a.workers.is_some(), "--workers"),
    ];
    checks.into_iter().find(|(given, _)| *given).map(|(_, name)| name)
}

pub(super) fn run(a: ScenArgs, out: &Path, map_dir: &Path) -> Result<ExitCode, Failure> {
    if let Some(opt) = plane_only(&a) {
        return Err(format!("{opt}: a 2-D option on a 3-D scenario").into());
    }
    if let Some(dir) = &a.ompl_log {
        super::super::out_dir(dir).map_err(|e| format!("--ompl-log: {e}"))?;
    }
    let started = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let mut algos = Vec::new();
    for algo in a.algo.clone().unwrap_or_else(|| vec![Algo::RrtConnect, Algo::QrrtConnect]) {
        // The voxel planners with a goal: all but q-RRT, which grows a tree.
        if !runs(algo, false) {
            let names = registry::goal_names(Surface::Space);
            return Err(format!("--algo {}: 3-D scenarios run {names}", algo.name()).into());
        }
        if !algos.contains(&algo) {
            algos.push(algo);
        }
    }
    let scen = voxels::load_3dscen(&a.file)?;
    let grid = voxels::load_3dmap(&map_dir.join(&scen.map))?;
    let (k, n) = a.shard;
    let mine: Vec<(usize, voxels::VoxelProblem)> =
        scen.problems.iter().cloned().enumerate().filter(|(i, _)| i % n == k - 1).collect();
    if mine.is_empty() {
        return Err(format!(
            "--shard {k}/{n}: no problems in this shard (the file has {})",
            scen.problems.len()
        )
        .into());
    }
    let dims = grid.dims();
    for (_, p) in &mine {
        for v in [p.start, p.goal] {
            if v.iter().zip(&dims).any(|(c, l)| c >= l) || !grid.is_free(&v.map(i64::from)) {
                return Err(format!(
                    "{}:{}: voxel ({}, {}, {}) is outside the map or blocked",
                    a.file.display(),
                    p.line,
                    v[0],
                    v[1],
                    v[2]
                )
                .into());
            }
        }
    }
    let search = crate::cli::plan::quantum_goal_search(Some(a.rule), a.counting_bits)?;
    let mut plan =
        goal_config(a.max_oracle_calls, a.max_nodes as usize, a.qubits, a.time_limit.map(f64::from), search);
    plan.goal_bias = a.goal_bias;
    plan.range = a.range;
    plan.rounds = QconnectRounds {
        interleave: crate::cli::plan::interleave(a.bridge_percent, a.bridge_every),
        direct: !a.no_direct,
        greedy: a.greedy_connect,
    };
    let cfg = VoxelScenConfig { algos, runs: a.runs as usize, seed: a.seed, plan };
    let pool = super::super::args::pool(a.jobs)?;
    let bar =
        super::super::args::progress((mine.len() * cfg.algos.len() * cfg.runs) as u64, "3-D scenario runs");
    let t = Instant::now();
    let results = pool.install(|| voxel_scen::run_all(&grid, &scen.map, &mine, &cfg, &|| bar.inc(1)));
    bar.finish_and_clear();
    let results = results?;
    let secs = t.elapsed().as_secs_f64();
    let title = format!(
        "{}: {} of {} problems (shard {k}/{n}), {} x {} x {} voxels, {} oracle calls, seed {}",
        a.file.display(),
        mine.len(),
        scen.problems.len(),
        dims[0],
        dims[1],
        dims[2],
        a.max_oracle_calls,
        a.seed
    );
    let rows = voxel_scen::summarize(&cfg.algos, &results);
    let mut table = voxel_scen::table(&title, &rows);
    if cfg.algos.iter().any(|a| matches!(a, Algo::RrtStar | Algo::QrrtStar)) {
        table +=
            "rrt-star, qrrt-star: calls to the first solution; length/opt of the final path at the budget\n";
    }
    emit(&table)?;
    write_file(&out.join("summary.txt"), table.as_bytes())?;
    write_file(&out.join("results.json"), to_json(&results)?.as_bytes())?;
    write_file(&out.join("results.csv"), voxel_scen::csv(&results).as_bytes())?;
    let seconds: Vec<f64> = results.iter().map(|r| r.plan.time_s).collect();
    write_file(&out.join("timings.json"), to_json(&seconds)?.as_bytes())?;
    let infeasible: u64 = results.iter().map(|r| r.plan.infeasible_edges).sum();
    emitln(&format!(
        "wrote {}/{{summary.txt, results.json, results.csv, timings.json}} in {secs:.1} s on {} threads; {infeasible} infeasible edges",
        out.display(),
        pool.current_num_threads()
    ))?;
    if let Some(dir) = &a.ompl_log {
        let h = super::log_header(&a.file, started, pool.current_num_threads());
        super::write_logs(dir, &voxel_problem_logs(&cfg, &results, &h))?;
    }
    if infeasible > 0 {
        return Err(
            format!("{infeasible} path legs failed the f64 reference: a bug, please report it").into()
        );
    }
    Ok(ExitCode::SUCCESS)
}
