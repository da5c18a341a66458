//! `qrrt digest --board m4f|m0`: the firmware workloads' digest computed on the host.

use super::emit;
use super::Failure;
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
    /// m4f: also SPEC 6's goal workloads (rrt, connect, star, qconnect), as the firmware's goal-*
    /// variants run them after the board's own.
    #[arg(long, value_delimiter = ',')]
    goal: Vec<GoalArg>,
    /// m4f: also the 3-D workload (q-RRT over a voxel lattice), as the firmware's
    /// voxel variant runs it after the board's own (and the goal workloads).
    #[arg(long)]
    voxel: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum GoalArg {
    /// RRT with OMPL's goal bias and range.
    Rrt,
    /// RRT-Connect.
    Connect,
    /// RRT*.
    Star,
    /// q-RRT-Connect.
    Qconnect,
}

/// The digest's bytes, collected in memory (the workloads write through a byte sink).
struct DigestBuffer(Vec<u8>);

impl qrrt_workloads::Sink for DigestBuffer {
    fn put(&mut self, bytes: &[u8]) {
        self.0.extend_from_slice(bytes);
    }
}

pub fn run(a: DigestArgs) -> Result<ExitCode, Failure> {
    let mut out = DigestBuffer(Vec::new());
    let r = match a.board {
        BoardArg::M4f => qrrt_workloads::run_m4f(&mut out),
        BoardArg::M0 if a.goal.is_empty() => qrrt_workloads::run_m0(&mut out),
        BoardArg::M0 => return Err("--goal applies to --board m4f only".into()),
    };
    if a.voxel && matches!(a.board, BoardArg::M0) {
        return Err("--voxel applies to --board m4f only".into());
    }
    let r = r.and_then(|()| {
        if a.goal.is_empty() {
            return Ok(());
        }
        let goals = qrrt_workloads::goal::Goals {
            rrt: a.goal.contains(&GoalArg::Rrt),
            connect: a.goal.contains(&GoalArg::Connect),
            star: a.goal.contains(&GoalArg::Star),
            qconnect: a.goal.contains(&GoalArg::Qconnect),
        };
        qrrt_workloads::goal::run_m4f_goal(&mut out, goals)
    });
    let r = r.and_then(|()| if a.voxel { qrrt_workloads::voxel::run_m4f_voxel(&mut out) } else { Ok(()) });
    emit(&String::from_utf8_lossy(&out.0))?;
    r.map_err(|e| format!("workload failed: {e}"))?;
    Ok(ExitCode::SUCCESS)
}
