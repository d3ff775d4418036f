//! The sphere-model figure: the robot at one configuration in three orthographic views (front
//! x-z, side y-z, top x-y), the exact collision parts as grey silhouettes and each link's
//! spheres as coloured circles over them. Written as PNG, and as SVG on request.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::geometry::RobotGeometry;
use super::model::CollisionModel;
use crate::error::Result;
use crate::figure::palette::PALETTE;
use crate::io::atomic::draw_atomic;
use crate::kinematics::link_frames;
use crate::math::{Iso, Real, Vec3};
use crate::robot::Robot;

struct Scene {
    /// World-frame triangles of the exact parts.
    triangles: Vec<[Vec3; 3]>,
    /// World-frame spheres and their link's colour index.
    spheres: Vec<(Vec3, Real, usize)>,
}

fn scene(robot: &Robot, geometry: &RobotGeometry, model: &CollisionModel, q: &[Real]) -> Scene {
    let mut frames = vec![Iso::IDENTITY; robot.chain.links.len()];
    link_frames(&robot.chain, q, &mut frames);
    let mut triangles = Vec::new();
    for l in &geometry.links {
        let f = frames[l.link as usize];
        for p in &l.parts {
            let (v, idx) = &p.surface;
            let w = |i: u32| f.transform_point3a(Vec3::from(v[i as usize]));
            triangles.extend(idx.iter().map(|t| [w(t[0]), w(t[1]), w(t[2])]));
        }
    }
    let mut spheres = Vec::new();
    for (gi, g) in model.spheres.groups.iter().enumerate() {
        let f = frames[g.link as usize];
        for s in &model.spheres.spheres[g.first as usize..(g.first + g.count) as usize] {
            spheres.push((f.transform_point3a(Vec3::from_array(s.center)), s.radius, gi));
        }
    }
    Scene { triangles, spheres }
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, title: &str, s: &Scene) -> std::result::Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
    let pts = s.triangles.iter().flatten().copied().chain(s.spheres.iter().map(|x| x.0));
    let (lo, hi) = pts.fold((Vec3::splat(Real::MAX), Vec3::splat(Real::MIN)), |(a, b), p| (a.min(p), b.max(p)));
    let (lo, hi) = (lo - 0.1, hi + 0.1);
    let panels = root.split_evenly((1, 3));
    for (area, (name, ax, ay)) in panels.iter().zip([("front (x-z)", 0, 2), ("side (y-z)", 1, 2), ("top (x-y)", 0, 1)])
    {
        // Equal scales on both axes: pad the shorter range.
        let (w, h) = (hi[ax] - lo[ax], hi[ay] - lo[ay]);
        let half = 0.5 * w.max(h);
        let (cx, cy) = (0.5 * (lo[ax] + hi[ax]), 0.5 * (lo[ay] + hi[ay]));
        let mut chart = ChartBuilder::on(area)
            .caption(name, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d((cx - half)..(cx + half), (cy - half)..(cy + half))
            .map_err(err)?;
        chart.configure_mesh().light_line_style(WHITE).label_style(("sans-serif", 11)).draw().map_err(err)?;
        let grey = RGBColor(170, 170, 170).mix(0.35).filled();
        chart
            .draw_series(
                s.triangles.iter().map(|t| Polygon::new(t.iter().map(|p| (p[ax], p[ay])).collect::<Vec<_>>(), grey)),
            )
            .map_err(err)?;
        let px_per_m = {
            let (x0, _) = chart.backend_coord(&(cx - half, cy));
            let (x1, _) = chart.backend_coord(&(cx + half, cy));
            (x1 - x0) as Real / (2.0 * half)
        };
        chart
            .draw_series(s.spheres.iter().map(|&(c, r, g)| {
                let col = PALETTE[g % PALETTE.len()];
                Circle::new((c[ax], c[ay]), ((r * px_per_m).round() as i32).max(1), col.mix(0.9).stroke_width(2))
            }))
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// Draws `robot` at `q` with its sphere model to `png` and, when given, `svg` (one polygon per
/// mesh triangle: tens of megabytes for fine meshes).
pub fn plot_spheres(
    robot: &Robot,
    geometry: &RobotGeometry,
    model: &CollisionModel,
    q: &[Real],
    png: &Path,
    svg: Option<&Path>,
) -> Result<()> {
    crate::figure::font::register();
    let s = scene(robot, geometry, model, q);
    let title = format!(
        "{}: {} spheres on {} links (circles) over the collision geometry (grey)",
        robot.chain.name,
        model.spheres.spheres.len(),
        model.spheres.groups.len()
    );
    let size = (1500, 560);
    draw_atomic(png, |tmp| draw(BitMapBackend::new(tmp, size).into_drawing_area(), &title, &s))?;
    match svg {
        Some(svg) => draw_atomic(svg, |tmp| draw(SVGBackend::new(tmp, size).into_drawing_area(), &title, &s)),
        None => Ok(()),
    }
}
