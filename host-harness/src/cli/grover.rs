//! `qrrt grover`: one Grover run on the f32 state vector, with shots.

use super::emitln;
use super::Failure;
use clap::Args;
use qrrt_harness::quantum::{self, Iterations};
use std::process::ExitCode;

#[derive(Args)]
pub struct GroverArgs {
    /// Qubits n (database of 2^n entries).
    #[arg(long)]
    qubits: u32,
    /// Marked entries m.
    #[arg(long)]
    marked: u64,
    /// Iterates k, or `optimal` for floor(pi/4 sqrt(2^n/m)).
    #[arg(long, default_value = "optimal")]
    iterations: Iterations,
    /// Measurements of the prepared state.
    #[arg(long, default_value_t = 1000)]
    shots: u64,
    /// Seed.
    #[arg(long, default_value_t = 1, value_parser = super::args::seed, allow_hyphen_values = true)]
    seed: u64,
    /// Print one JSON object (otherwise a short summary).
    #[arg(long)]
    json: bool,
}

pub fn run(a: GroverArgs) -> Result<ExitCode, Failure> {
    let bar = super::args::progress(0, "grover (iterates, then shots in 2^20s)");
    let r = quantum::grover(a.qubits, a.marked, a.iterations, a.shots, a.seed, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    })?;
    bar.finish_and_clear();
    if a.json {
        emitln(&serde_json::to_string(&r)?)?;
    } else {
        emitln(&format!(
            "n={} m={} k={}: P(marked) theory {:.6}, f32 state vector {:.6}, measured {}/{} = {:.4}; {} oracle calls per shot",
            r.qubits,
            r.marked,
            r.iterations,
            r.p_theory,
            r.p_statevector,
            (r.success_frequency * r.shots as f64).round(),
            r.shots,
            r.success_frequency,
            r.oracle_calls_per_shot
        ))?;
    }
    Ok(ExitCode::SUCCESS)
}
