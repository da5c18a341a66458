//! The paper's other measured figures: Fig. pstarest (section V-A, database shares against
//! p* and p2*) and Fig. L1Connectivity (section V-D).

use super::*;

/// Section V-A (Fig. pstarest): the share of reachable entries in one fresh `2^n` database
/// after growing an `M`-node tree, over many random lattices, against `p*` and `p2*`.
pub fn pstar_shares(
    size: u32,
    r: f32,
    nodes: usize,
    qubits: u32,
    cases: usize,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<f64>, ExperimentError> {
    use qrrt_kernel::oracle::{LtiOracle, LtiSystem, Reachability};
    use qrrt_kernel::planner::{candidate, Metric, Sampling, Tree, TreeStore};
    (0..cases)
        .into_par_iter()
        .map(|case| {
            let s = case_seed(seed, 0, case);
            let (lattice, start) = make_case(size, r, s)?;
            // Grow the tree with q-RRT (reference rule), then rebuild it for sampling.
            let req = PlanRequest::qrrt(nodes, 9, QrrtRule::Reference);
            let (report, _) = run_planner(&lattice, start, r, &req, s.wrapping_add(1))?;
            let mut tree: Tree<64> = Tree::new(start);
            for (n, &p) in report.nodes.iter().zip(&report.parents).skip(1) {
                tree.push(Point::new(n[0], n[1]), p)?;
            }
            let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
            let mut rng = Rng::seed_from_u64(s.wrapping_add(2));
            let n = 1usize << qubits;
            let mut good = 0usize;
            for _ in 0..n {
                let (t, parent) = candidate(
                    &tree,
                    Metric::L2,
                    Sampling::Uniform,
                    lattice.width(),
                    lattice.height(),
                    &mut rng,
                )?;
                let from = tree.nodes()[parent as usize];
                good += usize::from(oracle.reachable(from, t, &mut rng)?);
            }
            tick();
            Ok(good as f64 / n as f64)
        })
        .collect()
}

/// Section V-D (Fig. L1Connectivity): for each concentration, the share of targets at L1
/// distance `D` from a random free point that the LTI oracle reaches, and the share that
/// lies in the same component (the paper's "connectivity"). The point is uniform in the
/// largest component, or with `any_free` uniform over all free cells (the paper's
/// "free-random point"). Rows are `(r, D, reachable, connected)`.
#[allow(clippy::too_many_arguments)]
pub fn l1_connectivity(
    size: u32,
    concentrations: &[f32],
    distances: &[f32],
    lattices: usize,
    pairs: usize,
    any_free: bool,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<(f32, f32, f64, f64)>, ExperimentError> {
    use qrrt_kernel::grid::components::{label_components, max_components};
    use qrrt_kernel::oracle::{LtiOracle, LtiSystem};
    let jobs: Vec<(usize, usize)> =
        (0..concentrations.len()).flat_map(|ri| (0..distances.len()).map(move |di| (ri, di))).collect();
    jobs.par_iter()
        .map(|&(ri, di)| {
            let (r, d) = (concentrations[ri], distances[di]);
            let (mut reach, mut conn, mut total) = (0usize, 0usize, 0usize);
            for l in 0..lattices {
                let s = case_seed(seed, ri, l);
                let (lattice, _) = make_case(size, r, s)?;
                let mut labels = vec![0u32; lattice.cells()];
                let mut sizes = vec![0u32; max_components(lattice.cells())];
                let comps = label_components(&lattice, &mut labels, &mut sizes)?;
                let (largest, _) = comps.largest().ok_or(ExperimentError::NoFreeCell)?;
                let free = any_free
                    .then(|| crate::io::maps::FreeCells::of(&comps, lattice.width(), lattice.height()));
                let mut oracle = LtiOracle::new(&lattice, &LtiSystem::PAPER)?;
                let mut rng = Rng::seed_from_u64(s ^ (di as u64) << 40);
                let (w, h) = (lattice.width() as f32, lattice.height() as f32);
                for _ in 0..pairs {
                    let (Point { x: px, y: py }, id) = match &free {
                        Some(free) => {
                            let (p, cell) = free.random_point(&mut rng)?;
                            (p, comps.label(cell.0, cell.1).unwrap_or(largest))
                        }
                        None => (comps.random_point(largest, &mut rng)?, largest),
                    };
                    // Uniform on the L1 sphere: a uniform point of the diamond's perimeter.
                    let u = rng.unit_f32() * 4.0;
                    let (side, f) = (u as u32, u.fract());
                    let (dx, dy) = match side {
                        0 => (d * (1.0 - f), d * f),
                        1 => (-d * f, d * (1.0 - f)),
                        2 => (-d * (1.0 - f), -d * f),
                        _ => (d * f, -d * (1.0 - f)),
                    };
                    let (tx, ty) = (px + dx, py + dy);
                    total += 1;
                    if tx < 0.0 || ty < 0.0 || tx >= w || ty >= h {
                        continue;
                    }
                    let t = Point::new(tx, ty);
                    reach += usize::from(oracle.query(Point::new(px, py), t)?);
                    conn += usize::from(comps.label(tx as u32, ty as u32) == Some(id));
                }
            }
            tick();
            Ok((r, d, reach as f64 / total as f64, conn as f64 / total as f64))
        })
        .collect()
}

/// Histogram of shares with `p*` and `p2*` marked (Fig. pstarest).
pub fn plot_pstar(
    shares: &[f64],
    p_star: f64,
    p2_star: f64,
    path: &std::path::Path,
    title: &str,
) -> Result<(), ExperimentError> {
    let bins = 20usize;
    let hi = shares.iter().copied().fold(p2_star.max(p_star), f64::max) * 1.1;
    let width = hi / bins as f64;
    let mut counts = vec![0u32; bins];
    for &s in shares {
        let b = ((s / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1) as f64 * 1.15;
    crate::io::plot::write_svg(path, (720, 440), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..hi, 0.0..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("share of reachable database entries")
            .y_desc("cases")
            .draw()
            .map_err(e)?;
        let blue = RGBColor(30, 136, 229);
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                Rectangle::new(
                    [(i as f64 * width, 0.0), ((i + 1) as f64 * width, c as f64)],
                    blue.mix(0.6).filled(),
                )
            }))
            .map_err(e)?;
        for (x, name, color) in
            [(p_star, "p*", RGBColor(216, 27, 96)), (p2_star, "p2*", RGBColor(0, 137, 123))]
        {
            chart
                .draw_series(LineSeries::new(vec![(x, 0.0), (x, top)], color.stroke_width(2)))
                .map_err(e)?
                .label(format!("{name} = {x:.3}"))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(e)?;
        Ok(())
    })?;
    Ok(())
}

/// Measured L1 connectivity and reachability against Eq. (L1) (Fig. L1Connectivity).
pub fn plot_l1(rows: &[(f32, f32, f64, f64)], path: &std::path::Path) -> Result<(), ExperimentError> {
    crate::io::plot::write_svg(path, (760, 480), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let dmax = rows.iter().map(|r| r.1 as f64).fold(1.0, f64::max);
        let mut chart = ChartBuilder::on(root)
        .caption(
            "L1 distance vs connectivity (dashed: Eq. L1; circles: same component; squares: LTI reachable)",
            ("sans-serif", 14),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..dmax + 0.5, (1e-3f64..1.0).log_scale())
        .map_err(e)?;
        chart.configure_mesh().x_desc("L1 distance D").y_desc("share").draw().map_err(e)?;
        let mut rs: Vec<f32> = rows.iter().map(|r| r.0).collect();
        rs.sort_by(f32::total_cmp);
        rs.dedup();
        let palette = PALETTE;
        for (i, &r) in rs.iter().enumerate() {
            let c = palette[i % palette.len()];
            let pts: Vec<&(f32, f32, f64, f64)> = rows.iter().filter(|x| x.0 == r).collect();
            // 400 steps over [0, dmax], whatever dmax is (a step of 1/4 allocated
            // 4 dmax points, and overflowed for huge D).
            let model: Vec<(f64, f64)> = (0..=400u32)
                .map(|k| f64::from(k) * dmax / 400.0)
                .map(|d| {
                    let (a, b, c) = (f64::from(L1_A), f64::from(L1_B), f64::from(L1_C));
                    (d, (a * ((b * f64::from(r) + c) * d).exp()).clamp(1e-3, 1.0))
                })
                .collect();
            chart
                .draw_series(DashedLineSeries::new(model, 6, 4, c.stroke_width(1)))
                .map_err(e)?
                .label(format!("r = {r}"))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], c.stroke_width(2)));
            chart
                .draw_series(pts.iter().map(|p| Circle::new((p.1 as f64, p.3.max(1e-3)), 4, c.filled())))
                .map_err(e)?;
            chart
                .draw_series(pts.iter().map(|p| {
                    let (x, y) = (p.1 as f64, p.2.max(1e-3));
                    Rectangle::new([(x - 0.08, y * 0.93), (x + 0.08, y / 0.93)], c.stroke_width(1))
                }))
                .map_err(e)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(e)?;
        Ok(())
    })?;
    Ok(())
}
