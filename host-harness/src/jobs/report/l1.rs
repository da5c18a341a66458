//! Fig. L1Connectivity (section V-D): connectivity and LTI reachability at L1 distance `D`,
//! with Eq. (L1) refitted; Fig. L1proof: the `p` that Eq. (L1inverse) selects for an
//! oracle-call budget `N_X`, against the share measured at that distance, and the oracle
//! calls per node q-RRT then spends.

use super::fit;
use super::ReportError;
use super::{Entry, ReportConfig};
use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
use crate::jobs::experiment::{self, case_seed, make_case, run_planner};
use crate::planning::{L1Request, PlanRequest, QrrtRule};
use crate::stats::mean_se;
use plotters::prelude::*;
use qrrt_kernel::grid::components::{label_components, max_components};
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::planner::{candidate, Budget, Metric, Sampling, Tree};
use qrrt_kernel::theory::{self, L1_A, L1_B, L1_C};
use qrrt_kernel::Rng;
use rayon::prelude::*;

const R: [f32; 6] = [0.45, 0.5, 0.55, 0.6, 0.65, 0.7];
const D: [f32; 9] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0];

/// Progress units of Fig. L1Connectivity: (r, D) points.
pub fn connectivity_units() -> u64 {
    (R.len() * D.len()) as u64
}

