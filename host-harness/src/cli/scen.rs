//! `qrrt scen FILE.scen`: run every Moving AI scenario with each planner; write results,
//! a summary by bucket, plots and (optionally) OMPL's benchmark log.

use super::plan::RuleArg;
use super::Failure;
use super::{emit, emitln, to_json, write_file};
use clap::Args;
use qrrt_harness::io::ompl::{self, LogHeader};
use qrrt_harness::io::shard::ScenManifest;
use qrrt_harness::jobs::scen::{self, ScenConfig, ScenResult};
use qrrt_harness::planning::Algo;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The defaults are measured: with them the whole ost003d-random-1.scen (1,000 problems,
/// rrt and qrrt) finishes in under 10 minutes on 2 cores (docs/maps.md, "Moving AI scenarios").
#[derive(Args)]
pub struct ScenArgs {
    /// A Moving AI scenario file (version 1), or a 3-D one (`.3dscen`, SPEC 7).
    file: PathBuf,
    /// Folder of the maps the scenarios name [default: the scenario file's folder].
    #[arg(long)]
    map_dir: Option<PathBuf>,
    /// Planners, comma-separated [default: rrt,qrrt; on a `.3dscen` rrt-connect,qrrt-connect].
    #[arg(long, value_enum, value_delimiter = ',')]
    algo: Option<Vec<Algo>>,
    /// q-RRT iteration rule (`adaptive` needs no knowledge of the map).
    #[arg(long, value_enum, default_value_t = RuleArg::Adaptive)]
    rule: RuleArg,
    /// Counting precision of `--rule counting`.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=16))]
    counting_bits: u32,
    /// Database qubits n of the quantum planners.
    #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..=16))]
    qubits: u32,
    /// Tree cap: a problem not solved with this many nodes fails (tree_full).
    #[arg(long, default_value_t = 16_384, value_parser = clap::value_parser!(u64).range(2..=65_536))]
    max_nodes: u64,
    /// Oracle-call budget of each run (SPEC 3 accounting).
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    max_oracle_calls: u64,
    /// Radius around the goal within which a node tries the goal itself (one oracle call).
    #[arg(long, default_value_t = super::args::DEFAULT_GOAL_RADIUS, value_parser = super::args::positive)]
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
    /// Output folder [default: out/scen/NAME, NAME the scenario file's name].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Do not simplify the found paths (simplification is on by default: OMPL's
    /// PathSimplifier with the same oracle, its checks counted).
    #[arg(long, overrides_with = "simplify")]
    no_simplify: bool,
    /// Simplify the found paths (the default of `qrrt scen`).
    #[arg(long, overrides_with = "no_simplify")]
    simplify: bool,
    /// Oracle calls each path's simplification may spend, beyond --max-oracle-calls (both are
    /// counted in oracle_calls).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    max_simplify_calls: u64,
    /// Goal bias of rrt, rrt-star, qrrt-goal and qrrt-star [default: 0.05, OMPL's].
    #[arg(long, value_parser = super::args::probability, allow_hyphen_values = true)]
    goal_bias: Option<f32>,
    /// Range of rrt, rrt-connect, rrt-star and the quantum goal planners, in cells [default:
    /// 0.2 x the map's diagonal, OMPL's].
    #[arg(long, value_parser = super::args::positive, allow_hyphen_values = true)]
    range: Option<f32>,
    /// Wall-clock limit of each run's planning, in seconds (the goal-directed planners).
    #[arg(long, value_parser = super::args::seconds, allow_hyphen_values = true)]
    time_limit: Option<f32>,
    /// Runs per problem and planner, each with its own seed derived from --seed, the planner,
    /// the problem and the run.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    runs: u64,
    /// qrrt-goal, qrrt-star: where the goal bias acts [default: entries].
    #[arg(long, value_enum)]
    bias_design: Option<super::plan::DesignArg>,
    /// qrrt-connect: a bridge round whenever the bridge rounds have spent at most this
    /// percentage of the grow rounds' calls [default: 10].
    #[arg(long, conflicts_with = "bridge_every", value_parser = clap::value_parser!(u16).range(1..=10_000))]
    bridge_percent: Option<u16>,
    /// qrrt-connect: a bridge round after every N grow rounds instead.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    bridge_every: Option<u32>,
    /// qrrt-connect: no direct classical connection attempts (start to goal first, then from
    /// every new node to the other tree's nearest; one call each).
    #[arg(long)]
    no_direct: bool,
    /// qrrt-connect on 3-D maps: RRT-Connect's greedy connection from the other tree toward
    /// each new node (steps of at most the range, one call each) in place of its single
    /// direct attempt.
    #[arg(long, conflicts_with = "no_direct")]
    greedy_connect: bool,
    /// qrrt-star: amplified choose-parent and rewiring (Durr-Hoyer minimum finding).
    #[arg(long)]
    amplified_insert: bool,
    /// pqrrt, parallel-rrt, pqrrt-connect, parallel-rrt-connect: parallel workers P
    /// [default: 8, the authors' code].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=64))]
    workers: Option<u32>,
    /// Also write OMPL's benchmark logs into this folder, one experiment per problem
    /// (`<scenario stem>-<index>.log`, for ompl_benchmark_statistics and Planner Arena).
    #[arg(long)]
    ompl_log: Option<PathBuf>,
}

mod voxel;

pub fn run(mut a: ScenArgs) -> Result<ExitCode, Failure> {
    let stem = a.file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "scen".into());
    // The outputs first, before any problem is read or planned.
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/scen").join(&stem));
    super::out_dir(&out)?;
    if let Some(dir) = &a.ompl_log {
        super::out_dir(dir).map_err(|e| format!("--ompl-log: {e}"))?;
    }
    let map_dir = match &a.map_dir {
        Some(d) => d.clone(),
        None => a.file.parent().map(PathBuf::from).unwrap_or_default(),
    };
    if voxel::is_3dscen(&a.file) {
        return voxel::run(a, &out, &map_dir);
    }
    if a.greedy_connect {
        return Err("--greedy-connect: a space option (.3dscen files, the chain); the plane's q-RRT-Connect makes single direct attempts".into());
    }
    let algos_given = a.algo.take().unwrap_or_else(|| vec![Algo::Rrt, Algo::Qrrt]);
    // RRT*'s tree keeps child links in u16 with one value reserved: 65,535 nodes at most.
    for star in [Algo::RrtStar, Algo::QrrtStar] {
        if algos_given.contains(&star) && a.max_nodes > u64::from(u16::MAX) {
            return Err(format!(
                "--max-nodes {}: {} holds at most {} nodes",
                a.max_nodes,
                star.name(),
                u16::MAX
            )
            .into());
        }
    }
    if algos_given.iter().any(|x| x.is_quantum_goal()) {
        super::plan::quantum_goal_search(Some(a.rule), a.counting_bits)?;
    }
    let (problems, lattices) = scen::load(&a.file, &map_dir)?;
    let mut algos = Vec::new();
    for &algo in &algos_given {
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
        goal_bias: a.goal_bias,
        range: a.range,
        simplify: !a.no_simplify,
        simplify_budget: a.max_simplify_calls,
        time_limit: a.time_limit.map(f64::from),
        runs: a.runs as usize,
        design: a.bias_design.map(Into::into).unwrap_or_default(),
        interleave: super::plan::interleave(a.bridge_percent, a.bridge_every),
        direct: !a.no_direct,
        workers: a.workers.map_or(qrrt_harness::planning::DEFAULT_WORKERS, |w| w as usize),
        amplified: a.amplified_insert,
    };
    let mine = scen::shard(&problems, cfg.shard);
    if mine.is_empty() {
        return Err(format!(
            "--shard {}/{}: no problems in this shard (the file has {})",
            a.shard.0,
            a.shard.1,
            problems.len()
        )
        .into());
    }
    let pool = super::args::pool(a.jobs)?;
    let started = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let total = (mine.len() * cfg.algos.len() * cfg.runs) as u64;
    let bar = super::args::progress(total, "scenario runs");
    let t = Instant::now();
    let results = pool.install(|| scen::run(&cfg, &mine, &lattices, &|| bar.inc(1)));
    bar.finish_and_clear();
    let results = results?;
    let secs = t.elapsed().as_secs_f64();
    let manifest = ScenManifest::of(a.file.display().to_string(), stem.clone(), problems.len(), &cfg);
    emitln(&format!(
        "{} ({secs:.1} s on {} threads)",
        summary_header(&manifest, mine.len()),
        pool.current_num_threads()
    ))?;
    let infeasible = write_outputs(&out, &manifest, &results)?;
    if let Some(dir) = &a.ompl_log {
        let h = log_header(&a.file, started, pool.current_num_threads());
        write_logs(dir, &ompl::problem_logs(&cfg, &results, &h))?;
    }
    if infeasible > 0 {
        return Err(
            format!("{infeasible} tree edges failed the f64 reference: a bug, please report it").into()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The first line of `summary.txt`: what ran (no wall time, so that it depends on the
/// inputs alone).
fn summary_header(m: &ScenManifest, runs: usize) -> String {
    format!(
        "{}: {runs} of {} problems (shard {}/{}), {}, max {} nodes, {} oracle calls, goal radius {}, seed {}",
        m.file,
        m.problems,
        m.config.shard.0,
        m.config.shard.1,
        m.planners.join(", "),
        m.config.max_nodes,
        m.config.max_oracle_calls,
        m.config.goal_radius,
        m.config.seed
    )
}

/// Print the summary by groups of 10 buckets and write a scenario run's folder: `run.json`,
/// `summary.txt` (by 10 buckets and by bucket), `results.json`, `results.csv`,
/// `timings.json` and the two plots. `qrrt scen` and `qrrt merge` both end here, so a merged
/// run's files are the unsharded run's. Returns the infeasible edges.
pub fn write_outputs(out: &Path, m: &ScenManifest, results: &[ScenResult]) -> Result<u64, Failure> {
    let rows = scen::summarize(results, 1);
    let grouped = scen::summarize(results, 10);
    emit(&scen::table(&grouped, true))?;
    let runs = results.iter().map(|r| r.problem.index).collect::<std::collections::BTreeSet<_>>().len();
    let header = summary_header(m, runs);
    write_file(
        &out.join("summary.txt"),
        format!(
            "{header}\n\nby 10 buckets:\n{}\nby bucket:\n{}",
            scen::table(&grouped, false),
            scen::table(&rows, false)
        )
        .as_bytes(),
    )?;
    write_file(&out.join("run.json"), to_json(m)?.as_bytes())?;
    write_file(&out.join("results.json"), to_json(results)?.as_bytes())?;
    let seconds: Vec<f64> = results.iter().map(|r| r.time_s).collect();
    write_file(&out.join("timings.json"), to_json(&seconds)?.as_bytes())?;
    write_file(&out.join("results.csv"), scen::csv(results).as_bytes())?;
    scen::plot(
        &rows,
        &out.join("success.svg"),
        &format!("{}: solved share by bucket", m.stem),
        "solved share",
        false,
        |r| r.solved as f64 / r.runs.max(1) as f64,
    )?;
    scen::plot(
        &rows,
        &out.join("oracle_calls.svg"),
        &format!("{}: mean oracle calls by bucket", m.stem),
        "oracle calls (all runs)",
        true,
        |r| r.mean_oracle_calls,
    )?;
    let infeasible: u64 = results.iter().map(|r| r.infeasible_edges).sum();
    emitln(&format!(
        "wrote {}/{{run.json, summary.txt, results.json, results.csv, timings.json, success.svg, oracle_calls.svg}}; \
         {infeasible} infeasible edges",
        out.display()
    ))?;
    Ok(infeasible)
}

/// The run-level facts of a scenario file's OMPL logs.
pub(super) fn log_header(file: &Path, started: u64, threads: usize) -> LogHeader {
    LogHeader {
        host: host_name(),
        started,
        scen: file.display().to_string(),
        stem: file.file_stem().map_or_else(|| "scen".into(), |s| s.to_string_lossy().into_owned()),
        threads,
    }
}

/// Write each `(file name, text)` log into `dir` and say how many.
pub(super) fn write_logs(dir: &Path, logs: &[(String, String)]) -> Result<(), Failure> {
    for (name, text) in logs {
        write_file(&dir.join(name), text.as_bytes())?;
    }
    emitln(&format!(
        "wrote {} OMPL benchmark logs (one experiment per problem) in {}",
        logs.len(),
        dir.display()
    ))
}

/// The machine's name for OMPL's `Running on` line (`UNKNOWN` when it has none).
fn host_name() -> String {
    std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "UNKNOWN".into())
}
