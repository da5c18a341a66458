//! Plot helpers every figure shares: the palette, a series with its legend entry, the legend
//! box, and an SVG canvas written atomically.

use plotters::prelude::*;

/// Why a figure could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// plotters refused to draw (its message).
    #[error("{0}")]
    Draw(String),
    /// The SVG file could not be written.
    #[error(transparent)]
    Write(#[from] crate::io::output::WriteError),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// The series colours of every figure, in order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(30, 136, 229),
    RGBColor(216, 27, 96),
    RGBColor(0, 137, 123),
    RGBColor(255, 143, 0),
    RGBColor(94, 53, 177),
    RGBColor(109, 76, 65),
];

/// One series: a line through `line` with a dot of `radius` at each point, labelled in the
/// legend.
pub fn draw_series<'a, CT>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    line: &[(f64, f64)],
    label: &str,
    color: RGBColor,
    radius: i32,
) -> Result<(), PlotError>
where
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    chart
        .draw_series(LineSeries::new(line.to_vec(), color.stroke_width(2)))?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    chart.draw_series(line.iter().map(|&p| Circle::new(p, radius, color.filled())))?;
    Ok(())
}

/// The legend box every figure uses, at `position`.
pub fn draw_legend<'a, CT>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    CT: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    Ok(chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?)
}

/// Draw on a white SVG canvas of `size` pixels and write it to `path` atomically.
pub fn write_svg<F>(path: &std::path::Path, size: (u32, u32), draw: F) -> Result<(), PlotError>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, plotters::coord::Shift>) -> Result<(), PlotError>,
{
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(crate::io::output::write_atomic(path, svg.as_bytes())?)
}
