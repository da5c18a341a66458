//! `qrrt experiment`: the paper's sections V-B and V-C (the main job).

use super::args::GeneratorArg;
use super::plan::{MetricArg, RuleArg};
use super::Failure;
use super::{emit, emitln, to_json, write_file};
use clap::{Args, ValueEnum};
use qrrt_harness::io::shard::Manifest;
use qrrt_harness::jobs::experiment::{self, CaseResult, ExperimentConfig};
use qrrt_harness::planning::{QrrtRule, MAX_PLAN_QUBITS};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// A q-RRT rule for the experiment: any of `qrrt plan`'s except `l1`, which needs an L1
/// distance (use `qrrt plan` for section V-D's variant).
pub(crate) fn experiment_rule(s: &str) -> Result<RuleArg, Failure> {
    match RuleArg::from_str(s, true)? {
        RuleArg::L1 => Err("the l1 rule needs an L1 distance; use `qrrt plan --rule l1`".into()),
        rule => Ok(rule),
    }
}

mod voxel;

/// `--dim`: a dimension this build has.
fn dimension(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(d @ 2..=4) => Ok(d),
        _ => Err(format!("{s}: this build has lattices of D = 2, 3 and 4")),
    }
}

#[derive(Args)]
pub struct ExperimentArgs {
    /// Lattice dimension D (SPEC 7): 2, the paper's plane, or 3 and 4 (q-RRT against RRT on
    /// D-dimensional random lattices; rules adaptive, exact, counting and bbht).
    #[arg(long, default_value_t = 2, value_parser = dimension)]
    dim: usize,
    /// Lattice side L (1 to 4096) [default: 72; 24 at D = 3, 12 at D = 4].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4096))]
    size: Option<u32>,
    /// Tree size M (1 to 4096).
    #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u64).range(1..=4096))]
    nodes: u64,
    /// Database qubits, comma-separated (e.g. 8,9 for section V-C).
    #[arg(long, value_delimiter = ',', default_value = "9")]
    qubits: Vec<u32>,
    /// q-RRT iteration rules, comma-separated, run on the same cases and seeds: paper,
    /// reference, line10, p2, fitted, exact, counting (7 bits), bbht, adaptive.
    /// [default: reference; adaptive at D = 3 and 4]
    #[arg(long, value_delimiter = ',', value_parser = experiment_rule)]
    rule: Option<Vec<RuleArg>>,
    /// Concentrations, comma-separated, each in [0, 1] [default: 0.45,...,0.7 by 0.05; at
    /// D = 3 0.3,0.4,0.5,0.6,0.65; at D = 4 0.4,0.5,0.6,0.7,0.75].
    #[arg(long, value_delimiter = ',', value_parser = super::args::probability)]
    concentrations: Option<Vec<f32>>,
    /// Cases per concentration (1 to 100000) [default: 2000, which brings the SE of the q-RRT
    /// mean to about 0.5 % over the sweep and 1.6 % at each r (the paper ran 50)].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    cases: Option<u64>,
    /// Master seed.
    #[arg(long, default_value_t = 2023, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// Skip classical RRT.
    #[arg(long)]
    no_rrt: bool,
    /// Real maps instead of random lattices, comma-separated `.map` files (or `shared` for
    /// every map in ../shared/maps): random starts in each map's largest component, --cases
    /// per map. Not with --size or --concentrations.
    #[arg(long, value_delimiter = ',', conflicts_with_all = ["size", "concentrations"])]
    maps: Vec<PathBuf>,
    /// Nearest-parent metric of both planners: l2 (Euclidean, as the paper states) or l1 (what
    /// the authors' code ran).
    #[arg(long, value_enum, default_value_t = MetricArg::L2)]
    metric: MetricArg,
    /// --rule fitted: Eq. pstar coefficients from a JSON file {a, b, c, d, f} (what
    /// `qrrt report` writes to lti_coefficients.json) instead of the built-in fit.
    #[arg(long)]
    coefficients: Option<PathBuf>,
    /// Random-lattice model: exact (round(r L^2) blocked cells, the default), bernoulli, or
    /// authors (floor(r L^2), never the corners: what the authors' code ran).
    #[arg(long, value_enum, default_value_t = GeneratorArg::Exact)]
    generator: GeneratorArg,
    /// Run shard K of N (1 <= K <= N): every N-th (r, case) pair from the K-th. Merge the
    /// shards' folders with `qrrt merge`; the result equals the unsharded run byte for byte.
    #[arg(long, value_parser = super::args::shard, default_value = "1/1", conflicts_with = "maps")]
    shard: (usize, usize),
    /// --rule adaptive: the share of each posterior grid point's weight that drifts to its
    /// neighbours after each round, in [0, 1] (docs/adaptive.md).
    #[arg(long, value_parser = super::args::probability, allow_hyphen_values = true)]
    drift: Option<f32>,
    /// --rule adaptive: the posterior standard deviations added to each k's success
    /// probability when k is chosen, >= 0 (docs/adaptive.md).
    #[arg(long, value_parser = super::args::non_negative, allow_hyphen_values = true)]
    optimism: Option<f32>,
    /// Parallel workers P: q-RRT runs as Pq-RRT and RRT as parallel RRT with P
    /// workers each; the table and summary.csv give the mean parallel depth. Not with --maps.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=64), conflicts_with = "maps")]
    workers: Option<u32>,
    /// Output folder.
    #[arg(long, default_value = "out/experiment")]
    out: PathBuf,
}

