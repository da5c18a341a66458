//! Fig. infillsigmoid (section IV-C): measure `p*(r, L)`, the chance that a uniform free
//! point and a uniform point of the map are connected, on a grid of `(r, L)`, and refit
//! Eq. (pstar) by nonlinear least squares ([`super::fit`]). The same pairs also give the
//! share the LTI oracle reaches, and the same model is fitted to it (the paper calls that
//! parameter space unmanageable); that fit is the built-in model of `--rule fitted`.

use super::fit::{self, Fit};
use super::ReportError;
use crate::io::maps::{FreeCells, HostLattice};
use crate::io::plot::{write_svg, PALETTE};
use crate::jobs::experiment::case_seed;
use plotters::prelude::*;
use qrrt_kernel::grid::components::{label_components, max_components};
use qrrt_kernel::grid::generate::Generator;
use qrrt_kernel::grid::sample::uniform_point;
use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
use qrrt_kernel::Rng;
use rayon::prelude::*;
use serde::Serialize;

/// The concentrations of the grid: 0 to 0.9 in steps of 0.05 (19 values).
pub fn grid_r() -> Vec<f64> {
    (0..19).map(|i| i as f64 * 0.05).collect()
}

/// The lattice sides of the grid (11 values): 19 x 11 = 209 points, the paper's count.
pub const GRID_L: [u32; 11] = [8, 12, 16, 20, 24, 32, 40, 48, 64, 72, 96];

/// One measured grid point.
#[derive(Debug, Clone, Serialize)]
pub struct Point {
    /// Concentration.
    pub r: f64,
    /// Lattice side.
    pub l: u32,
    /// Pairs tested.
    pub tests: u64,
    /// Share of pairs in the same component (the paper's `p*`), on the open lattice.
    pub connected: f64,
    /// The same share on the periodic lattice (torus adjacency, as section IV-C estimates
    /// p*): the same lattices and pairs.
    pub connected_periodic: f64,
    /// Share of pairs the LTI oracle reaches.
    pub reachable: f64,
}

/// Connectivity and reachability of `pairs` pairs in each of `lattices` random lattices
/// (SPEC 1 `exact`) at every grid point; `tick` once per grid point.
pub fn measure(
    lattices: usize,
    pairs: usize,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<Point>, ReportError> {
    let grid: Vec<(f64, u32)> = grid_r().into_iter().flat_map(|r| GRID_L.map(|l| (r, l))).collect();
    grid.par_iter()
        .enumerate()
        .map(|(gi, &(r, l))| {
            let (mut conn, mut torus, mut reach, mut tests) = (0u64, 0u64, 0u64, 0u64);
            for li in 0..lattices {
                let mut rng = Rng::seed_from_u64(case_seed(seed, gi, li));
                let lattice = crate::planning::random_lattice(l, r as f32, Generator::Exact, &mut rng)?;
                let (c, p, h, t) = one_lattice(&lattice, pairs, &mut rng)?;
                conn += c;
                torus += p;
                reach += h;
                tests += t;
            }
            tick();
            let share = |k: u64| if tests == 0 { f64::NAN } else { k as f64 / tests as f64 };
            Ok(Point {
                r,
                l,
                tests,
                connected: share(conn),
                connected_periodic: share(torus),
                reachable: share(reach),
            })
        })
        .collect()
}

/// `(connected, connected on the torus, reachable, tests)` of `pairs` pairs in one lattice
/// (none when it has no free cell).
fn one_lattice(
    lattice: &HostLattice,
    pairs: usize,
    rng: &mut Rng,
) -> Result<(u64, u64, u64, u64), ReportError> {
    let mut labels = vec![0u32; lattice.cells()];
    let mut sizes = vec![0u32; max_components(lattice.cells())];
    let comps = label_components(lattice, &mut labels, &mut sizes)?;
    let (w, h) = (lattice.width(), lattice.height());
    let free = FreeCells::of(&comps, w, h);
    if free.is_empty() {
        return Ok((0, 0, 0, 0));
    }
    let torus = crate::io::maps::periodic_labels(lattice);
    let at = |x: u32, y: u32| torus.get((y * w + x) as usize).copied();
    let mut oracle = LtiOracle::new(lattice, &LtiSystem::PAPER)?;
    let (mut conn, mut periodic, mut reach) = (0u64, 0u64, 0u64);
    for _ in 0..pairs {
        let (x1, cell) = free.random_point(rng)?;
        let x2 = uniform_point(w, h, rng);
        // The cell of x1 is free, so its label is Some: equal labels mean the same component.
        let same = comps.label(x2.x as u32, x2.y as u32) == comps.label(cell.0, cell.1);
        conn += u64::from(same);
        periodic += u64::from(at(x2.x as u32, x2.y as u32) == at(cell.0, cell.1));
        reach += u64::from(oracle.query(x1, x2)?);
    }
    Ok((conn, periodic, reach, pairs as u64))
}

/// The paper's coefficients `[a, b, c, d, f]` (Eq. pstar).
pub const PAPER: [f64; 5] = [-0.1597, -54.59, 0.3212, 1.195, 0.9542];
/// The authors' code's coefficients.
pub const CODE: [f64; 5] = [-0.156, -64.9, 0.3407, 1.808, 0.931];

/// Which measured share a fit is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Share {
    /// Same component, open lattice.
    Open,
    /// Same component, periodic lattice (torus).
    Periodic,
    /// LTI-reachable.
    Reachable,
}

