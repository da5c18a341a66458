//! The report checked after planning: every edge and leg against the exact oracle.

use super::*;

use crate::io::maps::HostLattice;
use qrrt_kernel::oracle::LtiOracle;
use qrrt_kernel::Point;

/// Count the report's edges that the exact oracle rejects (or cannot decide): LTI curves for
/// the tree planners, straight legs for q-FPS.
pub(super) fn infeasible_edges(
    lattice: &HostLattice,
    req: &PlanRequest,
    report: &PlanReport,
) -> Result<u64, PlanningError> {
    let p = |v: [f32; 2]| Point::new(v[0], v[1]);
    let mut exact = LtiOracle::new(lattice, &req.system)?;
    let mut bad = 0;
    // (from, to) of every edge in the direction the robot drives it (SPEC 6).
    let mut legs: Vec<([f32; 2], [f32; 2])> = Vec::new();
    for (&node, &parent) in report.nodes.iter().zip(&report.parents).skip(1) {
        legs.push((
            *report.nodes.get(usize::from(parent)).ok_or(PlanningError::ParentOutside("tree"))?,
            node,
        ));
    }
    if let (Some(nodes), Some(parents)) = (&report.goal_nodes, &report.goal_parents) {
        for (&node, &parent) in nodes.iter().zip(parents).skip(1) {
            legs.push((
                node,
                *nodes.get(usize::from(parent)).ok_or(PlanningError::ParentOutside("goal tree"))?,
            ));
        }
    }
    // The raw path is made of tree edges; the simplified one has legs of its own.
    if let Some(path) = &report.simplified_path {
        legs.extend(path.windows(2).map(|w| (w[0], w[1])));
    }
    for (from, to) in legs {
        let ok = if report.algorithm == Algo::Qfps {
            qrrt_kernel::oracle::paths::polyline_free(lattice, p(from), &[], p(to))
        } else {
            exact.query(p(from), p(to))
        };
        bad += u64::from(!ok.unwrap_or(false));
    }
    Ok(bad)
}
