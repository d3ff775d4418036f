//! Line plots of training curves (PNG and SVG from one drawing routine): the points of short
//! curves marked, so a run of one iteration still shows, a legend whenever a curve is drawn, in
//! the corner the curves leave most free, dashed reference lines (the thesis's figures) and text
//! sized to stay legible when the figure is shown at half size.

use std::path::Path;

use plotters::coord::Shift;
pub use plotters::prelude::SeriesLabelPosition;
use plotters::prelude::*;

use super::palette::PALETTE;
use crate::error::Result;
use crate::io::atomic::draw_atomic;

/// A dashed horizontal line to compare the curves with.
pub struct Reference {
    /// Legend text.
    pub label: String,
    /// The value.
    pub y: f64,
    /// The series whose colour it takes (the curve it belongs to).
    pub series: usize,
}

/// One panel: a title, a y-axis label, named series of (x, y) points and reference lines.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// y-axis label.
    pub ylabel: String,
    /// (name, points) per curve.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    /// Dashed lines drawn across the panel.
    pub references: Vec<Reference>,
    /// Fixed ends of the y axis where the quantity has natural bounds (a share: 0 and 1; a
    /// distance: 0 and none); None: from the data.
    pub y_bounds: (Option<f64>, Option<f64>),
    /// The preferred corner of the legend (lower right for a rising quantity, upper right for a
    /// falling one): it goes to the corner whose box covers the fewest curve points, this one
    /// on a tie.
    pub legend: SeriesLabelPosition,
}

impl Panel {
    /// A panel of `series` with its y range from the data, no reference lines and the legend at
    /// the lower right.
    pub fn new(title: impl Into<String>, ylabel: impl Into<String>, series: Vec<(String, Vec<(f64, f64)>)>) -> Self {
        Panel {
            title: title.into(),
            ylabel: ylabel.into(),
            series,
            references: Vec::new(),
            y_bounds: (None, None),
            legend: SeriesLabelPosition::LowerRight,
        }
    }
}

/// Curves of at most this many points have each point marked (more would hide the line).
const MAX_MARKED: usize = 50;

/// Text sizes (px at the figure's full size).
const TITLE: u32 = 26;
const CAPTION: u32 = 22;
const LABELS: u32 = 17;
const LEGEND: u32 = 17;

/// The axis ranges of `p`: x from 0 (or the first point) to the last point, y over the points
/// and reference lines with a margin, clamped to the panel's bounds; never empty.
fn ranges(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let pts = p.series.iter().flat_map(|(_, v)| v.iter()).filter(|(x, y)| x.is_finite() && y.is_finite());
    let (x0, x1, y0, y1) = pts
        .fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |a, &(x, y)| {
            (a.0.min(x), a.1.max(x), a.2.min(y), a.3.max(y))
        });
    let (y0, y1) = p.references.iter().filter(|r| r.y.is_finite()).fold((y0, y1), |a, r| (a.0.min(r.y), a.1.max(r.y)));
    let x = match (x0.is_finite(), x1 > x0) {
        (true, true) => (x0.min(0.0), x1 + 0.03 * (x1 - x0.min(0.0))),
        (true, false) => (0.0, if x1 > 0.0 { 1.25 * x1 } else { 1.0 }),
        _ => (0.0, 1.0),
    };
    let (y0, y1) = if y0.is_finite() { (y0, y1) } else { (0.0, 1.0) };
    let pad = if y1 > y0 { 0.06 * (y1 - y0) } else { 0.5_f64.max(0.1 * y0.abs()) };
    let lo = p.y_bounds.0.map_or(y0 - pad, |b| b.max(y0 - pad));
    let hi = p.y_bounds.1.map_or(y1 + pad, |b| b.min(y1 + pad).max(lo + 1e-9));
    let (lo, hi) = match (p.y_bounds.0, p.y_bounds.1) {
        // A share keeps its whole [0, 1] axis.
        (Some(a), Some(b)) => (a, b.max(hi)),
        _ => (lo, hi),
    };
    (x, (lo, hi))
}