impl Share {
    fn of(self, p: &Point) -> f64 {
        match self {
            Share::Open => p.connected,
            Share::Periodic => p.connected_periodic,
            Share::Reachable => p.reachable,
        }
    }
}

/// The tested points as fit data: `(r, L)` and the chosen share.
fn data(points: &[Point], share: Share) -> (Vec<Vec<f64>>, Vec<f64>) {
    points.iter().filter(|p| p.tests > 0).map(|p| (vec![p.r, f64::from(p.l)], share.of(p))).unzip()
}

/// Fit Eq. (pstar) to one of the measured shares by ordinary least squares, as the paper did,
/// from the paper's coefficients.
pub fn fit_points(points: &[Point], share: Share) -> Result<Fit, ReportError> {
    let (xs, ys) = data(points, share);
    fit::fit(fit::pstar_model, &xs, &ys, &PAPER)
}

/// R² of the given coefficients on one of the measured shares.
pub fn r2_of(points: &[Point], share: Share, coefficients: &[f64]) -> f64 {
    let (xs, ys) = data(points, share);
    fit::goodness(fit::pstar_model, coefficients, &xs, &ys).0
}

/// The figure: measured shares (dots) against `r`, one colour per `L` (a subset of the grid
/// for legibility). Left, connectivity with our fit (solid) and the paper's Eq. (pstar)
/// (dashed); right, on a log scale (the small shares set k), LTI reachability with the fit
/// of `--rule fitted`.
pub fn plot(
    points: &[Point],
    share: Share,
    conn: &Fit,
    reach: &Fit,
    path: &std::path::Path,
) -> Result<(), ReportError> {
    let shown = [8u32, 16, 32, 72, 96];
    let curve = |theta: &[f64], l: u32, floor: f64| -> Vec<(f64, f64)> {
        (0..=90)
            .map(|k| k as f64 * 0.01)
            .map(|r| (r, fit::pstar_model(theta, &[r, f64::from(l)]).0.max(floor)))
            .collect()
    };
    write_svg(path, (1200, 480), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let halves = root.split_evenly((1, 2));
        let mut left = ChartBuilder::on(&halves[0])
            .caption(
                if share == Share::Periodic {
                    "connectivity p* on periodic lattices: measured (dots), our fit (solid), paper's Eq. pstar (dashed)"
                } else {
                    "connectivity p* on open lattices: measured (dots), our fit (solid), paper's Eq. pstar (dashed)"
                },
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(0.0..0.9, 0.0..1.02)
            .map_err(e)?;
        left.configure_mesh().x_desc("concentration r").y_desc("share").draw().map_err(e)?;
        for (i, &l) in shown.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            left.draw_series(LineSeries::new(curve(&conn.params, l, 0.0), c.stroke_width(2)))
                .map_err(e)?
                .label(format!("L = {l}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            left.draw_series(DashedLineSeries::new(curve(&PAPER, l, 0.0), 5, 4, c.stroke_width(1)))
                .map_err(e)?;
            left.draw_series(
                points
                    .iter()
                    .filter(|p| p.l == l && p.tests > 0)
                    .map(|p| Circle::new((p.r, share.of(p)), 3, c.filled())),
            )
            .map_err(e)?;
        }
        crate::io::plot::draw_legend(&mut left, SeriesLabelPosition::UpperRight)?;
        let floor = 1e-5;
        let mut right = ChartBuilder::on(&halves[1])
            .caption(
                "LTI reachability (log scale): measured (dots), Eq. pstar refitted (solid)",
                ("sans-serif", 13),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..0.9, (floor..1.1).log_scale())
            .map_err(e)?;
        right.configure_mesh().x_desc("concentration r").y_desc("share").draw().map_err(e)?;
        for (i, &l) in shown.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            right
                .draw_series(LineSeries::new(curve(&reach.params, l, floor), c.stroke_width(2)))
                .map_err(e)?
                .label(format!("L = {l}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
            right
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.l == l && p.tests > 0 && p.reachable > 0.0)
                        .map(|p| Circle::new((p.r, p.reachable), 3, c.filled())),
                )
                .map_err(e)?;
        }
        crate::io::plot::draw_legend(&mut right, SeriesLabelPosition::LowerLeft)
    })?;
    Ok(())
}

