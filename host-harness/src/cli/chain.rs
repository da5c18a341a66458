//! `qrrt chain`: OMPL's kinematic-chain benchmark (SPEC 8) with qrrt's planners: results
//! the way `qrrt scen` writes them, a summary table, OMPL's log and an SVG of one run.

use super::{emit, emitln, to_json, write_file, Failure};
use clap::Args;
use qrrt_harness::io::chain_svg::chain_svg;
use qrrt_harness::io::ompl::LogHeader;
use qrrt_harness::io::ompl_chain::chain_log;
use qrrt_harness::jobs::chain::{self, ChainConfig};
use qrrt_harness::planning::registry::{self, Surface};
use qrrt_harness::planning::Algo;
use qrrt_kernel::space::chain::{ChainState, KinematicChain, MAX_LINKS};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The defaults run in seconds: d = 10, 5 runs, 200,000 calls each.
#[derive(Args)]
pub struct ChainArgs {
    /// Links d (2 to the build's 32).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(2..=MAX_LINKS as u64))]
    links: u64,
    /// Planners, comma-separated.
    #[arg(long, value_parser = registry::goal_parser(Surface::Space), value_delimiter = ',', default_value = "rrt-connect,qrrt-connect")]
    algo: Vec<Algo>,
    /// qrrt-connect: RRT-Connect's greedy connection from the other tree toward each new node
    /// (steps of at most the range, one call each) in place of its single direct attempt.
    #[arg(long)]
    greedy_connect: bool,
    /// Runs per planner.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    runs: u64,
    /// Master seed.
    #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// Oracle-call budget of each run (motion and state checks, Grover iterates).
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
    max_oracle_calls: u64,
    /// Most nodes per tree.
    #[arg(long, default_value_t = 65_536, value_parser = clap::value_parser!(u64).range(2..=65_536))]
    max_nodes: u64,
    /// Database qubits n of the quantum planners.
    #[arg(long, default_value_t = 6, value_parser = clap::value_parser!(u32).range(1..=12))]
    qubits: u32,
    /// Wall-clock limit of each run, in seconds.
    #[arg(long, value_parser = super::args::seconds, allow_hyphen_values = true)]
    time_limit: Option<f32>,
    /// Goal bias of rrt and qrrt-goal [default: 0.05, OMPL's].
    #[arg(long, value_parser = super::args::probability, allow_hyphen_values = true)]
    goal_bias: Option<f32>,
    /// Range [default: 0.2 x 2 pi sqrt(d), OMPL's].
    #[arg(long, value_parser = super::args::positive, allow_hyphen_values = true)]
    range: Option<f32>,
    /// The configuration space: `chain` is OMPL's demo (KinematicChainSpace: the chain
    /// distance, short-way interpolation); `linear` is RealVectorStateSpace over the angles
    /// (Euclidean distance, straight interpolation), what OMPL's Python bindings run.
    #[arg(long, value_enum, default_value_t = SpaceArg::Chain)]
    space: SpaceArg,
    /// Worker threads [default: all cores]. Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    jobs: Option<u64>,
    /// Output folder [default: out/chain/dD, D the links].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write OMPL's benchmark log to this file (experiment KinematicChain-d, d the links).
    #[arg(long)]
    ompl_log: Option<PathBuf>,
    /// Instead of planning, write N random motions and the kernel's answers to
    /// DIR/motions.csv (`a_0..a_{d-1}, b_0..b_{d-1}, valid`; bench/chain's agreement check).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    dump_motions: Option<u64>,
    /// Also draw the first solved run of the first planner (or its start and goal) here.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// `--space`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SpaceArg {
    Chain,
    Linear,
}