/// The corner for the legend of `labels` entries: of the four, the one whose box (about the
/// legend's share of the plot) covers the fewest points of the curves and reference lines, each
/// segment sampled along its length; on a tie the panel's preferred corner, then upper right,
/// lower right, upper left, lower left.
fn legend_corner(p: &Panel, ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)), labels: usize) -> SeriesLabelPosition {
    use SeriesLabelPosition::*;
    let (w, h) = (0.45, (0.07 * labels as f64 + 0.05).min(0.9));
    let unit = |(x, y): (f64, f64)| ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let mut sample = |a: (f64, f64), b: (f64, f64)| {
        for k in 0..=16 {
            let t = k as f64 / 16.0;
            pts.push(unit((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))));
        }
    };
    for (_, v) in &p.series {
        let finite: Vec<_> = v.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        match finite.as_slice() {
            [one] => sample(*one, *one),
            many => many.windows(2).for_each(|s| sample(s[0], s[1])),
        }
    }
    for r in p.references.iter().filter(|r| r.y.is_finite()) {
        sample((x0, r.y), (x1, r.y));
    }
    let covered = |corner: &SeriesLabelPosition| {
        let (left, upper) = match corner {
            UpperLeft => (true, true),
            LowerLeft => (true, false),
            LowerRight => (false, false),
            _ => (false, true),
        };
        pts.iter()
            .filter(|(x, y)| {
                (if left { *x <= w } else { *x >= 1.0 - w }) && (if upper { *y >= 1.0 - h } else { *y <= h })
            })
            .count()
    };
    let mut corners = vec![p.legend.clone()];
    corners.extend([UpperRight, LowerRight, UpperLeft, LowerLeft]);
    corners.into_iter().min_by_key(covered).expect("four corners")
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", TITLE)).map_err(err)?;
    let areas = root.split_evenly(grid(panels.len()));
    for (area, p) in areas.iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = ranges(p);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", CAPTION))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_labels(5)
            .y_labels(6)
            .x_desc(xlabel)
            .y_desc(&p.ylabel)
            .label_style(("sans-serif", LABELS))
            .axis_desc_style(("sans-serif", LABELS))
            .draw()
            .map_err(err)?;
        let mut drawn = false;
        let labels = p.series.iter().filter(|(_, v)| v.iter().any(|(x, y)| x.is_finite() && y.is_finite())).count()
            + p.references.iter().filter(|r| r.y.is_finite()).count();
        let corner = legend_corner(p, ((x0, x1), (y0, y1)), labels);
        for (i, (name, pts)) in p.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let finite: Vec<(f64, f64)> = pts.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
            if finite.is_empty() {
                continue;
            }
            drawn = true;
            let marker = if finite.len() <= MAX_MARKED { 5 } else { 0 };
            chart
                .draw_series(LineSeries::new(finite, color.stroke_width(2)).point_size(marker))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3)));
        }
        for r in p.references.iter().filter(|r| r.y.is_finite()) {
            let color = PALETTE[r.series % PALETTE.len()];
            chart
                .draw_series(DashedLineSeries::new([(x0, r.y), (x1, r.y)], 8, 6, color.stroke_width(2)))
                .map_err(err)?
                .label(&r.label)
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], color.stroke_width(2))
                        + PathElement::new(vec![(14, 0), (22, 0)], color.stroke_width(2))
                });
            drawn = true;
        }
        if drawn {
            chart
                .configure_series_labels()
                .label_font(("sans-serif", LEGEND))
                .position(corner)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// (rows, columns) for `n` panels: side by side up to three, else two per row, so that a
/// figure stays near the shape of a page and its text legible when shown at half size.
fn grid(n: usize) -> (usize, usize) {
    match n {
        0..=3 => (1, n.max(1)),
        _ => (n.div_ceil(2), 2),
    }
}

/// Draws `panels` (side by side, or two per row from four on) to `png` and `svg`.
pub fn plot_panels(title: &str, xlabel: &str, panels: &[Panel], png: &Path, svg: &Path) -> Result<()> {
    super::font::register();
    let (rows, cols) = grid(panels.len());
    let size = (640 * cols as u32, 500 * rows as u32 + 40);
    draw_atomic(png, |tmp| draw(BitMapBackend::new(tmp, size).into_drawing_area(), title, xlabel, panels))?;
    draw_atomic(svg, |tmp| draw(SVGBackend::new(tmp, size).into_drawing_area(), title, xlabel, panels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_goes_to_the_corner_the_curves_leave_free() {
        let diagonal = |pref| {
            let mut p = Panel::new("t", "y", vec![("rising".into(), (0..=10).map(|i| (i as f64, i as f64)).collect())]);
            p.legend = pref;
            legend_corner(&p, ranges(&p), 1)
        };
        // A rising diagonal leaves the upper left and lower right free: the preference decides.
        assert_eq!(diagonal(SeriesLabelPosition::UpperLeft), SeriesLabelPosition::UpperLeft);
        assert_eq!(diagonal(SeriesLabelPosition::LowerRight), SeriesLabelPosition::LowerRight);
        // The preferred corner is taken: the first free one of upper right, lower right, upper
        // left, lower left.
        assert_eq!(diagonal(SeriesLabelPosition::UpperRight), SeriesLabelPosition::LowerRight);
        // A share that stays near 0 with a reference line near 1 leaves only the middle free
        // on the left; the legend must not go to the lower right it prefers.
        let mut share = Panel::new(
            "t",
            "share",
            vec![("low".into(), (0..=10).map(|i| (i as f64, 0.02 * i as f64 % 0.1)).collect())],
        );
        share.y_bounds = (Some(0.0), Some(1.0));
        let (corner, r) = (legend_corner(&share, ranges(&share), 1), ranges(&share));
        assert!(matches!(corner, SeriesLabelPosition::UpperRight | SeriesLabelPosition::UpperLeft), "{r:?}");
    }

    #[test]
    fn one_point_and_shares_get_usable_ranges() {
        let mut p = Panel::new("t", "share", vec![("a".into(), vec![(0.1, 0.4)])]);
        p.y_bounds = (Some(0.0), Some(1.0));
        let ((x0, x1), (y0, y1)) = ranges(&p);
        assert!(x0 <= 0.0 && x1 > 0.1, "a single point sits inside the x range: {x0}..{x1}");
        assert_eq!((y0, y1), (0.0, 1.0), "a share shows its whole range");
        let mut d = Panel::new("t", "cm", vec![("a".into(), vec![(0.0, 30.0), (1.0, 12.0)])]);
        d.y_bounds = (Some(0.0), None);
        d.references.push(Reference { label: "thesis".into(), y: 1.4, series: 0 });
        let (_, (y0, y1)) = ranges(&d);
        assert!((0.0..1.4).contains(&y0) && y1 > 30.0, "the reference is in view, no negative distance: {y0}..{y1}");
    }
}