/// Fig. L1Connectivity, with Eq. (L1) refitted to our connectivity shares.
pub fn connectivity(
    cfg: &ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<Entry, ReportError> {
    let (lattices, pairs) = cfg.scale.pick((25, 1000), (3, 150));
    let rows = experiment::l1_connectivity(72, &R, &D, lattices, pairs, true, cfg.seed, tick)?;
    experiment::plot_l1(&rows, &out.join("L1Connectivity.svg"))?;
    let xs: Vec<Vec<f64>> = rows.iter().map(|r| vec![f64::from(r.0), f64::from(r.1)]).collect();
    let conn: Vec<f64> = rows.iter().map(|r| r.3).collect();
    let reach: Vec<f64> = rows.iter().map(|r| r.2).collect();
    let init = [f64::from(L1_A), f64::from(L1_B), f64::from(L1_C)];
    let fc = fit::fit(fit::l1_model, &xs, &conn, &init)?;
    let fr = fit::fit(fit::l1_model, &xs, &reach, &init)?;
    let (paper_r2, _) = fit::goodness(fit::l1_model, &init, &xs, &conn);
    let mut csv = String::from("r,D,same_component,lti_reachable\n");
    for r in &rows {
        csv += &format!("{},{},{:.5},{:.5}\n", r.0, r.1, r.3, r.2);
    }
    crate::io::output::write_atomic(&out.join("L1Connectivity.csv"), csv.as_bytes())?;
    let abc = |p: &[f64]| format!("a = {:.3}, b = {:.3}, c = {:.3}", p[0], p[1], p[2]);
    Ok(Entry {
        figure: "fig:L1Connectivity".into(),
        title: "Connectivity against L1 distance, and Eq. L1".into(),
        files: vec!["L1Connectivity.svg".into()],
        settings: format!(
            "L = 72, r = {R:?}, D = {D:?}; {lattices} lattices x {pairs} pairs per (r, D): a uniform free point (the paper's \
             free-random point, any component) and a uniform point of the L1 sphere of radius D around it (off the map \
             counts as not connected). \
             {} points; Eq. L1 refitted by Levenberg-Marquardt. Data in `L1Connectivity.csv`.",
            rows.len()
        ),
        paper: "Eq. L1, p = a e^{(b r + c) D} with a = 0.479, b = -1.72, c = 0.674 and R² = 0.981 (336 data points).".into(),
        ours: format!(
            "same component: {} with R² = {:.3}; the paper's coefficients give R² = {paper_r2:.3} on our points. LTI \
             reachable: {} with R² = {:.3}.",
            abc(&fc.params),
            fc.r2,
            abc(&fr.params),
            fr.r2
        ),
        difference: {
            // Where the LTI-reachable share lies below the same-component share, and the ratio
            // between them at the smallest and largest D (over the concentrations).
            let below = rows.iter().filter(|r| r.2 < r.3).count();
            let ratio_at = |d: f32| -> f64 {
                let v: Vec<f64> = rows.iter().filter(|r| r.1 == d && r.3 > 0.0).map(|r| r.2 / r.3).collect();
                v.iter().sum::<f64>() / v.len().max(1) as f64
            };
            let (d_lo, d_hi) = (D[0], D[D.len() - 1]);
            // Eq. L1 grows with D where b r + c > 0, r < -c / b.
            let turn = -f64::from(L1_C) / f64::from(L1_B);
            format!(
                "Eq. L1 describes connectivity; the LTI oracle reaches a smaller share at {below} of the {} (r, D) points, \
                 on average {:.2} of the same-component share at D = {d_lo} and {:.3} at D = {d_hi}, so `--rule l1` with \
                 Eq. L1's coefficients over-estimates p for the LTI oracle. Eq. L1 also grows with D for r < {turn:.3} \
                 (b r + c > 0), where it is no model of connectivity at all.",
                rows.len(),
                ratio_at(d_lo),
                ratio_at(d_hi)
            )
        },
        checks: vec![
            super::Check::new(
                "R² of Eq. L1 refitted to our connectivity points",
                0.981,
                fc.r2,
                0.01,
                "the paper's fit quality, to its printed 3 digits and 0.01 of fitting noise",
            ),
            super::Check::refutes(
                "R² of Eq. L1 with the paper's coefficients on our connectivity points",
                0.981,
                paper_r2,
                0.01,
                "the same tolerance as the refit, which meets it",
            ),
        ],
    })
}

/// Oracle-call budgets of Fig. L1proof (Eq. L1inverse has no positive D at r = 0.5 for N_X = 1).
pub const NX: [f32; 5] = [2.0, 3.0, 4.0, 6.0, 8.0];
/// Database qubits of Fig. L1proof.
pub const QUBITS: u32 = 14;
/// Pairs per lattice of Fig. L1proof's measurement in Eq. L1's own protocol.
const FREE_PAIRS: usize = 1000;

fn proof_sizes(cfg: &ReportConfig) -> (usize, usize) {
    // (lattices for the share, q-RRT runs for the calls per node)
    cfg.scale.pick((40, 20), (3, 1))
}

/// Progress units of Fig. L1proof: lattices plus runs, per N_X.
pub fn proof_units(cfg: &ReportConfig) -> u64 {
    let (l, q) = proof_sizes(cfg);
    (NX.len() * (l + q)) as u64
}

/// One lattice: the shares of a 2^14 database of L1-sphere candidates around a random start
/// in the largest component that the LTI oracle reaches and that share its component.
fn database_share(seed: u64, d: f32) -> Result<(f64, f64), ReportError> {
    let (lattice, start) = make_case(72, 0.5, seed)?;
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; max_components(lattice.cells())];
    let comps = label_components(&lattice, &mut labels, &mut sizes)?;
    let own = comps.label(start.x as u32, start.y as u32);
    let tree: Tree<2> = Tree::new(start);
    let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
    let mut rng = Rng::seed_from_u64(seed.wrapping_add(1));
    let n = 1usize << QUBITS;
    let (mut reach, mut conn) = (0usize, 0usize);
    for _ in 0..n {
        let (t, _) = candidate(&tree, Metric::L2, Sampling::L1Sphere { distance: d }, 72, 72, &mut rng)?;
        reach += usize::from(oracle.query(start, t)?);
        conn += usize::from(comps.label(t.x as u32, t.y as u32) == own);
    }
    Ok((reach as f64 / n as f64, conn as f64 / n as f64))
}

/// One point of Fig. L1proof.
#[derive(Debug, Clone)]
struct ProofPoint {
    nx: f32,
    d: f32,
    p_selected: f64,
    reach: (f64, f64),
    conn: (f64, f64),
    /// Eq. L1's own protocol at D_L1 (a free random point of any component, a uniform point of
    /// its L1 sphere): (same component, LTI reachable).
    free: (f64, f64),
    calls_per_node: (f64, f64),
    runs_with_nodes: usize,
    runs: usize,
}

