//! `qrrt merge DIR...`: the shards of one `qrrt experiment --shard K/N` run, merged into the
//! whole run's folder (byte for byte the unsharded run's `run.json`, `results.json`,
//! `summary.csv` and `oracle_calls.svg`; the wall times are the shards' own), or the shards
//! of one `qrrt report --shard K/N` (the figures copied, `report.json` and `README.md` byte
//! for byte the unsharded report's), or of one `qrrt scen --shard K/N` (`run.json`,
//! `summary.txt`, `results.json`, `results.csv` and the plots byte for byte the unsharded
//! run's).

use super::emitln;
use super::Failure;
use clap::Args;
use qrrt_harness::io::shard;
use qrrt_harness::jobs::report::{self, ReportManifest};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct MergeArgs {
    /// The shards' output folders (all N of them, in any order).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output folder of the merged run [default: out/experiment, out/scen/NAME with NAME the
    /// scenario file's name, or out/report].
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Merge report shards: check their manifests, copy every file but the manifest and README,
/// and write the whole report's.
fn run_report(a: &MergeArgs) -> Result<ExitCode, Failure> {
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/report"));
    let mut parts = Vec::new();
    for d in &a.dirs {
        let m: ReportManifest = shard::read_json(d, "report.json")?;
        parts.push((d.display().to_string(), m));
    }
    let merged = report::merge(parts)?;
    super::out_dir(&out)?;
    for d in &a.dirs {
        let entries = std::fs::read_dir(d).map_err(|e| format!("cannot read {}: {e}", d.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("cannot read {}: {e}", d.display()))?;
            let name = entry.file_name();
            let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
            if !is_file || name == "report.json" || name == "README.md" {
                continue;
            }
            let bytes = std::fs::read(entry.path())
                .map_err(|e| format!("cannot read {}: {e}", entry.path().display()))?;
            super::write_file(&out.join(&name), &bytes)?;
        }
    }
    emitln(&format!("merged {} report shards into {}", a.dirs.len(), out.display()))?;
    super::report::finish(&out, &merged)
}

/// Merge `qrrt scen` shards: check their manifests, put the runs back in (problem, planner)
/// order, and write the whole run's folder (all but the OMPL log, which needs the run's
/// wall-clock header: run the scenarios unsharded for one).
fn run_scen(a: &MergeArgs) -> Result<ExitCode, Failure> {
    let parts = a.dirs.iter().map(|d| shard::read_scen_part(d)).collect::<Result<Vec<_>, _>>()?;
    let n = parts.len();
    let (manifest, results) = shard::merge_scen(parts)?;
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/scen").join(&manifest.stem));
    super::out_dir(&out)?;
    emitln(&format!("merged {n} scenario shards of {}", manifest.file))?;
    super::scen::write_outputs(&out, &manifest, &results)?;
    Ok(ExitCode::SUCCESS)
}

/// The `kind` of a run folder's `run.json` (`experiment` when it has none, as older runs).
fn kind(dir: &std::path::Path) -> String {
    shard::read_json::<serde_json::Value>(dir, "run.json")
        .ok()
        .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(String::from))
        .unwrap_or_else(|| "experiment".into())
}

pub fn run(a: MergeArgs) -> Result<ExitCode, Failure> {
    if a.dirs.first().is_some_and(|d| d.join("report.json").is_file()) {
        return run_report(&a);
    }
    if a.dirs.first().is_some_and(|d| kind(d) == "scen") {
        return run_scen(&a);
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/experiment"));
    let parts = a.dirs.iter().map(|d| shard::read_part(d)).collect::<Result<Vec<_>, _>>()?;
    let n = parts.len();
    let (manifest, results) = shard::merge(parts)?;
    emitln(&format!(
        "merged {n} shards: L = {}, M = {}, rules {}, {} cases per r, seed {}",
        manifest.config.size,
        manifest.config.nodes,
        manifest.config.rules.iter().map(|r| r.name()).collect::<Vec<_>>().join(","),
        manifest.config.cases,
        manifest.config.seed
    ))?;
    super::experiment::write_outputs(&out, &manifest, &results)?;
    Ok(ExitCode::SUCCESS)
}
