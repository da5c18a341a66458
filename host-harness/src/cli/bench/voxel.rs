//! `qrrt bench voxel`: the exact walk's time per cell crossed in D = 2, 3 and 4 (the voxel
//! oracle, no box fast path) against the plane's exact walk (`LtiOracle`), the baseline,
//! measured in the same run on empty lattices of about 65,536 cells, so that every walk runs
//! to its target and the cells crossed are `1 + sum_k |floor(t_k) - floor(p_k)|`.

use crate::cli::{emitln, Failure};
use qrrt_harness::io::{maps, voxels};
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::voxel::{Rates, VoxelOracle};
use qrrt_kernel::{Point, Rng};
use std::time::Instant;

/// Cells crossed going from `p` to `t`.
fn cells(p: &[f32], t: &[f32]) -> u64 {
    1 + p.iter().zip(t).map(|(a, b)| (a.floor() - b.floor()).abs() as u64).sum::<u64>()
}

/// Uniform pairs in a box of side `l`.
fn pairs<const D: usize>(l: u32, n: usize, rng: &mut Rng) -> Vec<([f32; D], [f32; D])> {
    let mut draw = || core::array::from_fn(|_| (rng.unit_f32() * l as f32).min(l as f32 - 1e-3));
    (0..n).map(|_| (draw(), draw())).collect()
}

/// Nanoseconds per cell over `reps` passes (the best pass), and the share answered free.
fn voxel_ns<const D: usize>(l: u32, n: usize, reps: u32, seed: u64) -> Result<(f64, f64), Failure> {
    let grid = voxels::voxels([l; D]).map_err(|e| e.to_string())?;
    let ps = pairs::<D>(l, n, &mut Rng::seed_from_u64(seed));
    let work: u64 = ps.iter().map(|(p, t)| cells(p, t)).sum();
    let mut oracle = VoxelOracle::new(&grid, Rates::spec());
    let (mut best, mut free) = (f64::INFINITY, 0usize);
    for _ in 0..reps {
        let t0 = Instant::now();
        free = 0;
        for (p, t) in &ps {
            free += usize::from(oracle.query(std::hint::black_box(p), t).map_err(|e| e.to_string())?);
        }
        best = best.min(t0.elapsed().as_secs_f64());
    }
    Ok((best * 1e9 / work as f64, free as f64 / n as f64))
}

/// The plane's exact walk, the baseline: nanoseconds per cell and the share answered free.
fn plane_ns(l: u32, n: usize, reps: u32, seed: u64) -> Result<(f64, f64), Failure> {
    let lattice = maps::lattice(l, l)?;
    let ps = pairs::<2>(l, n, &mut Rng::seed_from_u64(seed));
    let work: u64 = ps.iter().map(|(p, t)| cells(p, t)).sum();
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
    let (mut best, mut free) = (f64::INFINITY, 0usize);
    for _ in 0..reps {
        let t0 = Instant::now();
        free = 0;
        for (p, t) in &ps {
            let ok = oracle.query(std::hint::black_box(Point::new(p[0], p[1])), Point::new(t[0], t[1]));
            free += usize::from(ok.map_err(|e| e.to_string())?);
        }
        best = best.min(t0.elapsed().as_secs_f64());
    }
    Ok((best * 1e9 / work as f64, free as f64 / n as f64))
}

/// Run the comparison and print one line per dimension.
pub fn run(pairs_n: usize, reps: u32, seed: u64) -> Result<(), Failure> {
    let (base, base_free) = plane_ns(256, pairs_n, reps, seed)?;
    emitln(&format!(
        "exact walk per cell crossed, {pairs_n} uniform pairs on empty lattices, best of {reps} passes, one thread"
    ))?;
    emitln("  walk                              side    cells   ns/cell   free   x plane")?;
    emitln(&format!(
        "  plane LtiOracle (baseline)      256^2    65536 {base:>9.2} {:>5.0}%      1.00",
        100.0 * base_free
    ))?;
    for (d, l, (ns, free)) in [
        (2, 256u32, voxel_ns::<2>(256, pairs_n, reps, seed)?),
        (3, 40, voxel_ns::<3>(40, pairs_n, reps, seed)?),
        (4, 16, voxel_ns::<4>(16, pairs_n, reps, seed)?),
    ] {
        let n = u64::from(l).pow(d);
        emitln(&format!(
            "  voxel oracle, D = {d}           {:>6} {n:>8} {ns:>9.2} {:>5.0}% {:>9.2}",
            format!("{l}^{d}"),
            100.0 * free,
            ns / base
        ))?;
    }
    Ok(())
}