/// `qrrt experiment --maps ...`: the rules compared on real maps.
fn run_maps(a: &ExperimentArgs, cfg: &ExperimentConfig) -> Result<ExitCode, Failure> {
    let mut paths = Vec::new();
    for p in &a.maps {
        if p.as_os_str() == "shared" {
            let shared = qrrt_harness::io::maps::shared_maps();
            if shared.is_empty() {
                return Err("--maps shared: ../shared/maps not found (set QRRT_SHARED_MAPS)".into());
            }
            paths.extend(shared);
        } else {
            paths.push(p.clone());
        }
    }
    let mut maps = Vec::new();
    for p in &paths {
        let name = p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        maps.push((name, qrrt_harness::io::maps::load(p)?));
    }
    let out = &a.out;
    super::out_dir(out)?;
    let bar = super::args::progress(maps.len() as u64 * cfg.cases as u64, "maps cases");
    let t = std::time::Instant::now();
    let results = experiment::run_maps(&maps, cfg, &|| bar.inc(1))?;
    bar.finish_and_clear();
    emitln(&format!(
        "q-RRT rules on {} maps, M = {}, {} random starts per map, seed {} ({:.1} s on {} threads)",
        maps.len(),
        a.nodes,
        cfg.cases,
        a.seed,
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    ))?;
    emit(&experiment::maps_table(&results))?;
    let json = serde_json::to_string_pretty(&results)?;
    write_file(&out.join("maps.json"), json.as_bytes())?;
    emitln(&format!("wrote {}/maps.json", out.display()))?;
    Ok(ExitCode::SUCCESS)
}

