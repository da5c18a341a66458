//! `qrrt bench plan` and `qrrt bench grover`: real work timed against a baseline measured in
//! the same run.

use super::emitln;
use clap::{Args, Subcommand};
use qrrt_harness::experiment::{case_seed, make_case, median, run_planner};
use qrrt_harness::planning::{PlanRequest, QrrtRule};
use qrrt_harness::quantum;
use std::process::ExitCode;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    command: BenchCommand,
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Median time per planning case, q-RRT and RRT, at the paper's configuration.
    Plan {
        /// Cases (1 to 100000).
        #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        cases: u64,
        /// Concentration.
        #[arg(long, default_value_t = 0.55, value_parser = super::args::probability)]
        r: f32,
        /// Seed.
        #[arg(long, default_value_t = 7, value_parser = super::args::seed, allow_hyphen_values = true)]
        seed: u64,
    },
    /// One Grover iterate versus a memcpy of the same 2^n-amplitude buffer.
    Grover {
        /// Qubits n.
        #[arg(long, default_value_t = 20)]
        qubits: u32,
        /// Interleaved repetitions (1 to 10000; medians are reported).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..=10_000))]
        reps: u64,
        /// Iterates per batch for the amortised figure (1 to 1000).
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
        batch: u32,
    },
}

fn bench_plan(cases: usize, r: f32, seed: u64) -> Result<(), String> {
    let q = PlanRequest::qrrt(11, 9, QrrtRule::Reference);
    let c = PlanRequest::rrt(11);
    let (mut tq, mut tc, mut calls_q, mut calls_c) = (Vec::new(), Vec::new(), 0u64, 0u64);
    let bar = super::args::progress(cases as u64, "bench plan cases");
    for case in 0..cases {
        let s = case_seed(seed, 0, case);
        let (lattice, start) = make_case(72, r, s)?;
        let (rq, sq) = run_planner(&lattice, start, r, &q, s.wrapping_add(10))?;
        let (rc, sc) = run_planner(&lattice, start, r, &c, s.wrapping_add(100))?;
        tq.push(sq);
        tc.push(sc);
        calls_q += rq.oracle_calls;
        calls_c += rc.oracle_calls;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let (mq, mc) = (median(tq), median(tc));
    emitln(&format!(
        "paper configuration: L = 72, M = 11, n = 9, rule reference, r = {r}, {cases} cases, one thread"
    ))?;
    emitln(&format!(
        "  q-RRT  median {:8.3} ms per case   mean oracle calls {:8.1}",
        mq * 1e3,
        calls_q as f64 / cases as f64
    ))?;
    emitln(&format!(
        "  RRT    median {:8.3} ms per case   mean oracle calls {:8.1}",
        mc * 1e3,
        calls_c as f64 / cases as f64
    ))?;
    emitln(&format!("  q-RRT / RRT time ratio {:.2}", mq / mc))
}

fn bench_grover(qubits: u32, reps: usize, batch: u32) -> Result<(), String> {
    let r = quantum::bandwidth(qubits, reps, batch)?;
    emitln(&format!(
        "grover iterate, n = {} ({} MiB of Complex<f32>), medians of {reps} interleaved runs:",
        r.qubits,
        r.bytes >> 20
    ))?;
    emitln(&format!(
        "  {:<32} {:>9} {:>10} {:>12} {:>15}",
        "", "time", "time ratio", "bandwidth", "bandwidth ratio"
    ))?;
    let line = |name: &str, t: f64, gbs: f64| {
        emitln(&format!(
            "  {name:<32} {:>6.3} ms {:>10.2} {:>7.1} GB/s {:>15.2}",
            t * 1e3,
            r.memcpy_s / t,
            gbs,
            gbs / r.memcpy_gb_s
        ))
    };
    line("memcpy of the buffer (baseline)", r.memcpy_s, r.memcpy_gb_s)?;
    line("one iterate after W|0>", r.iterate_s, r.iterate_gb_s)?;
    line("one iterate, arbitrary state", r.iterate_general_s, r.iterate_general_gb_s)?;
    line(&format!("per iterate in a batch of {}", r.batch), r.iterate_in_batch_s, r.iterate_in_batch_gb_s)?;
    emitln(
        "  (bandwidth = bytes read + written per second: memcpy and the iterate after W|0> move 2 x buffer,\n   \
         an arbitrary-state iterate 3 x buffer: one read pass for the signed sum, one read-modify-write pass)",
    )?;
    emitln(&serde_json::to_string(&r).map_err(|e| e.to_string())?)
}

pub fn run(a: BenchArgs) -> Result<ExitCode, String> {
    match a.command {
        BenchCommand::Plan { cases, r, seed } => bench_plan(cases as usize, r, seed)?,
        BenchCommand::Grover { qubits, reps, batch } => bench_grover(qubits, reps as usize, batch)?,
    }
    Ok(ExitCode::SUCCESS)
}
