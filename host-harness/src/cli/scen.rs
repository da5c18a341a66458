//! `qrrt scen FILE.scen`: run every Moving AI scenario with each planner; write results,
//! a summary by bucket, plots and (optionally) OMPL's benchmark log.

use super::plan::RuleArg;
use super::{emit, emitln, write_file};
use clap::Args;
use qrrt_harness::planning::Algo;
use qrrt_harness::scen::{self, LogHeader, ScenConfig};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The defaults are measured: with them the whole ost003d-random-1.scen (1,000 problems,
/// rrt and qrrt) finishes in under 10 minutes on 2 cores (README, "Scenarios").
#[derive(Args)]
pub struct ScenArgs {
    /// A Moving AI scenario file (version 1).
    file: PathBuf,
    /// Folder of the maps the scenarios name [default: the scenario file's folder].
    #[arg(long)]
    map_dir: Option<PathBuf>,
    /// Planners, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "rrt,qrrt")]
    algo: Vec<Algo>,
    /// q-RRT iteration rule (`adaptive` needs no knowledge of the map).
    #[arg(long, value_enum, default_value_t = RuleArg::Adaptive)]
    rule: RuleArg,
    /// Counting precision of `--rule counting`.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=16))]
    counting_bits: u32,
    /// Database qubits n of q-RRT and q-FPS.
    #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..=16))]
    qubits: u32,
    /// Tree cap: a problem not solved with this many nodes fails (tree_full).
    #[arg(long, default_value_t = 16_384, value_parser = clap::value_parser!(u64).range(2..=65_536))]
    max_nodes: u64,
    /// Oracle-call budget of each run (SPEC 3 accounting).
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    max_oracle_calls: u64,
    /// Radius around the goal within which a node tries the goal itself (one oracle call).
    #[arg(long, default_value_t = 4.0, value_parser = super::args::positive)]
    goal_radius: f32,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    jobs: Option<u64>,
    /// Run only problem indices i with i mod N = K - 1 (for job arrays; 1-based K).
    #[arg(long, value_parser = super::args::shard, default_value = "1/1")]
    shard: (usize, usize),
    /// Master seed.
    #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// Output folder [default: out/scen/<scenario file name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write OMPL's benchmark log here (for ompl_benchmark_statistics and Planner Arena).
    #[arg(long)]
    ompl_log: Option<PathBuf>,
}

pub fn run(a: ScenArgs) -> Result<ExitCode, String> {
    let stem = a.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scen".into());
    let map_dir = match &a.map_dir {
        Some(d) => d.clone(),
        None => a.file.parent().map(PathBuf::from).unwrap_or_default(),
    };
    let (problems, lattices) = scen::load(&a.file, &map_dir)?;
    let mut algos = Vec::new();
    for &algo in &a.algo {
        if !algos.contains(&algo) {
            algos.push(algo);
        }
    }
    let cfg = ScenConfig {
        algos,
        rule: a.rule.rule(a.counting_bits),
        qubits: a.qubits,
        max_nodes: a.max_nodes as usize,
        max_oracle_calls: a.max_oracle_calls,
        goal_radius: a.goal_radius,
        seed: a.seed,
        shard: a.shard,
    };
    let mine = scen::shard(&problems, cfg.shard);
    if mine.is_empty() {
        return Err(format!(
            "--shard {}/{}: no problems in this shard (the file has {})",
            a.shard.0,
            a.shard.1,
            problems.len()
        ));
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/scen").join(&stem));
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs.unwrap_or(0) as usize)
        .build()
        .map_err(|e| format!("cannot start worker threads: {e}"))?;
    let started = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let total = (mine.len() * cfg.algos.len()) as u64;
    let bar = super::args::progress(total, "scenario runs");
    let t = Instant::now();
    let results = pool.install(|| scen::run(&cfg, &mine, &lattices, &|| bar.inc(1)));
    bar.finish_and_clear();
    let results = results?;
    let secs = t.elapsed().as_secs_f64();
    // Plots and summary.txt by bucket; the printed table by groups of 10 buckets.
    let rows = scen::summarize(&results, 1);
    let grouped = scen::table(&scen::summarize(&results, 10));
    let table = scen::table(&rows);
    let header = format!(
        "{}: {} of {} problems (shard {}/{}), {} on {} threads, max {} nodes, {} oracle calls, goal radius {}, seed {} ({:.1} s)\n",
        a.file.display(),
        mine.len(),
        problems.len(),
        cfg.shard.0,
        cfg.shard.1,
        cfg.algos.iter().map(|&x| cfg.planner_name(x)).collect::<Vec<_>>().join(", "),
        pool.current_num_threads(),
        cfg.max_nodes,
        cfg.max_oracle_calls,
        cfg.goal_radius,
        cfg.seed,
        secs
    );
    emit(&header)?;
    emit(&grouped)?;
    let infeasible: u64 = results.iter().map(|r| r.infeasible_edges).sum();
    write_file(
        &out.join("summary.txt"),
        format!("{header}\nby 10 buckets:\n{grouped}\nby bucket:\n{table}").as_bytes(),
    )?;
    let json = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
    write_file(&out.join("results.json"), json.as_bytes())?;
    write_file(&out.join("results.csv"), scen::csv(&results).as_bytes())?;
    scen::plot(
        &rows,
        &out.join("success.svg"),
        &format!("{stem}: solved share by bucket"),
        "solved share",
        false,
        |r| r.solved as f64 / r.runs.max(1) as f64,
    )?;
    scen::plot(
        &rows,
        &out.join("oracle_calls.svg"),
        &format!("{stem}: mean oracle calls by bucket"),
        "oracle calls (all runs)",
        true,
        |r| r.mean_oracle_calls,
    )?;
    if let Some(log) = &a.ompl_log {
        let host = std::fs::read_to_string("/etc/hostname")
            .ok()
            .map(|h| h.trim().to_string())
            .filter(|h| !h.is_empty())
            .or_else(|| std::env::var("HOSTNAME").ok())
            .unwrap_or_else(|| "UNKNOWN".into());
        let h = LogHeader {
            name: format!("qrrt-scen-{stem}"),
            host,
            date: scen::utc_date(started),
            total_time: secs,
            scen: a.file.display().to_string(),
        };
        write_file(log, scen::ompl_log(&cfg, &results, &h).as_bytes())?;
        emitln(&format!("wrote OMPL benchmark log {}", log.display()))?;
    }
    emitln(&format!(
        "wrote {0}/summary.txt, results.json, results.csv, success.svg, oracle_calls.svg; {infeasible} infeasible edges",
        out.display()
    ))?;
    if infeasible > 0 {
        return Err(format!("{infeasible} tree edges failed the f64 reference: a bug, please report it"));
    }
    Ok(ExitCode::SUCCESS)
}
