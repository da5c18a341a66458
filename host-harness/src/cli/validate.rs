//! `qrrt validate`: the kernel oracle against the f64 reference.

use super::emitln;
use super::Failure;
use clap::Args;
use qrrt_harness::agreement;
use qrrt_harness::io::maps;
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::Rng;
use std::process::ExitCode;

#[derive(Args)]
pub struct ValidateArgs {
    /// Pairs per random lattice (1 to 10000000).
    #[arg(long, default_value_t = 5000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pairs: u64,
    /// Pairs per real map (0 to 10000000).
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(0..=10_000_000))]
    map_pairs: u64,
    /// Seed.
    #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
}

fn line(name: &str, a: &agreement::Agreement) -> String {
    format!(
        "{name}: {} pairs, {} reachable, {} near-ties, {} real disagreements, {} kernel errors",
        a.pairs,
        a.reachable,
        a.near_ties,
        a.real.len(),
        a.kernel_errors
    )
}

pub fn run(args: ValidateArgs) -> Result<ExitCode, Failure> {
    let (closed, m64) = agreement::paper().ok_or("paper system rejected")?;
    let mut total = agreement::Agreement::default();
    let mut rng = Rng::seed_from_u64(args.seed);
    let sizes = [8u32, 16, 32, 64, 128];
    let rs = [0.1f32, 0.3, 0.45, 0.6, 0.8];
    let shared = maps::shared_maps();
    let bar = super::args::progress((sizes.len() * rs.len() + shared.len()) as u64, "validate lattices");
    for &l in &sizes {
        let mut lattice = maps::lattice(l, l)?;
        for &r in &rs {
            random_lattice(&mut lattice, l, l, r, Generator::Exact, &mut rng)?;
            let seed = args.seed ^ u64::from(l) << 8 ^ (r * 100.0) as u64;
            let a = agreement::compare_oracle(&lattice, closed, m64, seed, args.pairs as usize);
            bar.suspend(|| emitln(&line(&format!("L={l:3} r={r:.2}"), &a)))?;
            bar.inc(1);
            total.merge(a);
        }
    }
    if shared.is_empty() {
        super::warn("validate: ../shared/maps not found (set QRRT_SHARED_MAPS): random lattices only".into());
    }
    for path in shared {
        let lattice = maps::load(&path)?;
        let a = agreement::compare_oracle(&lattice, closed, m64, args.seed, args.map_pairs as usize);
        let name = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        bar.suspend(|| emitln(&line(&name, &a)))?;
        bar.inc(1);
        total.merge(a);
    }
    bar.finish_and_clear();
    emitln(&line("total", &total))?;
    for d in total.real.iter().take(10) {
        emitln(&format!("  disagreement: {d:?}"))?;
    }
    if total.real.is_empty() && total.kernel_errors == 0 {
        Ok(ExitCode::SUCCESS)
    } else {
        Err(format!(
            "{} real disagreements and {} kernel errors between kernel and reference",
            total.real.len(),
            total.kernel_errors
        )
        .into())
    }
}
