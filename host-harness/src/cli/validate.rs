//! `qrrt validate`: the kernel oracle against the f64 reference.

use super::emitln;
use clap::Args;
use qrrt_harness::{agreement, maps};
use qrrt_kernel::grid::generate::{random_lattice, Generator};
use qrrt_kernel::Rng;
use std::process::ExitCode;

#[derive(Args)]
pub struct ValidateArgs {
    /// Pairs per random lattice.
    #[arg(long, default_value_t = 5000)]
    pairs: usize,
    /// Pairs per real map.
    #[arg(long, default_value_t = 2000)]
    map_pairs: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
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

pub fn run(args: ValidateArgs) -> Result<ExitCode, String> {
    let (closed, m64) = agreement::paper().ok_or("paper system rejected")?;
    let mut total = agreement::Agreement::default();
    let mut rng = Rng::seed_from_u64(args.seed);
    let sizes = [8u32, 16, 32, 64, 128];
    let rs = [0.1f32, 0.3, 0.45, 0.6, 0.8];
    for &l in &sizes {
        let mut lattice = maps::lattice(l, l)?;
        for &r in &rs {
            random_lattice(&mut lattice, l, l, r, Generator::Exact, &mut rng).map_err(|e| e.to_string())?;
            let seed = args.seed ^ u64::from(l) << 8 ^ (r * 100.0) as u64;
            let a = agreement::compare_oracle(&lattice, closed, m64, seed, args.pairs);
            emitln(&line(&format!("L={l:3} r={r:.2}"), &a))?;
            total.merge(a);
        }
    }
    let shared = maps::shared_maps();
    if shared.is_empty() {
        eprintln!("qrrt validate: ../shared/maps not found (set QRRT_SHARED_MAPS): random lattices only");
    }
    for path in shared {
        let lattice = maps::load(&path)?;
        let a = agreement::compare_oracle(&lattice, closed, m64, args.seed, args.map_pairs);
        let name = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        emitln(&line(&name, &a))?;
        total.merge(a);
    }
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
        ))
    }
}
