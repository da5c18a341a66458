//! Fig. amplitudes (section II's example): a `2^10` database with `m = 5` marked entries,
//! the amplitude of a marked and of an unmarked entry and the probability of measuring a
//! marked one after `k = 0 ... 2 i_max` Grover iterates, from the kernel's state vector.

use super::ReportError;
use crate::io::plot::{draw_legend, draw_series, write_svg, PALETTE};
use plotters::prelude::*;
use qrrt_kernel::quantum::{words_for, Amp, MarkedSet, StateVector};
use qrrt_kernel::{theory, Rng};

/// One iterate count: `(k, marked amplitude, unmarked amplitude, P(marked))`.
pub type Row = (u32, f64, f64, f64);

/// The curve for `2^qubits` entries with `marked` random marked entries, `k` from 0 to
/// `2 i_max`.
pub fn curve(qubits: u32, marked: usize, seed: u64) -> Result<(u32, Vec<Row>), ReportError> {
    let n = 1usize << qubits;
    let mut rng = Rng::seed_from_u64(seed);
    let mut words = vec![0u32; words_for(n)];
    let mut set = MarkedSet::new(&mut words, n)?;
    while set.count() < marked {
        set.insert(rng.below(n as u64)? as usize)?;
    }
    let i_max = theory::i_max(n as f32, marked as f32)?;
    let first_marked = (0..n).find(|&i| set.contains(i)).ok_or(ReportError::Missing("a marked entry"))?;
    let first_unmarked =
        (0..n).find(|&i| !set.contains(i)).ok_or(ReportError::Missing("an unmarked entry"))?;
    let mut buf = vec![Amp::new(0.0, 0.0); n];
    let mut state = StateVector::new(&mut buf, qubits)?;
    state.uniform();
    let mut rows = Vec::new();
    for k in 0..=2 * i_max {
        if k > 0 {
            state.grover(&set, 1)?;
        }
        let a = state.amplitudes();
        let amp = |i: usize| a.get(i).map_or(f64::NAN, |x| f64::from(x.re));
        let p = f64::from(state.probability(&set)?);
        rows.push((k, amp(first_marked), amp(first_unmarked), p));
    }
    Ok((i_max, rows))
}

/// The figure group.
pub fn run(cfg: &super::ReportConfig, out: &std::path::Path) -> Result<super::Entry, ReportError> {
    let (i_max, rows) = curve(10, 5, cfg.seed)?;
    let at = |k: u32| rows.iter().find(|r| r.0 == k).map_or(f64::NAN, |r| r.3);
    let p11 = at(11);
    write_svg(&out.join("amplitudes.svg"), (760, 460), |root| {
        let e = |e: DrawingAreaErrorKind<std::io::Error>| crate::io::plot::PlotError::from(e);
        let kmax = f64::from(2 * i_max);
        let mut chart = ChartBuilder::on(root)
            .caption(
                "2^10 entries, m = 5: amplitudes and P(marked) against Grover iterates",
                ("sans-serif", 16),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..kmax, -0.5..1.05)
            .map_err(e)?;
        chart.configure_mesh().x_desc("iterates k").y_desc("amplitude / probability").draw().map_err(e)?;
        let series = |f: fn(&Row) -> f64| rows.iter().map(|r| (f64::from(r.0), f(r))).collect::<Vec<_>>();
        draw_series(&mut chart, &series(|r| r.3), "P(measure a marked entry)", PALETTE[0], 3)?;
        draw_series(&mut chart, &series(|r| r.1), "amplitude of a marked entry", PALETTE[1], 3)?;
        draw_series(&mut chart, &series(|r| r.2), "amplitude of an unmarked entry", PALETTE[2], 3)?;
        let x = f64::from(i_max);
        chart
            .draw_series(DashedLineSeries::new(vec![(x, -0.5), (x, 1.05)], 5, 4, BLACK.stroke_width(1)))
            .map_err(e)?
            .label(format!("i_max = {i_max}"))
            .legend(|(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], BLACK));
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    })?;
    let mut csv = String::from("k,marked_amplitude,unmarked_amplitude,p_marked\n");
    for r in &rows {
        csv += &format!("{},{:.6},{:.6},{:.6}\n", r.0, r.1, r.2, r.3);
    }
    crate::io::output::write_atomic(&out.join("amplitudes.csv"), csv.as_bytes())?;
    let exact = theory::success_probability(1024.0, 5.0, 11)?;
    Ok(super::Entry {
        figure: "fig:amplitudes".into(),
        title: "Amplitudes under repeated Grover iterates (section II example)".into(),
        files: vec!["amplitudes.svg".into()],
        settings: format!(
            "n = 10 (1,024 entries), m = 5 random marked entries (seed {}), k = 0 to 2 i_max = {}; the kernel's f32 state \
             vector, one iterate at a time. Values in `amplitudes.csv`.",
            cfg.seed,
            2 * i_max
        ),
        paper: "i_max = floor(11.24) = 11; after 11 iterates P(marked) = 99.86 % and P(unmarked) = 0.14 %.".into(),
        ours: format!(
            "i_max = {i_max}; P(marked) after 11 iterates = {:.4} % (closed form sin²(23 θ) = {:.4} %); it falls to {:.4} % \
             at k = {}.",
            100.0 * p11,
            100.0 * f64::from(exact),
            100.0 * at(2 * i_max),
            2 * i_max
        ),
        difference: {
            let agree = i_max == 11 && (p11 - 0.9986).abs() <= 0.00005;
            if agree {
                format!(
                    "None: the simulation ({:.4} %), the closed form ({:.4} %) and the paper (99.86 %) agree to the printed \
                     digits, and i_max = {i_max} is the paper's.",
                    100.0 * p11,
                    100.0 * f64::from(exact)
                )
            } else {
                format!(
                    "The simulation gives {:.4} % and i_max = {i_max}, the closed form {:.4} %: not the paper's 99.86 % and 11.",
                    100.0 * p11,
                    100.0 * f64::from(exact)
                )
            }
        },
        checks: vec![
            super::Check::new("i_max", 11.0, f64::from(i_max), 0.0, "an integer"),
            super::Check::new(
                "P(marked) after 11 iterates",
                0.9986,
                p11,
                0.00005,
                "the paper prints 4 digits",
            ),
        ],
    })
}
