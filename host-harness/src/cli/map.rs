//! `qrrt map stats FILE`, `qrrt map random ...`, `qrrt map building ...` and
//! `qrrt map scen FILE ...`; `.3dmap` files (SPEC 7) wherever a map is read.

use super::args::{probability, GeneratorArg};
use super::Failure;
use super::{emitln, write_file};
use clap::{Args, Subcommand};
use qrrt_harness::io::{maps, voxels};
use qrrt_harness::jobs::voxelgen;
use qrrt_kernel::grid::generate::random_lattice;
use qrrt_kernel::voxel::generate::random_voxels;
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
    /// Print one JSON object: width, height, blocked, components, largest_component (for a
    /// `.3dmap`: dims, blocked, components, largest_component, face-connected).
    Stats {
        /// The map file.
        file: PathBuf,
    },
    /// Write a random L x L lattice (`--dim 3`: an L x L x L `.3dmap`).
    Random {
        /// Side length L.
        #[arg(long)]
        size: u32,
        /// Dimensions D: 2 writes a `.map`, 3 a `.3dmap`.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=3))]
        dim: u32,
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
    /// Write a 3-D building as a `.3dmap`: storeys joined by 2 x 2 shafts, each storey's
    /// rooms chained by doorways in evenly spaced walls (corridors and narrow passages).
    Building {
        /// Sides X,Y,Z in voxels.
        #[arg(long, value_delimiter = ',', required = true)]
        size: Vec<u32>,
        /// Storeys (each at least 4 voxels high).
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1024))]
        floors: u32,
        /// Walls per storey.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(0..=1024))]
        walls: u32,
        /// Seed.
        #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Write a Moving AI scenario file (version 1) for a map: random start/goal pairs in its
    /// largest component with their optimal octile lengths, at most --per-bucket per bucket.
    /// For a `.3dmap`: a `.3dscen` of --pairs problems with their optimal 26-connected costs.
    Scen {
        /// The map file (the scenario names it by its file name).
        file: PathBuf,
        /// Random pairs to draw.
        #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        pairs: u64,
        /// Most problems per bucket (Moving AI's files keep 10) [default: 10; 2-D maps only].
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        per_bucket: Option<u64>,
        /// Seed.
        #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Whether a path names a 3-D voxel map (`.3dmap`).
pub fn is_3dmap(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("3dmap"))
}

/// Most `.3dscen` pairs `qrrt map scen` draws (one Dijkstra over the map each).
const MAX_VOXEL_PAIRS: u64 = 10_000;

pub fn run(args: MapArgs) -> Result<ExitCode, Failure> {
    match args.command {
        MapCommand::Stats { file } if is_3dmap(&file) => {
            let grid = voxels::load_3dmap(&file)?;
            emitln(&serde_json::to_string(&voxels::stats(&grid))?)?;
        }
        MapCommand::Stats { file } => {
            let lattice = maps::load(&file)?;
            emitln(&serde_json::to_string(&maps::stats(&lattice))?)?;
        }
        MapCommand::Random { size, dim: 3, concentration, seed, generator, out } => {
            if size == 0 || size > voxels::MAX_RANDOM_SIDE_3D {
                return Err(format!(
                    "--size {size} --dim 3: the side must be in [1, {}]",
                    voxels::MAX_RANDOM_SIDE_3D
                )
                .into());
            }
            super::out_file(&out)?;
            let dims = [size; 3];
            let mut grid =
                voxels::voxels(dims).map_err(|e| format!("cannot make a {size}^3 lattice: {e}"))?;
            let mut rng = Rng::seed_from_u64(seed);
            random_voxels(&mut grid, dims, concentration, generator.into(), &mut rng)
                .map_err(|e| format!("cannot make a {size}^3 lattice: {e}"))?;
            write_file(&out, voxels::to_3dmap(&grid).as_bytes())?;
        }
        MapCommand::Random { size, concentration, seed, generator, out, .. } => {
            super::out_file(&out)?;
            let mut lattice = maps::lattice(size.max(1), size.max(1))?;
            let mut rng = Rng::seed_from_u64(seed);
            random_lattice(&mut lattice, size, size, concentration, generator.into(), &mut rng)
                .map_err(|e| format!("cannot make a {size} x {size} lattice: {e}"))?;
            write_file(&out, maps::to_text(&lattice).as_bytes())?;
        }
        MapCommand::Building { size, floors, walls, seed, out } => {
            super::out_file(&out)?;
            let dims: [u32; 3] = size.try_into().map_err(|_| "--size: expected X,Y,Z".to_string())?;
            let grid = voxelgen::building(dims, floors, walls, &mut Rng::seed_from_u64(seed))?;
            write_file(&out, voxels::to_3dmap(&grid).as_bytes())?;
            let s = voxels::stats(&grid);
            emitln(&format!(
                "wrote a {} x {} x {} building ({} blocked voxels, {} component) to {}",
                dims[0],
                dims[1],
                dims[2],
                s.blocked,
                s.components,
                out.display()
            ))?;
        }
        MapCommand::Scen { file, pairs, per_bucket, seed, out } if is_3dmap(&file) => {
            if per_bucket.is_some() {
                return Err("--per-bucket: 3-D scenarios have no buckets (a 2-D option on a 3-D map)".into());
            }
            if pairs > MAX_VOXEL_PAIRS {
                return Err(
                    format!("--pairs {pairs}: a 3-D scenario takes at most {MAX_VOXEL_PAIRS} pairs").into()
                );
            }
            super::out_file(&out)?;
            let grid = voxels::load_3dmap(&file)?;
            let name = file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let problems = voxelgen::scenarios(&grid, pairs as usize, &mut Rng::seed_from_u64(seed))?;
            write_file(&out, voxels::to_3dscen(&name, &problems).as_bytes())?;
            emitln(&format!("wrote {} problems to {}", problems.len(), out.display()))?;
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
                per_bucket.unwrap_or(10) as usize,
                &mut rng,
            )?;
            write_file(&out, text.as_bytes())?;
            emitln(&format!("wrote {} problems to {}", text.lines().count() - 1, out.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
