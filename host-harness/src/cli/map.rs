//! `qrrt map stats FILE`, `qrrt map random ...` and `qrrt map scen FILE ...`.

use super::args::{probability, GeneratorArg};
use super::Failure;
use super::{emitln, write_file};
use clap::{Args, Subcommand};
use qrrt_harness::io::maps;
use qrrt_kernel::grid::generate::random_lattice;
use qrrt_kernel::Rng;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct MapArgs {
    #[command(subcommand)]
    command: MapCommand,
}

#[derive(Subcommand)]
enum MapCommand {
    /// Print one JSON object: width, height, blocked, components, largest_component.
    Stats {
        /// The map file.
        file: PathBuf,
    },
    /// Write a random L x L lattice.
    Random {
        /// Side length L.
        #[arg(long)]
        size: u32,
        /// Concentration r of blocked cells, in [0, 1].
        #[arg(long, value_parser = probability)]
        concentration: f32,
        /// Seed.
        #[arg(long, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// `exact` (round(r L^2) blocked cells) or `bernoulli`.
        #[arg(long, value_enum, default_value_t = GeneratorArg::Exact)]
        generator: GeneratorArg,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Write a Moving AI scenario file (version 1) for a map: random start/goal pairs in its
    /// largest component with their optimal octile lengths, at most --per-bucket per bucket.
    Scen {
        /// The map file (the scenario names it by its file name).
        file: PathBuf,
        /// Random pairs to draw.
        #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        pairs: u64,
        /// Most problems per bucket (Moving AI's files keep 10).
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        per_bucket: u64,
        /// Seed.
        #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
}

pub fn run(args: MapArgs) -> Result<ExitCode, Failure> {
    match args.command {
        MapCommand::Stats { file } => {
            let lattice = maps::load(&file)?;
            emitln(&serde_json::to_string(&maps::stats(&lattice))?)?;
        }
        MapCommand::Random { size, concentration, seed, generator, out } => {
            super::out_file(&out)?;
            let mut lattice = maps::lattice(size.max(1), size.max(1))?;
            let mut rng = Rng::seed_from_u64(seed);
            random_lattice(&mut lattice, size, size, concentration, generator.into(), &mut rng)
                .map_err(|e| format!("cannot make a {size} x {size} lattice: {e}"))?;
            write_file(&out, maps::to_text(&lattice).as_bytes())?;
        }
        MapCommand::Scen { file, pairs, per_bucket, seed, out } => {
            super::out_file(&out)?;
            let lattice = maps::load(&file)?;
            qrrt_harness::limits::scen_work(pairs, lattice.width(), lattice.height())?;
            let name = file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let mut rng = Rng::seed_from_u64(seed);
            let text = qrrt_harness::jobs::scengen::generate(
                &lattice,
                &name,
                pairs as usize,
                per_bucket as usize,
                &mut rng,
            )?;
            write_file(&out, text.as_bytes())?;
            emitln(&format!("wrote {} problems to {}", text.lines().count() - 1, out.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
