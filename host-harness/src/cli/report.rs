//! `qrrt report`: every figure of the paper into one folder with a README.md comparing the
//! paper's numbers with ours. Exit status 4 when one of those comparisons fails.

use super::Failure;
use super::{emitln, write_file};
use clap::Args;
use qrrt_harness::jobs::report::{self, ReportConfig, ReportManifest, Scale, GROUPS};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
pub struct ReportArgs {
    /// Small samples (3.3 s on 2 cores against 105 s; the tests run it); the tolerances of the
    /// checks widen with the standard errors.
    #[arg(long)]
    quick: bool,
    /// Output folder.
    #[arg(long, default_value = "out/report")]
    out: PathBuf,
    /// Worker threads [default: one per core].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    jobs: Option<u32>,
    /// Make figure groups K, K+N, K+2N, ... only (1 <= K <= N); `qrrt merge` puts the
    /// shards' folders together.
    #[arg(long, value_parser = super::args::shard, default_value = "1/1")]
    shard: (usize, usize),
    /// Only these figure groups, comma-separated: amplitudes, falseposfalseneg, environment,
    /// infillsigmoid, pstarest, results, l1connectivity, l1proof, workers, dimensions.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Master seed.
    #[arg(long, default_value_t = 2023, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// q-RRT's rule in the result figures (as `qrrt experiment --rule`; counting with 7
    /// bits). A rule that does not reproduce the paper's mean fails its check (exit 4).
    #[arg(long, default_value = "reference", value_parser = super::experiment::experiment_rule)]
    rule: super::plan::RuleArg,
    /// Fig. infillsigmoid's figure and checks on periodic lattices (torus adjacency) instead
    /// of open ones; both are measured and fitted either way.
    #[arg(long)]
    periodic: bool,
}

/// Write `report.json` and `README.md` of a (whole or shard) report, print the checks, and
/// give exit status 4 when one fails.
pub fn finish(out: &Path, manifest: &ReportManifest) -> Result<ExitCode, Failure> {
    let cfg = manifest.config;
    write_file(&out.join("report.json"), super::to_json(manifest)?.as_bytes())?;
    write_file(&out.join("README.md"), report::readme(&cfg, &manifest.entries).as_bytes())?;
    let checks: Vec<_> = manifest.entries.iter().flat_map(|e| &e.checks).collect();
    for c in &checks {
        emitln(&format!(
            "{} {}: paper {}, ours {:.4}, tolerance {:.4}{}",
            if c.pass { "pass" } else { "FAIL" },
            c.what,
            c.paper,
            c.ours,
            c.tolerance,
            if c.claim == report::Claim::Outside { " (the report says: outside)" } else { "" }
        ))?;
    }
    let failed = checks.iter().filter(|c| !c.pass).count();
    emitln(&format!(
        "wrote {}/README.md and report.json; {failed} of {} checks failed",
        out.display(),
        checks.len()
    ))?;
    Ok(if failed > 0 { ExitCode::from(4) } else { ExitCode::SUCCESS })
}

pub fn run(a: ReportArgs) -> Result<ExitCode, Failure> {
    super::out_dir(&a.out)?;
    for f in &a.only {
        report::group(f).map_err(|e| format!("--only {f}: {e}"))?;
    }
    let figures: Vec<String> = GROUPS
        .iter()
        .filter(|g| a.only.is_empty() || a.only.iter().any(|o| o == g.id))
        .map(|g| g.id.to_string())
        .collect();
    let mine = report::shard_figures(&figures, a.shard);
    if mine.is_empty() {
        return Err(format!(
            "--shard {}/{}: no figure group in this shard ({} in all)",
            a.shard.0,
            a.shard.1,
            figures.len()
        )
        .into());
    }
    let cfg = ReportConfig {
        scale: if a.quick { Scale::Quick } else { Scale::Full },
        seed: a.seed,
        rule: a.rule.rule(7),
        periodic: a.periodic,
    };
    super::out_dir(&a.out)?;
    let pool = super::args::pool(a.jobs.map(u64::from))?;
    let start = Instant::now();
    let mut entries = Vec::new();
    for id in &mine {
        let group = report::group(id)?;
        let bar = super::args::progress((group.units)(&cfg), id);
        let t = Instant::now();
        let entry = pool.install(|| (group.run)(&cfg, &a.out, &|| bar.inc(1)));
        bar.finish_and_clear();
        let entry = entry?;
        emitln(&format!("{id}: {} ({:.1} s)", entry.files.join(", "), t.elapsed().as_secs_f64()))?;
        entries.push(entry);
    }
    emitln(&format!(
        "qrrt report ({}): {} figure groups in {:.1} s on {} threads",
        cfg.scale.name(),
        mine.len(),
        start.elapsed().as_secs_f64(),
        pool.current_num_threads()
    ))?;
    let manifest = ReportManifest { kind: "report".into(), config: cfg, shard: a.shard, figures, entries };
    finish(&a.out, &manifest)
}
