//! Fig. environment (section IV) as its caption gives it: a random L = 32 lattice at r = 0.5,
//! its largest component shaded, and a 20-node q-RRT tree grown from x0 (green) in it, drawn
//! with the real LTI curves, with axes in cells.

use super::ReportError;
use crate::jobs::experiment::{case_seed, make_case, run_planner};
use crate::planning::{PlanRequest, QrrtRule};
use qrrt_kernel::grid::components::{label_components, max_components};

/// Lattice side of the picture (the caption's).
pub const SIZE: u32 = 32;
/// Concentration.
pub const R: f32 = 0.5;
/// Tree nodes (the paper's caption: a 20-node tree).
pub const NODES: usize = 20;

/// The figure group.
pub fn run(cfg: &super::ReportConfig, out: &std::path::Path) -> Result<super::Entry, ReportError> {
    let seed = case_seed(cfg.seed, 0, 0);
    let (lattice, start) = make_case(SIZE, R, seed)?;
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; max_components(lattice.cells())];
    let comps = label_components(&lattice, &mut labels, &mut sizes)?;
    let (id, size) = comps.largest().ok_or(ReportError::Missing("a free cell"))?;
    let shade: Vec<bool> = comps.labels().iter().map(|&l| l == id).collect();
    let req = PlanRequest::qrrt(NODES, 9, QrrtRule::Reference);
    let (report, _) = run_planner(&lattice, start, R, &req, seed.wrapping_add(1))?;
    let edges = crate::io::svg::Edges::Lti(crate::agreement::closed_loop_f64(&req.system));
    crate::io::output::write_atomic(
        &out.join("environment.svg"),
        crate::io::svg::render_shaded(&lattice, &report, edges, &shade, true).as_bytes(),
    )?;
    let free = lattice.cells() - lattice.blocked_count();
    Ok(super::Entry {
        figure: "fig:environment".into(),
        title: "A random lattice, its largest component, and a q-RRT tree".into(),
        files: vec!["environment.svg".into()],
        settings: format!(
            "L = {SIZE}, r = {R} (SPEC 1 exact: {} blocked cells), the largest component shaded blue; q-RRT (rule \
             reference, n = 9) grows a {NODES}-node tree from x0, a random cell centre of that component (green); edges \
             are the closed-loop LTI curves; axes in cells.",
            lattice.blocked_count()
        ),
        paper: "A picture (its caption: L = 32, r = 0.5, a 20-node tree); no numbers.".into(),
        ours: format!(
            "{} components; the largest holds {size} of the {free} free cells ({:.1} %). The tree: {} nodes, {} oracle \
             calls, status {}, {} infeasible edges.",
            comps.count(),
            100.0 * f64::from(size) / free.max(1) as f64,
            report.nodes.len(),
            report.oracle_calls,
            report.status,
            report.infeasible_edges
        ),
        difference: format!(
            "None in the settings: L = {SIZE}, r = {R} and a {NODES}-node tree, as the caption gives them (the tree has {} \
             nodes{}).",
            report.nodes.len(),
            if report.nodes.len() == NODES { "" } else { ": the run ended early" }
        ),
        checks: vec![],
    })
}