pub fn run(a: ExperimentArgs) -> Result<ExitCode, Failure> {
    if a.dim != 2 {
        return voxel::run(&a);
    }
    let size = a.size.unwrap_or(72);
    let cases = a.cases.unwrap_or(2000);
    super::out_dir(&a.out)?;
    if let Some(q) = a.qubits.iter().find(|&&q| q > MAX_PLAN_QUBITS) {
        return Err(format!("--qubits {q} is over {MAX_PLAN_QUBITS}").into());
    }
    let mut rules: Vec<_> =
        a.rule.as_deref().unwrap_or(&[RuleArg::Reference]).iter().map(|r| r.rule(7)).collect();
    super::args::with_coefficients(&mut rules, a.coefficients.as_deref())?;
    let cfg = ExperimentConfig {
        size,
        nodes: a.nodes as usize,
        qubits: a.qubits.clone(),
        rules,
        concentrations: a.concentrations.clone().unwrap_or_else(|| vec![0.45, 0.5, 0.55, 0.6, 0.65, 0.7]),
        cases: cases as usize,
        seed: a.seed,
        rrt: !a.no_rrt,
        metric: a.metric.into(),
        generator: a.generator.into(),
        shard: a.shard,
        adaptive: {
            let d = qrrt_kernel::planner::adaptive::AdaptiveConfig::default();
            qrrt_kernel::planner::adaptive::AdaptiveConfig {
                drift: a.drift.unwrap_or(d.drift),
                optimism: a.optimism.unwrap_or(d.optimism),
            }
        },
        workers: a.workers.map(|w| w as usize),
    };
    if cfg.workers.is_some() && cfg.rules.contains(&QrrtRule::Bbht) {
        return Err(
            "--workers with --rule bbht: parallel workers share one k per database; use another rule".into(),
        );
    }
    if (a.drift.is_some() || a.optimism.is_some()) && !cfg.rules.contains(&QrrtRule::Adaptive) {
        return Err("--drift and --optimism apply to --rule adaptive only".into());
    }
    if !a.maps.is_empty() {
        return run_maps(&a, &cfg);
    }
    let jobs = experiment::shard_jobs(&cfg).len() as u64;
    let bar = super::args::progress(jobs, &format!("L={size} M={} cases", a.nodes));
    let t = std::time::Instant::now();
    let results = experiment::run(&cfg, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let shard =
        if cfg.shard == (1, 1) { String::new() } else { format!(", shard {}/{}", cfg.shard.0, cfg.shard.1) };
    emitln(&format!(
        "{}, L = {}, M = {}, {} parent, rule {}, {} cases per r{shard}, seed {} ({:.1} s on {} threads)",
        match cfg.workers {
            Some(w) => format!("Pq-RRT vs parallel RRT, P = {w} workers"),
            None => "q-RRT vs RRT".to_string(),
        },
        size,
        a.nodes,
        match cfg.metric {
            qrrt_kernel::planner::Metric::L1 => "L1",
            _ => "Euclidean",
        },
        cfg.rules.iter().map(|r| r.name()).collect::<Vec<_>>().join(","),
        cases,
        a.seed,
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    ))?;
    write_outputs(&a.out, &Manifest::of(&cfg), &results)?;
    Ok(ExitCode::SUCCESS)
}

/// Print the table and write a run's folder: `run.json`, `results.json`, `timings.json`,
/// `summary.csv`, `timing.csv` and (when cases ran) the two figures. `qrrt experiment` and
/// `qrrt merge` both end here, so a merged run's files are the unsharded run's.
pub fn write_outputs(out: &Path, manifest: &Manifest, results: &[CaseResult]) -> Result<(), Failure> {
    super::out_dir(out)?;
    let rows = experiment::summarize(results, &manifest.config.concentrations);
    emit(&experiment::table(&rows))?;
    write_file(&out.join("run.json"), to_json(manifest)?.as_bytes())?;
    write_file(&out.join("results.json"), to_json(results)?.as_bytes())?;
    let seconds: Vec<f64> = results.iter().map(|c| c.seconds).collect();
    write_file(&out.join("timings.json"), to_json(&seconds)?.as_bytes())?;
    write_file(&out.join("summary.csv"), experiment::csv(&rows).as_bytes())?;
    write_file(&out.join("timing.csv"), experiment::timing_csv(&rows).as_bytes())?;
    let files = "run.json, results.json, timings.json, summary.csv, timing.csv";
    if rows.iter().any(|r| !r.r.is_nan() && r.runs > 0) {
        experiment::plot(
            &rows,
            &out.join("oracle_calls.svg"),
            "Mean oracle calls to build the tree",
            "oracle calls",
            experiment::calls_of,
        )?;
        experiment::plot(
            &rows,
            &out.join("run_time.svg"),
            "Mean planning time per case (simulated QAA)",
            "ms",
            experiment::ms_of,
        )?;
        emitln(&format!("wrote {}/{{{files}, oracle_calls.svg, run_time.svg}}", out.display()))
    } else {
        emitln(&format!("no cases ran: wrote {}/{{{files}}} and no figures", out.display()))
    }
}
