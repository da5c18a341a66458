//! `qrrt figure pstar` (Fig. pstarest, section V-A) and `qrrt figure l1` (Fig.
//! L1Connectivity, section V-D).

use super::args::probability;
use super::emitln;
use super::Failure;
use clap::{Args, Subcommand};
use qrrt_harness::jobs::experiment;
use qrrt_kernel::theory::{self, PStarCoefficients};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct FigureArgs {
    #[command(subcommand)]
    which: FigureCommand,
}

#[derive(Subcommand)]
enum FigureCommand {
    /// When q-RRT pays: RRT's oracle calls over q-RRT's against the measured reachable share,
    /// for the exact, bbht, adaptive and reference rules, on random lattices (r from 0.1 to
    /// 0.7) and every map in ../shared/maps, with the ideal curve and its break-even share.
    Advantage {
        /// Lattice side L of the random lattices.
        #[arg(long, default_value_t = 72, value_parser = clap::value_parser!(u32).range(1..=4096))]
        size: u32,
        /// Concentrations of the random lattices.
        #[arg(long, value_delimiter = ',', default_value = "0.1,0.2,0.3,0.4,0.5,0.6,0.7", value_parser = probability)]
        concentrations: Vec<f32>,
        /// Cases per concentration (1 to 100000).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        cases: u64,
        /// Random starts per shared map (0 to 100000; 0 leaves the maps out).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(0..=100_000))]
        map_cases: u64,
        /// Tree size M (2 to 4096: a one-node tree builds no database, so it has no share and
        /// no advantage).
        #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u64).range(2..=4096))]
        nodes: u64,
        /// Database qubits n (at most 20).
        #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..=20))]
        qubits: u32,
        /// Seed.
        #[arg(long, default_value_t = 2023, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
    /// When the goal-directed quantum planners pay: per scenario set, qrrt-connect's and
    /// qrrt-goal's oracle calls over the best RRT-Connect's (qrrt's own or OMPL's), problem by
    /// problem, against the realised share of their amplified search, with the ideal curve.
    GoalAdvantage {
        /// A scenario set: NAME=DIR, DIR a `qrrt scen` output folder with rrt-connect and
        /// qrrt-connect or qrrt-goal runs (repeat for more sets).
        #[arg(long = "set", value_parser = named_path, required = true)]
        sets: Vec<(String, PathBuf)>,
        /// OMPL's runs of a set: NAME=FILE, FILE JSON lines of bench/ompl/ompl_scen.py.
        #[arg(long = "ompl", value_parser = named_path)]
        ompl: Vec<(String, PathBuf)>,
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
    /// Pq-RRT's efficiency: Pq-RRT and parallel RRT at P = 1, 2, 4, 8, 16
    /// workers (P = 1: q-RRT and RRT) on random lattices: nodes per total oracle call and per
    /// unit of parallel depth (parallel.svg, parallel.md, parallel.json) and where the nodes
    /// land (parallel_heatmap.svg).
    Parallel {
        /// Lattice side L.
        #[arg(long, default_value_t = 72, value_parser = clap::value_parser!(u32).range(2..=4096))]
        size: u32,
        /// Concentration r.
        #[arg(long, default_value_t = 0.3, value_parser = probability)]
        concentration: f32,
        /// Tree size M (2 to 4096).
        #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u64).range(2..=4096))]
        nodes: u64,
        /// Database qubits n (at most 20).
        #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..=20))]
        qubits: u32,
        /// Pq-RRT's rule (as `qrrt experiment --rule`; not bbht, whose k is not shared).
        #[arg(long, default_value = "reference", value_parser = super::experiment::experiment_rule)]
        rule: super::plan::RuleArg,
        /// Worker counts (1 to 64 each).
        #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16", value_parser = clap::value_parser!(u32).range(1..=64))]
        workers: Vec<u32>,
        /// Cases (1 to 100000).
        #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        cases: u64,
        /// Seed.
        #[arg(long, default_value_t = 2024, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
    /// Fig. pstarest: share of reachable entries in a fresh 2^n database after an M-node tree,
    /// over random lattices, with p*(r, L) and p2*(r, L, M) marked.
    Pstar {
        /// Lattice side L.
        #[arg(long, default_value_t = 32)]
        size: u32,
        /// Concentration r.
        #[arg(long, default_value_t = 0.6, value_parser = probability)]
        concentration: f32,
        /// Tree size M (1 to 64).
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=64))]
        nodes: u32,
        /// Database qubits n (at most 20).
        #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u32).range(0..=20))]
        qubits: u32,
        /// Random cases (1 to 100000).
        #[arg(long, default_value_t = 250, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        cases: u64,
        /// Seed.
        #[arg(long, default_value_t = 2023, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
    /// Fig. L1Connectivity: measured same-component and LTI-reachable shares at L1 distance D,
    /// against Eq. (L1).
    L1 {
        /// Lattice side L.
        #[arg(long, default_value_t = 72)]
        size: u32,
        /// Concentrations, each in [0, 1].
        #[arg(long, value_delimiter = ',', default_value = "0.45,0.5,0.55,0.6,0.65,0.7", value_parser = probability)]
        concentrations: Vec<f32>,
        /// L1 distances, each positive.
        #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5,6,8,10,12", value_parser = super::args::positive)]
        distances: Vec<f32>,
        /// Random lattices per concentration (1 to 10000).
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        lattices: u64,
        /// Pairs per lattice and distance (1 to 10000000).
        #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
        pairs: u64,
        /// Start from a uniform free point of any component (the paper's "free-random point")
        /// instead of one of the largest component.
        #[arg(long)]
        any_free: bool,
        /// Seed.
        #[arg(long, default_value_t = 2023, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
    },
}

/// `NAME=PATH`.
fn named_path(s: &str) -> Result<(String, PathBuf), Failure> {
    match s.split_once('=') {
        Some((name, path)) if !name.is_empty() && !path.is_empty() => {
            Ok((name.to_string(), PathBuf::from(path)))
        }
        _ => Err(format!("expected NAME=PATH, got {s:?}").into()),
    }
}

pub fn run(a: FigureArgs) -> Result<ExitCode, Failure> {
    match a.which {
        FigureCommand::Parallel { size, concentration, nodes, qubits, rule, workers, cases, seed, out } => {
            use qrrt_harness::jobs::parallel;
            super::out_dir(&out)?;
            if rule == super::plan::RuleArg::Bbht {
                return Err("--rule bbht: parallel workers share one k per database; use another rule".into());
            }
            let cfg = parallel::ParallelConfig {
                size,
                concentration,
                nodes: nodes as usize,
                qubits,
                rule: rule.rule(7),
                workers: workers.iter().map(|&w| w as usize).collect(),
                cases: cases as usize,
                seed,
            };
            let bar = super::args::progress(cases, "figure parallel cases");
            let (rows, offsets) = parallel::run(&cfg, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let table = parallel::table(&rows);
            super::emit(&table)?;
            super::write_file(&out.join("parallel.md"), table.as_bytes())?;
            let json = super::to_json(&serde_json::json!({ "config": cfg, "rows": rows }))?;
            super::write_file(&out.join("parallel.json"), json.as_bytes())?;
            parallel::plot(&rows, &cfg, &out.join("parallel.svg"))?;
            parallel::heatmap(&rows, &offsets, &cfg, &out.join("parallel_heatmap.svg"))?;
            emitln(&format!(
                "wrote {0}/parallel.svg, parallel_heatmap.svg, parallel.md, parallel.json",
                out.display()
            ))?;
        }
        FigureCommand::GoalAdvantage { sets, ompl, out } => {
            use qrrt_harness::jobs::goal_advantage;
            for (name, _) in &ompl {
                if !sets.iter().any(|(s, _)| s == name) {
                    return Err(format!("--ompl {name}=...: no --set named {name}").into());
                }
            }
            super::out_dir(&out)?;
            let mut all_rows = Vec::new();
            for (name, dir) in &sets {
                let file = dir.join("results.json");
                let text = std::fs::read_to_string(&file)
                    .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
                let results: Vec<qrrt_harness::jobs::scen::ScenResult> =
                    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
                let mut runs = Vec::new();
                for (_, f) in ompl.iter().filter(|(s, _)| s == name) {
                    runs.extend(goal_advantage::read_ompl(f)?);
                }
                let (points, rows) = goal_advantage::set_points(name, &results, &runs)?;
                let svg = out.join(format!("goal_advantage_{name}.svg"));
                goal_advantage::plot(name, &points, &rows, &svg)?;
                emitln(&format!("wrote {}", svg.display()))?;
                all_rows.extend(rows);
            }
            let table = goal_advantage::table(&all_rows);
            super::write_file(&out.join("goal_advantage.md"), table.as_bytes())?;
            super::emit(&table)?;
        }
        FigureCommand::Advantage { size, concentrations, cases, map_cases, nodes, qubits, seed, out } => {
            use qrrt_harness::jobs::advantage;
            super::out_dir(&out)?;
            let cfg = experiment::ExperimentConfig {
                size,
                nodes: nodes as usize,
                qubits: vec![qubits],
                concentrations: concentrations.clone(),
                cases: cases as usize,
                seed,
                ..Default::default()
            };
            let shared = if map_cases > 0 { qrrt_harness::io::maps::shared_maps() } else { Vec::new() };
            if map_cases > 0 && shared.is_empty() {
                super::warn(
                    "figure advantage: ../shared/maps not found (set QRRT_SHARED_MAPS): random lattices only"
                        .into(),
                );
            }
            let mut maps = Vec::new();
            for p in &shared {
                let name = p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
                maps.push((name, qrrt_harness::io::maps::load(p)?));
            }
            let total = cases * concentrations.len() as u64 + map_cases * maps.len() as u64;
            let bar = super::args::progress(total, "figure advantage cases");
            let mut points = advantage::random_points(&cfg, &|| bar.inc(1))?;
            if !maps.is_empty() {
                let map_cfg = experiment::ExperimentConfig { cases: map_cases as usize, ..cfg.clone() };
                points.extend(advantage::map_points(&maps, &map_cfg, &|| bar.inc(1))?);
            }
            bar.finish_and_clear();
            emitln(&format!(
                "RRT calls over q-RRT calls, M = {nodes}, n = {qubits}; ideal (1/p) / (pi/4 sqrt(1/p) + 1) crosses 1 at p = {:.3}",
                advantage::breakeven()
            ))?;
            super::emit(&advantage::table(&points))?;
            let json = serde_json::to_string_pretty(&points)?;
            super::write_file(&out.join("advantage.json"), json.as_bytes())?;
            let path = out.join("advantage.svg");
            advantage::plot(&points, &path)?;
            emitln(&format!("wrote {} and advantage.json", path.display()))?;
        }
        FigureCommand::Pstar { size, concentration, nodes, qubits, cases, seed, out } => {
            super::out_dir(&out)?;
            let bar = super::args::progress(cases, "figure pstar cases");
            let shares = experiment::pstar_shares(
                size,
                concentration,
                nodes as usize,
                qubits,
                cases as usize,
                seed,
                &|| bar.inc(1),
            )?;
            bar.finish_and_clear();
            let l = size as f32;
            let p1 = theory::p_star(concentration, l, PStarCoefficients::PAPER)?;
            let p2 = theory::p2_star(concentration, l, nodes, PStarCoefficients::PAPER)?;
            let mean = shares.iter().sum::<f64>() / shares.len().max(1) as f64;
            let above = shares.iter().filter(|&&s| s > f64::from(p2)).count();
            emitln(&format!(
                "L = {size}, r = {concentration}, M = {nodes}, 2^{qubits} entries, {cases} cases: mean reachable share {mean:.4}, \
                 p* = {p1:.4}, p2* = {p2:.4}; {above} cases above p2*"
            ))?;
            let path = out.join("pstar.svg");
            experiment::plot_pstar(
                &shares,
                f64::from(p1),
                f64::from(p2),
                &path,
                &format!(
                    "Reachable share of a 2^{qubits} database, L = {size}, r = {concentration}, M = {nodes}"
                ),
            )?;
            emitln(&format!("wrote {}", path.display()))?;
        }
        FigureCommand::L1 { size, concentrations, distances, lattices, pairs, any_free, seed, out } => {
            // No two cells of an L x L lattice are farther apart than 2 L in L1 (larger
            // distances overflowed the plot).
            let farthest = 2.0 * size as f32;
            if let Some(d) = distances.iter().find(|&&d| d > farthest) {
                return Err(format!(
                    "--distances {d}: no two points of a {size} x {size} lattice are more than {farthest} apart in L1"
                ).into());
            }
            super::out_dir(&out)?;
            let bar = super::args::progress(
                (concentrations.len() * distances.len()) as u64,
                "figure l1 (r, D) points",
            );
            let rows = experiment::l1_connectivity(
                size,
                &concentrations,
                &distances,
                lattices as usize,
                pairs as usize,
                any_free,
                seed,
                &|| bar.inc(1),
            )?;
            bar.finish_and_clear();
            emitln("    r     D   same component   LTI reachable   Eq. L1")?;
            for (r, d, reach, conn) in &rows {
                let model = theory::l1_connectivity(*r, *d)?;
                // Eq. L1 grows with D for r < 0.392 and passes 1: no share there.
                let model =
                    if model <= 1.0 { format!("{model:8.4}") } else { "     > 1 (outside the fit)".into() };
                emitln(&format!("{r:5.2} {d:5.1} {conn:16.4} {reach:15.4} {model}"))?;
            }
            let path = out.join("l1_connectivity.svg");
            experiment::plot_l1(&rows, &path)?;
            emitln(&format!("wrote {}", path.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
