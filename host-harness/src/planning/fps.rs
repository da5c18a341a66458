//! q-FPS (Algorithm 1): the path database and its measured path.

use super::*;

use crate::io::maps::HostLattice;
use qrrt_kernel::oracle::PathOracle;
use qrrt_kernel::planner::qfps::{self, QfpsConfig, QfpsWorkspace};
use qrrt_kernel::planner::{Budget, Goal, PlanError, PlanStats};
use qrrt_kernel::quantum::{words_for, Amp};
use qrrt_kernel::{Point, Rng};

/// Run q-FPS with `paths` and fill the report's path.
pub(super) fn find_path<P: PathOracle<Grid = HostLattice> + ?Sized>(
    paths: &mut P,
    q: &QfpsRequest,
    start: Point,
    goal: Goal,
    budget: Budget,
    report: &mut PlanReport,
    rng: &mut Rng,
) -> Result<PlanStats, PlanError> {
    let n = 1usize << q.qubits;
    let cfg = QfpsConfig {
        waypoints: q.waypoints,
        deviation: q.deviation,
        count: q.count,
        final_check: q.final_check,
        budget,
    };
    let mut amps = vec![Amp::new(0.0, 0.0); n];
    let mut waypoints = vec![Point::default(); n * q.waypoints];
    let mut mask = vec![0u32; words_for(n)];
    let mut out = vec![Point::default(); q.waypoints + 2];
    let ws = QfpsWorkspace::new(&mut amps, &mut waypoints, &mut mask)?;
    let (stats, len) = qfps::plan(paths, start, &goal, &cfg, ws, &mut out, rng)?;
    if len > 0 {
        report.nodes = out[..len].iter().map(|&p| pt(p)).collect();
        report.parents = (0..len as u16).map(|i| i.saturating_sub(1)).collect();
        report.path = Some(report.nodes.clone());
    } else {
        report.nodes = vec![pt(start)];
        report.parents = vec![0];
    }
    Ok(stats)
}
