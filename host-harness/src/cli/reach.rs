//! `qrrt reach --map FILE --pairs PAIRS.csv`: one `1` or `0` per query line (on a `.3dmap`,
//! lines of 6 numbers and SPEC 7's oracle).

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
    /// CSV of `px,py,tx,ty` lines (floats; `px,py,pz,tx,ty,tz` on a `.3dmap`); `-` reads
    /// standard input. Blank and `#` lines
    /// get an empty output line, so output line n answers input line n.
    #[arg(long)]
    pairs: PathBuf,
    #[command(flatten)]
    system: SystemArgs,
}

pub fn run(args: ReachArgs) -> Result<ExitCode, Failure> {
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
    if super::map::is_3dmap(&args.map) {
        if args.system.given() {
            return Err("--a, --b, --k: a 3-D map uses SPEC 7's closed loop diag(-2.7, -4, -2.7) (a 2-D option on a 3-D map)".into());
        }
        return reach_3d(&args.map, &bytes, &source);
    }
    let lattice = maps::load(&args.map)?;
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

/// `qrrt reach` on a `.3dmap`: SPEC 7's oracle, the box fast path on.
fn reach_3d(map: &std::path::Path, bytes: &[u8], source: &str) -> Result<ExitCode, Failure> {
    use qrrt_kernel::voxel::sums::VolumeSums;
    use qrrt_kernel::voxel::{Rates, VoxelOracle};
    let grid = qrrt_harness::io::voxels::load_3dmap(map)?;
    let parsed = qrrt_harness::io::pairs::parse_fields(bytes, source, 6)?;
    let mut table = vec![0u32; VolumeSums::len_for(&grid.dims())];
    let mut oracle = VoxelOracle::with_sums(&grid, Rates::spec(), &mut table)?;
    let [x, y, z] = grid.dims();
    let mut out = String::with_capacity(parsed.len() * 2);
    for (i, line) in parsed.into_iter().enumerate() {
        let Some(v) = line else {
            out.push('\n');
            continue;
        };
        let (p, t) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
        let ans = oracle.query(&p, &t).map_err(|e| match e {
            OracleError::PointOutside => {
                format!(
                    "{source}:{}: point outside the map [0, {x}) x [0, {y}) x [0, {z}): {p:?} -> {t:?}",
                    i + 1
                )
            }
            other => format!("{source}:{}: {other}", i + 1),
        })?;
        out.push_str(if ans { "1\n" } else { "0\n" });
    }
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}
