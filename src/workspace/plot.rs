//! The curriculum-region figure (like thesis Fig. 6.1): for each region, the x-y and x-z
//! scatter of its points over the whole main workspace. Written as PNG and SVG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::regions::N_REGIONS;
use super::sample::Workspace;
use crate::error::Result;
use crate::io::atomic::draw_atomic;

/// Points drawn per panel and layer (a deterministic stride subsample keeps files small).
const MAX_POINTS: usize = 3000;

fn subsample(idx: &[usize]) -> Vec<usize> {
    let stride = idx.len().div_ceil(MAX_POINTS).max(1);
    idx.iter().step_by(stride).copied().collect()
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    robot: &str,
    ws: &Workspace,
) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(&format!("{robot}: curriculum regions (grey: main workspace, {} points)", ws.len()), ("sans-serif", 22))
        .map_err(err)?;
    let r = ws.pos.iter().map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt()).fold(0.3f32, f32::max) + 0.05;
    let (z0, z1) = ws.pos.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| (a.min(p[2]), b.max(p[2])));
    // plotters never finishes laying out ticks on an empty or non-finite range.
    let (z0, z1) = if z0.is_finite() && z1.is_finite() && z0 <= z1 { (z0, z1) } else { (0.0, 1.0) };
    let r = if r.is_finite() { r } else { 1.0 };
    let all: Vec<usize> = subsample(&(0..ws.len()).collect::<Vec<_>>());
    let panels = root.split_evenly((2, N_REGIONS));
    for region in 1..=N_REGIONS {
        let inside: Vec<usize> =
            subsample(&(0..ws.len()).filter(|&i| ws.region[i] as usize <= region).collect::<Vec<_>>());
        for (row, vertical) in [(0usize, false), (1, true)] {
            let area = &panels[row * N_REGIONS + region - 1];
            let (ylabel, yr) = if vertical { ("z (m)", (z0 - 0.05)..(z1 + 0.05)) } else { ("y (m)", -r..r) };
            let mut chart = ChartBuilder::on(area)
                .caption(format!("region {region} ({})", if vertical { "x-z" } else { "x-y" }), ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(-0.1f32..r, yr)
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
            chart.draw_series(all.iter().map(|&i| Circle::new((ws.pos[i][0], ws.pos[i][k]), 1, grey))).map_err(err)?;
            let blue = RGBColor(31, 119, 180).filled();
            chart
                .draw_series(inside.iter().map(|&i| Circle::new((ws.pos[i][0], ws.pos[i][k]), 1, blue)))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// Draws the region figure of `ws` to `png` and `svg`.
pub fn plot_regions(robot: &str, ws: &Workspace, png: &Path, svg: &Path) -> Result<()> {
    crate::report::font::register();
    let size = (1600, 820);
    draw_atomic(png, |tmp| draw(BitMapBackend::new(tmp, size).into_drawing_area(), robot, ws))?;
    draw_atomic(svg, |tmp| draw(SVGBackend::new(tmp, size).into_drawing_area(), robot, ws))
}
