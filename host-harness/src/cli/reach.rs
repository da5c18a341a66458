//! `qrrt reach --map FILE --pairs PAIRS.csv`: one `1` or `0` per query line.

use super::args::SystemArgs;
use super::emit;
use super::Failure;
use clap::Args;
use qrrt_harness::io::maps;
use qrrt_harness::io::pairs::PairLine;
use qrrt_kernel::oracle::{LtiOracle, OracleError};
use qrrt_kernel::Point;
use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ReachArgs {
    /// The map file.
    #[arg(long)]
    map: PathBuf,
    /// CSV of `px,py,tx,ty` lines (floats); `-` reads standard input. Blank and `#` lines
    /// get an empty output line, so output line n answers input line n.
    #[arg(long)]
    pairs: PathBuf,
    #[command(flatten)]
    system: SystemArgs,
}

pub fn run(args: ReachArgs) -> Result<ExitCode, Failure> {
    let lattice = maps::load(&args.map)?;
    let pairs = &args.pairs;
    let (bytes, source) = if pairs.as_os_str() == "-" {
        let mut buf = Vec::new();
        std::io::stdin().read_to_end(&mut buf).map_err(|e| format!("cannot read standard input: {e}"))?;
        (buf, "<stdin>".to_string())
    } else {
        let bytes =
            std::fs::read(pairs).map_err(|e| format!("cannot read pairs {}: {e}", pairs.display()))?;
        (bytes, pairs.display().to_string())
    };
    let parsed = qrrt_harness::io::pairs::parse(&bytes, &source)?;
    let mut oracle = LtiOracle::new(&lattice, &args.system.system())?;
    let (w, h) = (lattice.width(), lattice.height());
    let mut out = String::with_capacity(parsed.len() * 2);
    for (i, line) in parsed.into_iter().enumerate() {
        let n = i + 1;
        let PairLine::Query([px, py, tx, ty]) = line else {
            out.push('\n');
            continue;
        };
        let ans = oracle.query(Point::new(px, py), Point::new(tx, ty)).map_err(|e| match e {
            OracleError::PointOutside => {
                format!(
                    "{source}:{n}: point outside the map [0, {w}) x [0, {h}): ({px}, {py}) -> ({tx}, {ty})"
                )
            }
            other => format!("{source}:{n}: {other}"),
        })?;
        out.push_str(if ans { "1\n" } else { "0\n" });
    }
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}