pub fn run(a: ChainArgs) -> Result<ExitCode, Failure> {
    let links = a.links as usize;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("out/chain/d{links}")));
    super::out_dir(&out)?;
    for f in [&a.ompl_log, &a.svg].into_iter().flatten() {
        super::out_file(f)?;
    }
    if let Some(n) = a.dump_motions {
        let rows = chain::random_motions(links, a.space == SpaceArg::Linear, n as usize, a.seed)?;
        let mut text = String::with_capacity(rows.len() * links * 24);
        let head: Vec<String> =
            (0..links).map(|i| format!("a{i}")).chain((0..links).map(|i| format!("b{i}"))).collect();
        text += &head.join(",");
        text += ",valid\n";
        for (x, y, ok) in &rows {
            for v in x.iter().chain(y) {
                text += &format!("{v:?},");
            }
            text += if *ok { "1\n" } else { "0\n" };
        }
        write_file(&out.join("motions.csv"), text.as_bytes())?;
        let valid = rows.iter().filter(|r| r.2).count();
        emitln(&format!(
            "wrote {} motions ({valid} valid) to {}",
            rows.len(),
            out.join("motions.csv").display()
        ))?;
        return Ok(ExitCode::SUCCESS);
    }
    let mut algos = Vec::new();
    for &algo in &a.algo {
        if !chain::runs(algo) {
            return Err(chain::ChainRunError::Algo(algo.name()).into());
        }
        if !algos.contains(&algo) {
            algos.push(algo);
        }
    }
    let cfg = ChainConfig {
        links,
        algos,
        runs: a.runs as usize,
        seed: a.seed,
        max_oracle_calls: a.max_oracle_calls,
        max_nodes: a.max_nodes as usize,
        qubits: a.qubits,
        time_limit: a.time_limit.map(f64::from),
        goal_bias: a.goal_bias,
        range: a.range,
        linear: a.space == SpaceArg::Linear,
        greedy: a.greedy_connect,
    };
    let kchain = KinematicChain::horn(links)?;
    let pool = super::args::pool(a.jobs)?;
    let started = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let bar = super::args::progress((cfg.algos.len() * cfg.runs) as u64, "chain runs");
    let t = Instant::now();
    let results = pool.install(|| chain::run_all(&cfg, &|| bar.inc(1)));
    bar.finish_and_clear();
    let results = results?;
    let rows = chain::summarize(&cfg, &results);
    let table = chain::table(links, &rows);
    emit(&table)?;
    let secs = t.elapsed().as_secs_f64();
    write_file(&out.join("summary.txt"), table.as_bytes())?;
    write_file(&out.join("results.json"), to_json(&results)?.as_bytes())?;
    write_file(&out.join("results.csv"), chain::csv(&kchain, &results).as_bytes())?;
    let seconds: Vec<f64> = results.iter().map(|r| r.time_s).collect();
    write_file(&out.join("timings.json"), to_json(&seconds)?.as_bytes())?;
    if let Some(f) = &a.ompl_log {
        let host = std::fs::read_to_string("/etc/hostname")
            .ok()
            .map(|h| h.trim().to_string())
            .filter(|h| !h.is_empty())
            .unwrap_or_else(|| "UNKNOWN".into());
        let h = LogHeader {
            host,
            started,
            scen: format!("chain-{links}"),
            stem: format!("chain-{links}"),
            threads: pool.current_num_threads(),
        };
        write_file(f, chain_log(&cfg, &results, &h).as_bytes())?;
    }
    if let Some(f) = &a.svg {
        let first = cfg.algos.first().map(|a| a.name()).unwrap_or_default();
        let run = results.iter().find(|r| r.planner == first && r.solved);
        let path: Vec<ChainState> = run
            .map(|r| {
                r.path
                    .iter()
                    .map(|s| {
                        let mut st = [0.0f32; MAX_LINKS];
                        st.iter_mut().zip(s).for_each(|(o, v)| *o = *v);
                        st
                    })
                    .collect()
            })
            .unwrap_or_default();
        let title = match run {
            Some(r) => format!(
                "kinematic chain d = {links}: {} run {}, {} oracle calls",
                r.planner, r.run, r.oracle_calls
            ),
            None => format!("kinematic chain d = {links}: {first} solved no run"),
        };
        write_file(f, chain_svg(&kchain, cfg.linear, &path, &title).as_bytes())?;
    }
    let infeasible: u64 = results.iter().map(|r| r.infeasible_edges).sum();
    emitln(&format!(
        "wrote {}/{{summary.txt, results.json, results.csv, timings.json}}{}{} in {secs:.1} s; {infeasible} infeasible edges",
        out.display(),
        a.ompl_log.as_ref().map_or(String::new(), |f| format!(", {}", f.display())),
        a.svg.as_ref().map_or(String::new(), |f| format!(", {}", f.display())),
    ))?;
    Ok(if infeasible > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}