/// Whether `theta` is the kernel's built-in `LTI_FIT` (to its f32 digits).
fn builtin_note(theta: &[f64]) -> String {
    let k = qrrt_kernel::theory::PStarCoefficients::LTI_FIT;
    let builtin = [k.a, k.b, k.c, k.d, k.f];
    let same = theta.iter().zip(builtin).all(|(t, b)| ((*t as f32) - b).abs() <= 1e-6 * b.abs().max(1.0));
    if same {
        " (the kernel's built-in `LTI_FIT`, to its f32 digits)".into()
    } else {
        format!(
            "; the kernel's built-in `LTI_FIT` (from the full report at seed 2023) is a = {}, b = {}, c = {}, d = {}, f = {}",
            k.a, k.b, k.c, k.d, k.f
        )
    }
}

/// Coefficients as a JSON object `{a, b, c, d, f}` (the `--coefficients` file format).
pub fn coefficients_json(theta: &[f64]) -> String {
    let names = ["a", "b", "c", "d", "f"];
    let body: Vec<String> = names.iter().zip(theta).map(|(n, v)| format!("  \"{n}\": {v}")).collect();
    format!("{{\n{}\n}}\n", body.join(",\n"))
}

fn coef_text(theta: &[f64]) -> String {
    format!(
        "a = {:.4}, b = {:.2}, c = {:.4}, d = {:.3}, f = {:.4}",
        theta[0], theta[1], theta[2], theta[3], theta[4]
    )
}

