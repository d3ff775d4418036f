//! Line plots of training curves (PNG and SVG from one drawing routine).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::palette::PALETTE;
use crate::error::Result;
use crate::io::atomic::draw_atomic;

/// One panel: a title, a y-axis label and named series of (x, y) points.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// y-axis label.
    pub ylabel: String,
    /// (name, points) per curve.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
    let areas = root.split_evenly((1, panels.len().max(1)));
    for (area, p) in areas.iter().zip(panels) {
        let pts = p.series.iter().flat_map(|(_, v)| v.iter()).filter(|(x, y)| x.is_finite() && y.is_finite());
        let (x0, x1, y0, y1) = pts
            .fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |a, &(x, y)| {
                (a.0.min(x), a.1.max(x), a.2.min(y), a.3.max(y))
            });
        let (x0, x1) = if x0.is_finite() && x1 > x0 { (x0, x1) } else { (0.0, 1.0) };
        let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 0.5 };
        let (y0, y1) = if y0.is_finite() { (y0 - pad, y1 + pad) } else { (0.0, 1.0) };
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_labels(6)
            .x_desc(xlabel)
            .y_desc(&p.ylabel)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        for (i, (name, pts)) in p.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        if p.series.len() > 1 {
            chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// Draws `panels` side by side to `png` and `svg`.
pub fn plot_panels(title: &str, xlabel: &str, panels: &[Panel], png: &Path, svg: &Path) -> Result<()> {
    crate::report::font::register();
    let size = (560 * panels.len().max(1) as u32, 420);
    draw_atomic(png, |tmp| draw(BitMapBackend::new(tmp, size).into_drawing_area(), title, xlabel, panels))?;
    draw_atomic(svg, |tmp| draw(SVGBackend::new(tmp, size).into_drawing_area(), title, xlabel, panels))
}
