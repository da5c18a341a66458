//! `qrrt merge DIR...`: the shards of one `qrrt experiment --shard K/N` run, merged into the
//! whole run's folder (byte for byte the unsharded run's `run.json`, `results.json`,
//! `summary.csv` and `oracle_calls.svg`; the wall times are the shards' own).

use super::emitln;
use clap::Args;
use qrrt_harness::shard;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct MergeArgs {
    /// The shards' output folders (all N of them, in any order).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output folder of the merged run.
    #[arg(long, default_value = "out/experiment")]
    out: PathBuf,
}

pub fn run(a: MergeArgs) -> Result<ExitCode, String> {
    let parts = a.dirs.iter().map(|d| shard::read_part(d)).collect::<Result<Vec<_>, _>>()?;
    let n = parts.len();
    let (manifest, results) = shard::merge(parts)?;
    emitln(&format!(
        "merged {n} shards: L = {}, M = {}, rules {}, {} cases per r, seed {}",
        manifest.size,
        manifest.nodes,
        manifest.rules.join(","),
        manifest.cases,
        manifest.seed
    ))?;
    super::experiment::write_outputs(&a.out, &manifest, &results)?;
    Ok(ExitCode::SUCCESS)
}
