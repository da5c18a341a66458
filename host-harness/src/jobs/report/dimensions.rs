//! The paper's experiment in `D` dimensions (section III's cubes and hypercubes, SPEC 7):
//! RRT's oracle calls over q-RRT's for an 11-node tree on random `24^3` and `12^4`
//! lattices, against `r`, beside what the measured reachable share `p` predicts, RRT's `1/p`
//! calls a node over q-RRT's `(pi/4) sqrt(1/p) + 1`.
//!
//! The checks: where a database holds marked entries (`N p >= 1.6`), the measured ratio lies
//! within 15 % of the prediction plus 3 SE. At the full scale, where most databases hold none
//! (`N p < 0.7`), the report says the law does not hold: the measured ratio lies beyond that
//! tolerance, below the prediction.

use super::{Check, Entry, ReportConfig, ReportError};
use crate::jobs::voxel_experiment::{self as vx, VoxelExperimentConfig, VoxelExperimentRow};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::planner::quantum::qround::Search;

/// Database qubits (`N = 512`).
const QUBITS: u32 = 9;
/// The sweeps: dimension, side, concentrations.
const SWEEPS: [(usize, u32, [f32; 5]); 2] =
    [(3, 24, [0.3, 0.4, 0.5, 0.6, 0.65]), (4, 12, [0.4, 0.5, 0.6, 0.7, 0.75])];

/// Cases per concentration.
pub fn cases(cfg: &ReportConfig) -> usize {
    cfg.scale.pick(2000, 50)
}

/// Progress units: cases over both sweeps.
pub fn units(cfg: &ReportConfig) -> u64 {
    (SWEEPS.iter().map(|s| s.2.len()).sum::<usize>() * cases(cfg)) as u64
}

/// The SE of `rrt / qrrt` from the two means' SEs (independent samples, first order).
fn ratio_se(x: &VoxelExperimentRow) -> f64 {
    let (q, qs) = x.qrrt_calls;
    let (r, rs) = x.rrt_calls;
    x.ratio * ((qs / q).powi(2) + (rs / r).powi(2)).sqrt()
}

/// The checks of one row (none between the two regimes).
fn check(x: &VoxelExperimentRow, full: bool) -> Option<Check> {
    let filled = f64::from(1u32 << QUBITS) * x.reachable_share;
    let tol = 0.15 * x.predicted_ratio + 3.0 * ratio_se(x);
    let what = format!("D = {}, r = {:.2}: RRT's calls over q-RRT's (N p = {filled:.2})", x.dim, x.r);
    let basis = "the sqrt(1/p) prediction from the measured p, 15 % + 3 SE of the ratio";
    if filled >= 1.6 {
        Some(Check::new(&what, x.predicted_ratio, x.ratio, tol, basis))
    } else if full && filled < 0.7 {
        Some(Check::refutes(&what, x.predicted_ratio, x.ratio, tol, basis))
    } else {
        None
    }
}

/// The figure group: both sweeps, `dimensions.svg`, `dimensions.csv`.
pub fn run(
    cfg: &ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<Entry, ReportError> {
    let n = cases(cfg);
    let mut rows = Vec::new();
    for (dim, size, rs) in SWEEPS {
        let c = VoxelExperimentConfig {
            size,
            nodes: 11,
            qubits: QUBITS,
            concentrations: rs.to_vec(),
            cases: n,
            seed: cfg.seed,
            searches: vec![Search::default()],
            rrt: true,
            generator: Generator::Exact,
        };
        let results = if dim == 3 { vx::run::<3>(&c, tick)? } else { vx::run::<4>(&c, tick)? };
        rows.extend(vx::summarize(&results, &c.concentrations, &c.searches));
    }
    vx::plot(&rows, &out.join("dimensions.svg"))?;
    let mut csv = String::from(
        "dim,r,cases,spans,qrrt_calls,qrrt_se,rrt_calls,rrt_se,p,ratio,ratio_se,predicted,infeasible_edges\n",
    );
    for x in &rows {
        csv += &format!(
            "{},{},{},{:.4},{:.3},{:.3},{:.3},{:.3},{:.6},{:.4},{:.4},{:.4},{}\n",
            x.dim,
            x.r,
            x.cases,
            x.spanning_share,
            x.qrrt_calls.0,
            x.qrrt_calls.1,
            x.rrt_calls.0,
            x.rrt_calls.1,
            x.reachable_share,
            x.ratio,
            ratio_se(x),
            x.predicted_ratio,
            x.infeasible_edges
        );
    }
    crate::io::output::write_atomic(&out.join("dimensions.csv"), csv.as_bytes())?;
    let full = cfg.scale == super::Scale::Full;
    let checks: Vec<Check> = rows.iter().filter_map(|x| check(x, full)).collect();
    let bad: u64 = rows.iter().map(|x| x.infeasible_edges).sum();
    let line = |d: usize| {
        rows.iter()
            .filter(|x| x.dim == d)
            .map(|x| format!("r = {:.2}: {:.2} (predicted {:.2})", x.r, x.ratio, x.predicted_ratio))
            .collect::<Vec<_>>()
            .join(", ")
    };
    Ok(Entry {
        figure: "section III (d dimensions)".into(),
        title: "q-RRT against RRT on 3-D and 4-D lattices".into(),
        files: vec!["dimensions.svg".into()],
        settings: format!(
            "random 24^3 and 12^4 lattices (SPEC 1's exact generator in D dimensions), an 11-node tree \
             from a random voxel of the largest component, q-RRT with 2^{QUBITS} entries and the \
             adaptive rule against RRT, no range; {n} cases per r; every row in dimensions.csv"
        ),
        paper: "lattices in d dimensions (section III); q-RRT's k grows as sqrt(1/p) (Theorem 1), \
                so its advantage over RRT's 1/p calls a node should grow as the reachable share p falls"
            .into(),
        ours: format!(
            "RRT's calls over q-RRT's, D = 3: {}; D = 4: {}; {bad} tree edges rejected by the f64 reference",
            line(3),
            line(4)
        ),
        difference:
            "the ratio follows the prediction while N p >= 1.6 and flattens below it: at N p < 1 most \
                     databases hold no marked entry, and the adaptive rule spends iterates and a final check \
                     on each before it moves on"
                .into(),
        checks,
    })
}