/// Fig. L1proof.
pub fn proof(
    cfg: &ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<Entry, ReportError> {
    let (lattices, runs) = proof_sizes(cfg);
    let r = 0.5f32;
    let mut points = Vec::new();
    for (ni, &nx) in NX.iter().enumerate() {
        let d = theory::l1_distance(r, nx).map_err(|source| ReportError::L1Inverse { budget: nx, source })?;
        // Eq. imax: N_X = pi/4 sqrt(1/p), so p = pi^2 / (16 N_X^2).
        let p_selected = std::f64::consts::PI.powi(2) / (16.0 * f64::from(nx).powi(2));
        let shares: Vec<(f64, f64)> = (0..lattices)
            .into_par_iter()
            .map(|li| {
                let s = database_share(case_seed(cfg.seed, ni, li), d);
                tick();
                s
            })
            .collect::<Result<_, _>>()?;
        let per_node: Vec<Option<f64>> = (0..runs)
            .into_par_iter()
            .map(|ri| {
                let seed = case_seed(cfg.seed ^ 0x5eed, ni, ri);
                let (lattice, start) = make_case(72, r, seed)?;
                let mut req = PlanRequest::qrrt(6, QUBITS, QrrtRule::L1)
                    .with_tree(|t| t.l1 = L1Request::OracleBudget(nx));
                req.budget = Budget { databases: 60, ..Budget::default() };
                let (rep, _) = run_planner(&lattice, start, r, &req, seed.wrapping_add(1))?;
                tick();
                let admitted = rep.nodes.len().saturating_sub(1);
                Ok::<_, ReportError>((admitted > 0).then(|| rep.oracle_calls as f64 / admitted as f64))
            })
            .collect::<Result<_, _>>()?;
        let got: Vec<f64> = per_node.iter().flatten().copied().collect();
        // The protocol Eq. L1 was fitted in (as Fig. L1Connectivity measures it).
        let free_rows = experiment::l1_connectivity(
            72,
            &[r],
            &[d],
            lattices,
            FREE_PAIRS,
            true,
            case_seed(cfg.seed ^ 0xf1ee, ni, 0),
            &|| {},
        )?;
        let free = free_rows.first().map_or((f64::NAN, f64::NAN), |row| (row.3, row.2));
        points.push(ProofPoint {
            nx,
            d,
            p_selected,
            reach: mean_se(&shares.iter().map(|s| s.0).collect::<Vec<_>>()),
            conn: mean_se(&shares.iter().map(|s| s.1).collect::<Vec<_>>()),
            free,
            calls_per_node: mean_se(&got),
            runs_with_nodes: got.len(),
            runs,
        });
    }
    write_svg(&out.join("L1proof.svg"), (1200, 460), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let halves = root.split_evenly((1, 2));
        let mut left = ChartBuilder::on(&halves[0])
            .caption(
                "L = 72, r = 0.5, 2^14 entries: p selected by Eq. L1inverse vs measured",
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(1.5..8.5, (1e-4f64..1.0).log_scale())
            .map_err(e)?;
        left.configure_mesh().x_desc("oracle-call budget N_X").y_desc("share").draw().map_err(e)?;
        let line = |f: &dyn Fn(&ProofPoint) -> f64| -> Vec<(f64, f64)> {
            points.iter().map(|p| (f64::from(p.nx), f(p).max(1e-4))).collect()
        };
        draw_series(&mut left, &line(&|p| p.p_selected), "p = pi^2/(16 N_X^2) (selected)", PALETTE[0], 4)?;
        draw_series(
            &mut left,
            &line(&|p| p.free.0),
            "same component at D_L1, free random point (Eq. L1's protocol)",
            PALETTE[4],
            4,
        )?;
        draw_series(
            &mut left,
            &line(&|p| p.free.1),
            "LTI reachable at D_L1, free random point",
            PALETTE[5],
            4,
        )?;
        draw_series(
            &mut left,
            &line(&|p| p.conn.0),
            "same component at D_L1, q-RRT's draw (largest component, push-out)",
            PALETTE[1],
            4,
        )?;
        draw_series(&mut left, &line(&|p| p.reach.0), "LTI reachable at D_L1, q-RRT's draw", PALETTE[2], 4)?;
        draw_legend(&mut left, SeriesLabelPosition::LowerLeft)?;
        let top =
            points.iter().map(|p| p.calls_per_node.0).filter(|v| v.is_finite()).fold(10.0f64, f64::max) * 4.0;
        let mut right = ChartBuilder::on(&halves[1])
            .caption(
                "oracle calls per node q-RRT spends (rule l1, 6-node trees, bars 95 % CI)",
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(1.5..8.5, (1.0f64..top).log_scale())
            .map_err(e)?;
        right.configure_mesh().x_desc("oracle-call budget N_X").y_desc("calls per node").draw().map_err(e)?;
        draw_series(&mut right, &[(1.5, 1.5), (8.5, 8.5)], "N_X (the budget)", PALETTE[0], 0)?;
        let spent: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.calls_per_node.0.is_finite())
            .map(|p| (f64::from(p.nx), p.calls_per_node.0))
            .collect();
        draw_series(&mut right, &spent, "spent (runs that admitted nodes)", PALETTE[3], 4)?;
        right
            .draw_series(points.iter().filter(|p| p.calls_per_node.1.is_finite()).map(|p| {
                let (m, h) = (p.calls_per_node.0, 1.96 * p.calls_per_node.1);
                ErrorBar::new_vertical(
                    f64::from(p.nx),
                    (m - h).max(1.0),
                    m,
                    m + h,
                    PALETTE[3].stroke_width(1),
                    6,
                )
            }))
            .map_err(e)?;
        draw_legend(&mut right, SeriesLabelPosition::UpperLeft)
    })?;
    let table: Vec<String> = points
        .iter()
        .map(|p| {
            let calls = if p.calls_per_node.0.is_finite() {
                let se = if p.calls_per_node.1.is_finite() { format!(" +- {:.1}", p.calls_per_node.1) } else { String::new() };
                format!("{:.1}{se} calls per node ({} of {} runs admitted nodes)", p.calls_per_node.0, p.runs_with_nodes, p.runs)
            } else {
                format!("no node admitted in {} runs of 60 databases", p.runs)
            };
            format!(
                "N_X = {}: D_L1 = {:.2}, p selected {:.4}; in Eq. L1's protocol same-component {:.4}, LTI-reachable {:.5}; \
                 q-RRT's draw same-component {:.4} +- {:.4}, LTI-reachable {:.5} +- {:.5}; {calls}",
                p.nx, p.d, p.p_selected, p.free.0, p.free.1, p.conn.0, p.conn.1, p.reach.0, p.reach.1
            )
        })
        .collect();
    Ok(Entry {
        figure: "fig:L1proof".into(),
        title: "Selecting p from an oracle-call budget (Eq. L1inverse)".into(),
        files: vec!["L1proof.svg".into()],
        settings: format!(
            "L = 72, r = 0.5, N_X = {NX:?}. The shares at D_L1 in two protocols: Eq. L1's own (the one it was fitted \
             in, as Fig. L1Connectivity measures it: a free random point of any component and a uniform point of its L1 \
             sphere, {lattices} lattices x {FREE_PAIRS} pairs per N_X), and, as a labelled variant, q-RRT's draw (databases \
             of 2^14 L1-sphere candidates pushed out from a random start in the largest component, {lattices} lattices \
             per N_X); {runs} q-RRT runs per N_X (rule l1 with --oracle-budget N_X, n = 14, a 6-node tree, at most 60 \
             databases) for the calls per node."
        ),
        paper: "As N_X increases, the measured p comes closer to the selected one (a plot, no numbers).".into(),
        ours: table.join("; "),
        difference: {
            let ratio = |f: fn(&ProofPoint) -> f64| {
                let v: Vec<f64> = points.iter().map(|p| f(p) / p.p_selected).collect();
                (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0f64, f64::max))
            };
            let (f_lo, f_hi) = ratio(|p| p.free.0);
            let (c_lo, c_hi) = ratio(|p| p.conn.0);
            let (r_lo, r_hi) = ratio(|p| p.reach.0);
            format!(
                "Eq. L1inverse selects p from a fit to connectivity. In Eq. L1's own protocol the same-component share at \
                 D_L1 is {f_lo:.2} to {f_hi:.2} times the selected p; in q-RRT's draw (the labelled variant, which starts in \
                 the largest component and pushes near draws out) it is {c_lo:.2} to {c_hi:.2} times it, so most of that \
                 variant's gap is the protocol. What q-RRT meets with the LTI oracle is the LTI-reachable share, {r_lo:.3} \
                 to {r_hi:.3} times the selected p, so it spends more calls per node than N_X, or admits nothing within \
                 its 60 databases."
            )
        },
        checks: vec![],
    })
}
