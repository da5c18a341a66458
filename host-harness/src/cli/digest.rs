//! `qrrt digest --board m4f|m0`: the firmware workloads' digest computed on the host.

use super::emit;
use clap::{Args, ValueEnum};
use std::process::ExitCode;

#[derive(Clone, Copy, ValueEnum)]
enum BoardArg {
    /// Cortex-M4F profile (mps2-an386).
    M4f,
    /// Cortex-M0 profile (microbit).
    M0,
}

#[derive(Args)]
pub struct DigestArgs {
    /// Which board's workload profile.
    #[arg(long, value_enum)]
    board: BoardArg,
}

/// The digest's bytes, collected in memory (the workloads write through a byte sink).
struct DigestBuffer(Vec<u8>);

impl qrrt_workloads::Sink for DigestBuffer {
    fn put(&mut self, bytes: &[u8]) {
        self.0.extend_from_slice(bytes);
    }
}

pub fn run(a: DigestArgs) -> Result<ExitCode, String> {
    let mut out = DigestBuffer(Vec::new());
    let r = match a.board {
        BoardArg::M4f => qrrt_workloads::run_m4f(&mut out),
        BoardArg::M0 => qrrt_workloads::run_m0(&mut out),
    };
    emit(&String::from_utf8_lossy(&out.0))?;
    r.map_err(|e| format!("workload failed: {e}"))?;
    Ok(ExitCode::SUCCESS)
}
