//! The curriculum-region figure (like thesis Fig. 6.1): for each region, the x-y and x-z
//! scatter of its points over the whole main workspace, equal scales on both axes, a legend
//! with the point counts (regions are nested, so region k's count includes regions 1…k).
//! Written as PNG and as a lighter SVG (fewer points drawn).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::regions::N_REGIONS;
use super::sample::Workspace;
use crate::error::Result;
use crate::figure::number::thousands;
use crate::io::atomic::draw_atomic;

/// Points drawn per panel and layer in the PNG and in the SVG (a deterministic stride
/// subsample keeps files small; every SVG point is one element).
const MAX_POINTS_PNG: usize = 3000;
const MAX_POINTS_SVG: usize = 800;

fn subsample(idx: &[usize], max: usize) -> Vec<usize> {
    let stride = idx.len().div_ceil(max).max(1);
    idx.iter().step_by(stride).copied().collect()
}

/// The ranges `a` and `b` widened about their centres to the longer one's span, so that a square
/// panel shows both axes at one scale.
fn equal_spans(a: std::ops::Range<f32>, b: std::ops::Range<f32>) -> (std::ops::Range<f32>, std::ops::Range<f32>) {
    let half = 0.5 * (a.end - a.start).max(b.end - b.start);
    let widen = |r: std::ops::Range<f32>| {
        let c = 0.5 * (r.start + r.end);
        (c - half)..(c + half)
    };
    (widen(a), widen(b))
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    robot: &str,
    ws: &Workspace,
    max_points: usize,
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(&format!("{robot}: curriculum regions (nested: region k holds regions 1…k)"), ("sans-serif", 22))
        .map_err(err)?;
    let r = ws.pos.iter().map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt()).fold(0.3f32, f32::max) + 0.05;
    let (z0, z1) = ws.pos.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| (a.min(p[2]), b.max(p[2])));
    // plotters never finishes laying out ticks on an empty or non-finite range.
    let (z0, z1) = if z0.is_finite() && z1.is_finite() && z0 <= z1 { (z0, z1) } else { (0.0, 1.0) };
    let r = if r.is_finite() { r } else { 1.0 };
    let all: Vec<usize> = subsample(&(0..ws.len()).collect::<Vec<_>>(), max_points);
    let panels = root.split_evenly((2, N_REGIONS));
    for region in 1..=N_REGIONS {
        let members: Vec<usize> = (0..ws.len()).filter(|&i| ws.region[i] as usize <= region).collect();
        let inside = subsample(&members, max_points);
        for (row, vertical) in [(0usize, false), (1, true)] {
            let area = &panels[row * N_REGIONS + region - 1];
            let (ylabel, yr) = if vertical { ("z (m)", (z0 - 0.05)..(z1 + 0.05)) } else { ("y (m)", -r..r) };
            let (xr, yr) = equal_spans(-0.1f32..r, yr);
            let caption = format!("region {region} ({})", if vertical { "x-z" } else { "x-y" });
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(xr, yr)
                .map_err(err)?;
            chart
                .configure_mesh()
                .light_line_style(WHITE)
                .x_desc("x (m)")
                .y_desc(ylabel)
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(err)?;
            let k = if vertical { 2 } else { 1 };
            let grey = RGBColor(200, 200, 200).filled();
            chart
                .draw_series(all.iter().map(|&i| Circle::new((ws.pos[i][0], ws.pos[i][k]), 1, grey)))
                .map_err(err)?
                .label(format!("main workspace: {} points", thousands(ws.len() as u64)))
                .legend(move |(x, y)| Circle::new((x, y), 4, grey));
            let blue = RGBColor(31, 119, 180).filled();
            let regions = if region == 1 { "region 1".to_owned() } else { format!("regions 1–{region}") };
            chart
                .draw_series(inside.iter().map(|&i| Circle::new((ws.pos[i][0], ws.pos[i][k]), 1, blue)))
                .map_err(err)?
                .label(format!("{regions}: {} points", thousands(members.len() as u64)))
                .legend(move |(x, y)| Circle::new((x, y), 4, blue));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// Draws the region figure of `ws` to `png` and `svg`.
pub fn plot_regions(robot: &str, ws: &Workspace, png: &Path, svg: &Path) -> Result<()> {
    crate::figure::font::register();
    let size = (1600, 820);
    draw_atomic(png, |tmp| draw(BitMapBackend::new(tmp, size).into_drawing_area(), robot, ws, MAX_POINTS_PNG))?;
    draw_atomic(svg, |tmp| draw(SVGBackend::new(tmp, size).into_drawing_area(), robot, ws, MAX_POINTS_SVG))
}
