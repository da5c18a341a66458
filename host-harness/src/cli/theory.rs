//! `qrrt theory`: the paper's closed forms for a database or for a lattice.

use super::emitln;
use super::Failure;
use clap::{ArgGroup, Args};
use qrrt_harness::quantum;
use std::process::ExitCode;

#[derive(Args)]
#[command(group(ArgGroup::new("input").required(true).args(["qubits", "concentration"])))]
pub struct TheoryArgs {
    /// Qubits n (with --marked: the database form).
    #[arg(long, requires = "marked")]
    qubits: Option<u32>,
    /// Marked entries m.
    #[arg(long, requires = "qubits")]
    marked: Option<u64>,
    /// Concentration r (with --size: the lattice form).
    #[arg(long, requires = "size")]
    concentration: Option<f32>,
    /// Characteristic length L.
    #[arg(long, requires = "concentration", allow_hyphen_values = true)]
    size: Option<f32>,
    /// Tree size M (adds p2_star and the P(F) bounds).
    #[arg(long, requires = "concentration")]
    nodes: Option<u32>,
    /// Oracle false-positive rate q (Proposition 1).
    #[arg(long, default_value_t = 0.0, requires = "concentration")]
    q: f32,
    /// Oracle false-negative rate v (Proposition 1).
    #[arg(long, default_value_t = 0.0, requires = "concentration")]
    v: f32,
    /// Oracle-call budget N_X per node (adds D_L1 of Eq. L1inverse).
    #[arg(long, requires = "concentration")]
    oracle_budget: Option<f32>,
}

pub fn run(a: TheoryArgs) -> Result<ExitCode, Failure> {
    let value = match (a.qubits, a.marked, a.concentration, a.size) {
        (Some(n), Some(m), _, _) => quantum::theory_database(n, m)?,
        (_, _, Some(r), Some(l)) => quantum::theory_lattice(r, l, a.nodes, a.q, a.v, a.oracle_budget)?,
        // The argument group and `requires` make this unreachable; say so plainly anyway.
        _ => {
            return Err("give either --qubits N --marked M, or --concentration R --size L [--nodes M]".into())
        }
    };
    emitln(&value.to_string())?;
    Ok(ExitCode::SUCCESS)
}
