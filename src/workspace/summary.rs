//! Figures describing a sampled workspace: points per region, ranges and volume estimates.

use std::collections::HashSet;

use serde::Serialize;

use super::regions::N_REGIONS;
use super::sample::{Rejections, Workspace};
use crate::math::PI;

/// Edge of the voxels the occupied-volume estimate counts (m).
pub const VOXEL_EDGE: f32 = 0.05;

/// What `reachrl workspace` prints and writes.
#[derive(Clone, Debug, Serialize)]
pub struct WorkspaceSummary {
    /// Robot name.
    pub robot: String,
    /// Samples drawn and why some were dropped.
    pub rejected: Rejections,
    /// Points in the main workspace.
    pub kept: usize,
    /// Points in regions 1–4 (each contains the previous).
    pub points_per_region: [usize; N_REGIONS],
    /// Main-workspace x range (m).
    pub x_range: [f32; 2],
    /// y range (m).
    pub y_range: [f32; 2],
    /// z range (m).
    pub z_range: [f32; 2],
    /// Occupied volume: voxels of [`VOXEL_EDGE`] holding at least one point (m³).
    pub volume_voxels_m3: f32,
    /// Volume of the half cylinder bounding the points: ½·π·r_max²·(z_max − z_min) (m³).
    pub volume_half_cylinder_m3: f32,
}

impl WorkspaceSummary {
    /// Summarises `ws` of robot `robot`.
    pub fn of(robot: &str, ws: &Workspace) -> Self {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let mut r_max: f32 = 0.0;
        let mut voxels = HashSet::new();
        for p in &ws.pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            r_max = r_max.max((p[0] * p[0] + p[1] * p[1]).sqrt());
            voxels.insert(p.map(|v| (v / VOXEL_EDGE).floor() as i32));
        }
        let mut per_region = [0usize; N_REGIONS];
        for &r in &ws.region {
            for (k, count) in per_region.iter_mut().enumerate() {
                if (r as usize) <= k + 1 {
                    *count += 1;
                }
            }
        }
        WorkspaceSummary {
            robot: robot.to_owned(),
            rejected: ws.rejected,
            kept: ws.len(),
            points_per_region: per_region,
            x_range: [lo[0], hi[0]],
            y_range: [lo[1], hi[1]],
            z_range: [lo[2], hi[2]],
            volume_voxels_m3: voxels.len() as f32 * VOXEL_EDGE.powi(3),
            volume_half_cylinder_m3: 0.5 * PI * r_max * r_max * (hi[2] - lo[2]).max(0.0),
        }
    }
}
