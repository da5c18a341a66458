//! `qrrt reach --map FILE --pairs PAIRS.csv`: one `1` or `0` per query line.

use super::args::SystemArgs;
use super::emit;
use clap::Args;
use qrrt_harness::maps;
use qrrt_kernel::oracle::{LtiOracle, OracleError};
use qrrt_kernel::Point;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct ReachArgs {
    /// The map file.
    #[arg(long)]
    map: PathBuf,
    /// CSV of `px,py,tx,ty` lines (floats).
    #[arg(long)]
    pairs: PathBuf,
    #[command(flatten)]
    system: SystemArgs,
}

/// The queries of a pairs file: `(line number, [px, py, tx, ty])`; blank and `#` lines skip.
fn parse_pairs(text: &str, path: &Path) -> Result<Vec<(usize, [f32; 4])>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(format!(
                "{}:{n}: expected 4 comma-separated numbers px,py,tx,ty, found {}",
                path.display(),
                fields.len()
            ));
        }
        let mut v = [0f32; 4];
        for (slot, f) in v.iter_mut().zip(&fields) {
            *slot = f.parse::<f32>().map_err(|_| format!("{}:{n}: bad number {f:?}", path.display()))?;
            if !slot.is_finite() {
                return Err(format!("{}:{n}: number {f:?} is not finite", path.display()));
            }
        }
        out.push((n, v));
    }
    Ok(out)
}

pub fn run(args: ReachArgs) -> Result<ExitCode, String> {
    let lattice = maps::load(&args.map)?;
    let pairs = &args.pairs;
    let text =
        std::fs::read_to_string(pairs).map_err(|e| format!("cannot read pairs {}: {e}", pairs.display()))?;
    let parsed = parse_pairs(&text, pairs)?;
    let mut oracle = LtiOracle::new(&lattice, &args.system.system()).map_err(|e| e.to_string())?;
    let (w, h) = (lattice.width(), lattice.height());
    let mut out = String::with_capacity(parsed.len() * 2);
    for (n, [px, py, tx, ty]) in parsed {
        let ans = oracle.query(Point::new(px, py), Point::new(tx, ty)).map_err(|e| match e {
            OracleError::PointOutside => format!(
                "{}:{n}: point outside the map [0, {w}) x [0, {h}): ({px}, {py}) -> ({tx}, {ty})",
                pairs.display()
            ),
            other => format!("{}:{n}: {other}", pairs.display()),
        })?;
        out.push_str(if ans { "1\n" } else { "0\n" });
    }
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}
