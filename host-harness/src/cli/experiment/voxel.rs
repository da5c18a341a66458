//! `qrrt experiment --dim 3` (and 4): the paper's experiment on D-dimensional random lattices
//! (SPEC 7), with one-line refusals of what only the plane has.

use super::super::plan::{MetricArg, RuleArg};
use super::super::{emit, emitln, to_json, write_file, Failure};
use super::ExperimentArgs;
use clap::ValueEnum;
use qrrt_harness::io::voxels::HOST_MAX_VOXELS;
use qrrt_harness::jobs::voxel_experiment::{self as vx, VoxelExperimentConfig};
use qrrt_harness::planning::MAX_PLAN_QUBITS;
use qrrt_kernel::planner::adaptive::AdaptiveConfig;
use qrrt_kernel::planner::quantum::qround::Search;
use std::process::ExitCode;

/// The first option a D-dimensional sweep cannot take, with why.
fn refusal(a: &ExperimentArgs) -> Option<String> {
    let d = a.dim;
    let plane_only: [(bool, &str); 5] = [
        (!a.maps.is_empty(), "--maps (the Moving AI maps are 2-D; run `qrrt scen` on a .3dscen)"),
        (a.workers.is_some(), "--workers (Pq-RRT runs on the plane only)"),
        (matches!(a.metric, MetricArg::L1), "--metric l1 (the space planners use the Euclidean distance)"),
        (a.coefficients.is_some(), "--coefficients (the fitted rule is a 2-D fit)"),
        (a.shard != (1, 1), "--shard (not written for D > 2 yet)"),
    ];
    if let Some((_, what)) = plane_only.iter().find(|(on, _)| *on) {
        return Some(format!("--dim {d}: {what}"));
    }
    if let Some(r) = a.rule.iter().flatten().find(|r| !r.is_model_free()) {
        let name = r.to_possible_value().map(|v| v.get_name().to_string()).unwrap_or_default();
        return Some(format!(
            "--dim {d} --rule {name}: D-dimensional lattices take adaptive, exact, counting or bbht (paper, reference, line10, p2, fitted and l1 are 2-D fits)"
        ));
    }
    if a.qubits.len() != 1 {
        return Some(format!("--dim {d}: one --qubits at a time"));
    }
    None
}

/// Run the sweep and write `run.json`, `results.json`, `results.csv`, `summary.json` and
/// `ratio.svg`.
pub fn run(a: &ExperimentArgs) -> Result<ExitCode, Failure> {
    if let Some(why) = refusal(a) {
        return Err(why.into());
    }
    let qubits = a.qubits.first().copied().unwrap_or(9);
    if qubits > MAX_PLAN_QUBITS {
        return Err(format!("--qubits {qubits} is over {MAX_PLAN_QUBITS}").into());
    }
    let rules = a.rule.clone().unwrap_or_else(|| vec![RuleArg::Adaptive]);
    if !rules.contains(&RuleArg::Adaptive) && (a.drift.is_some() || a.optimism.is_some()) {
        return Err("--drift and --optimism apply to --rule adaptive only".into());
    }
    let d = AdaptiveConfig::default();
    let adaptive =
        AdaptiveConfig { drift: a.drift.unwrap_or(d.drift), optimism: a.optimism.unwrap_or(d.optimism) };
    let mut searches: Vec<Search> = Vec::new();
    for r in rules {
        // `refusal` let only the rules that need no model of the map through.
        let s = r.rule(7).search(adaptive).ok_or("--dim: a rule that models the plane")?;
        if !searches.contains(&s) {
            searches.push(s);
        }
    }
    let (size, concentrations) = match a.dim {
        3 => (24, vec![0.3, 0.4, 0.5, 0.6, 0.65]),
        _ => (12, vec![0.4, 0.5, 0.6, 0.7, 0.75]),
    };
    let cfg = VoxelExperimentConfig {
        size: a.size.unwrap_or(size),
        nodes: a.nodes as usize,
        qubits,
        concentrations: a.concentrations.clone().unwrap_or(concentrations),
        cases: a.cases.unwrap_or(2000) as usize,
        seed: a.seed,
        searches,
        rrt: !a.no_rrt,
        generator: a.generator.into(),
    };
    let cells = u64::from(cfg.size).checked_pow(a.dim as u32).unwrap_or(u64::MAX);
    if cells > HOST_MAX_VOXELS as u64 {
        return Err(format!(
            "--size {} at --dim {}: {cells} voxels is over the host's {HOST_MAX_VOXELS}",
            cfg.size, a.dim
        )
        .into());
    }
    super::super::out_dir(&a.out)?;
    let jobs = (cfg.concentrations.len() * cfg.cases) as u64;
    let bar =
        super::super::args::progress(jobs, &format!("D={} L={} M={} cases", a.dim, cfg.size, cfg.nodes));
    let t = std::time::Instant::now();
    let results = match a.dim {
        3 => vx::run::<3>(&cfg, &|| bar.inc(1))?,
        _ => vx::run::<4>(&cfg, &|| bar.inc(1))?,
    };
    bar.finish_and_clear();
    emitln(&format!(
        "q-RRT vs RRT, D = {}, L = {}, M = {}, {} qubits, rule {}, {} cases per r, seed {} ({:.1} s on {} threads)",
        a.dim,
        cfg.size,
        cfg.nodes,
        cfg.qubits,
        cfg.searches.iter().map(vx::search_label).collect::<Vec<_>>().join(", "),
        cfg.cases,
        cfg.seed,
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    ))?;
    let rows = vx::summarize(&results, &cfg.concentrations, &cfg.searches);
    emit(&vx::table(&rows))?;
    let out = &a.out;
    write_file(&out.join("run.json"), to_json(&cfg)?.as_bytes())?;
    write_file(&out.join("results.json"), to_json(&results)?.as_bytes())?;
    write_file(&out.join("results.csv"), vx::csv(&results).as_bytes())?;
    write_file(&out.join("summary.json"), to_json(&rows)?.as_bytes())?;
    vx::plot(&rows, &out.join("ratio.svg"))?;
    emitln(&format!(
        "wrote {}/{{run.json, results.json, results.csv, summary.json, ratio.svg}}",
        out.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}