/// The figure group: measure, fit both models, plot, and write the LTI coefficients.
pub fn run(
    cfg: &super::ReportConfig,
    out: &std::path::Path,
    tick: &(dyn Fn() + Sync),
) -> Result<super::Entry, ReportError> {
    let (lattices, pairs) = cfg.scale.pick((25, 1000), (3, 150));
    let points = measure(lattices, pairs, cfg.seed, tick)?;
    // The lattice of the figure and its checks (`--periodic`: the torus section IV-C names),
    // and the other one, fitted and printed beside it.
    let (main, other) =
        if cfg.periodic { (Share::Periodic, Share::Open) } else { (Share::Open, Share::Periodic) };
    let name = |s: Share| if s == Share::Periodic { "periodic" } else { "open" };
    let conn = fit_points(&points, main)?;
    let alt = fit_points(&points, other)?;
    let reach = fit_points(&points, Share::Reachable)?;
    plot(&points, main, &conn, &reach, &out.join("infillsigmoid.svg"))?;
    let mut csv = String::from("r,L,tests,connected,connected_periodic,reachable\n");
    for p in &points {
        csv += &format!(
            "{},{},{},{:.5},{:.5},{:.5}\n",
            p.r, p.l, p.tests, p.connected, p.connected_periodic, p.reachable
        );
    }
    crate::io::output::write_atomic(&out.join("infill_points.csv"), csv.as_bytes())?;
    crate::io::output::write_atomic(
        &out.join("lti_coefficients.json"),
        coefficients_json(&reach.params).as_bytes(),
    )?;
    let paper_r2 = r2_of(&points, main, &PAPER);
    let code_r2 = r2_of(&points, main, &CODE);
    let paper_r2_alt = r2_of(&points, other, &PAPER);
    // The paper's p* over ours at L = 72, r = 0.45 to 0.55 (the experiments' setting), on
    // both lattices.
    let ratio = |s: Share| -> (f64, f64) {
        let v: Vec<f64> = points
            .iter()
            .filter(|p| p.l == 72 && (0.44..0.56).contains(&p.r) && s.of(p) > 0.0)
            .map(|p| fit::pstar_model(&PAPER, &[p.r, 72.0]).0 / s.of(p))
            .collect();
        (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(0.0f64, f64::max))
    };
    let ((open_lo, open_hi), (torus_lo, torus_hi)) = (ratio(Share::Open), ratio(Share::Periodic));
    let (paper_r2_open, paper_r2_torus) =
        if main == Share::Open { (paper_r2, paper_r2_alt) } else { (paper_r2_alt, paper_r2) };
    let tests: u64 = points.iter().map(|p| p.tests).sum();
    // The largest gap between our connectivity surface and the paper's over the grid.
    let gap = points
        .iter()
        .map(|p| {
            let x = [p.r, f64::from(p.l)];
            (fit::pstar_model(&conn.params, &x).0 - fit::pstar_model(&PAPER, &x).0).abs()
        })
        .fold(0.0f64, f64::max);
    Ok(super::Entry {
        figure: "fig:infillsigmoid".into(),
        title: "Connectivity p*(r, L) and its logistic model, refitted; the same model fitted to LTI reachability".into(),
        files: vec!["infillsigmoid.svg".into()],
        settings: format!(
            "{} (r, L) points: r = 0, 0.05, ..., 0.9 and L = {:?}; {lattices} random lattices (SPEC 1 exact) x {pairs} pairs \
             (a uniform free point, a uniform point of the map) per point, {tests} tests in all (the paper: 209 points x 25 x 1,000 \
             = 5.225 M; its grid is not printed). Connectivity on open lattices and on periodic ones (torus adjacency, \
             as section IV-C says it estimated p*), the same lattices and pairs; the figure and the checks use the {} \
             lattice (`--periodic` for the other). Fitted by Levenberg-Marquardt (`levenberg-marquardt` crate) from the paper's \
             coefficients, by ordinary least squares as the paper did. Data in `infill_points.csv`; the LTI fit in \
             `lti_coefficients.json` (the file `--coefficients` reads).",
            points.len(),
            GRID_L,
            name(main)
        ),
        paper: format!(
            "{} with R² = 0.9957; the authors' code uses {}.",
            coef_text(&PAPER),
            coef_text(&CODE)
        ),
        ours: format!(
            "connectivity on {} lattices: {} with R² = {:.4} (RMS residual {:.4}); on these points the paper's coefficients \
             give R² = {paper_r2:.4} and the code's {code_r2:.4}. On {} lattices: {} with R² = {:.4}; the paper's coefficients \
             give R² = {paper_r2_alt:.4}. LTI reachability: {} with R² = {:.4} (RMS {:.4}){}.",
            name(main),
            coef_text(&conn.params),
            conn.r2,
            conn.rmse,
            name(other),
            coef_text(&alt.params),
            alt.r2,
            coef_text(&reach.params),
            reach.r2,
            reach.rmse,
            builtin_note(&reach.params)
        ),
        difference: format!(
            "Neither lattice reproduces the paper's surface. The paper's coefficients fit our open lattices better (R² \
             {paper_r2_open:.4}) than our periodic ones ({paper_r2_torus:.4}), although section IV-C names a periodic lattice; \
             at L = 72 and r = 0.45 to 0.55 the paper's p* is {open_lo:.2} to {open_hi:.2} times our open connectivity and \
             {torus_lo:.2} to {torus_hi:.2} times our periodic one. The coefficients differ more than the surfaces: the \
             largest gap between our fitted connectivity surface and the paper's on the grid is {gap:.3}. b and a trade off (only a (L - b) is well determined), so the coefficients are \
             not comparable one by one. Reachability is much lower than connectivity at long range (the LTI curve must stay \
             free, not just the component), and above r = 0.45 at L = 72 the fitted logistic has fallen to its d/L² \
             tail. The fit is of the share from one free point; a tree's nearest node is nearer, and the tree lives in the \
             largest component, so the shares q-RRT meets are higher and `--rule fitted` over-rotates (the results \
             section gives its calls)."
        ),
        checks: vec![
            super::Check::new(
                "R² of Eq. pstar fitted to connectivity",
                0.9957,
                conn.r2,
                0.01,
                "the paper's fit quality; ours on our own grid",
            ),
            super::Check::new(
                "R² of Eq. pstar with the paper's coefficients on our connectivity points",
                0.9957,
                paper_r2,
                0.02,
                "the paper's surface explains our points to within 2 % of their variance of how well it explains its own",
            ),
        ],
    })
}
