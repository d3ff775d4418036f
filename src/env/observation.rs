//! The observation vector `s = [q, qd, dx, S, qd_pinv, dq, x_ee, x_target]` and its layout.
//!
//! Order and length, for a chain of n joints:
//! | slice | length | content |
//! |---|---|---|
//! | q | n | joint positions (continuous joints wrapped to [−π, π)) |
//! | qd | n | actual joint velocities of the last step |
//! | dx | 3 | position error `x_target − x_ee` (m, base frame) |
//! | S | 1 | 1 if ‖dx‖ < success radius, else 0 |
//! | qd_pinv | n | DLS velocity (hybrid and pinv control only) |
//! | dq | 4 | `q_cur ⊗ q_target⁻¹` as (w, x, y, z), w ≥ 0 (pose task only) |
//! | x_ee | 3 | end-effector position (m, base frame; `observe_positions` only) |
//! | x_target | 3 | target position (m, base frame; `observe_positions` only) |
//! | d_near | k | the k smallest self-collision distances, `min(d, R)/R` (`proximity.observe`) |
//! | grad_d | n | the smallest distance's gradient (m/rad; `proximity.gradient`) |

use super::measure::Measure;
use super::params::{Control, EnvParams, Task};
use super::proximity::{Proximity, MAX_NEAREST};
use crate::math::{Lane, Quaternion, Real, Vector3, MAX_DOF};

/// Longest observation: four joint blocks, dx, S, dq, the two positions and the distances.
pub const MAX_OBS_DIM: usize = 4 * MAX_DOF + 14 + MAX_NEAREST;

/// One part of the observation: `obs[start..start + len]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObsSlice {
    /// `q`, `qd`, `dx`, `S`, `qd_pinv`, `dq`, `x_ee`, `x_target`, `d_near` or `grad_d`.
    pub name: &'static str,
    /// First index.
    pub start: usize,
    /// Entries.
    pub len: usize,
    /// What the entries are, with units.
    pub meaning: &'static str,
}

/// Where each part of the observation sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObsLayout {
    /// Joints n.
    pub dof: usize,
    /// Whether `qd_pinv` is included.
    pub with_pinv: bool,
    /// Whether `dq` is included.
    pub with_orientation: bool,
    /// Whether `x_ee` and `x_target` are included.
    pub with_positions: bool,
    /// Entries of `d_near`.
    pub nearest: usize,
    /// Whether `grad_d` is included.
    pub with_distance_gradient: bool,
}

impl ObsLayout {
    /// The layout for a chain of `dof` joints under `params`.
    pub fn new(dof: usize, params: &EnvParams) -> Self {
        ObsLayout {
            dof,
            with_pinv: params.control != Control::Pure,
            with_orientation: params.task == Task::Pose,
            with_positions: params.observe_positions,
            nearest: params.proximity.observe as usize,
            with_distance_gradient: params.proximity.gradient,
        }
    }

    /// Observation length.
    pub fn dim(&self) -> usize {
        2 * self.dof
            + 4
            + if self.with_pinv { self.dof } else { 0 }
            + if self.with_orientation { 4 } else { 0 }
            + if self.with_positions { 6 } else { 0 }
            + self.nearest
            + if self.with_distance_gradient { self.dof } else { 0 }
    }

    /// The parts of the observation in order: name, first index, length, meaning with units
    /// (the table in this module's doc, for these joints).
    pub fn slices(&self) -> Vec<ObsSlice> {
        let n = self.dof;
        let mut parts = vec![
            ("q", n, "joint positions in rad (m for prismatic joints), continuous joints wrapped to [-pi, pi)"),
            ("qd", n, "actual joint velocities of the last step (rad/s)"),
            ("dx", 3, "target position minus end-effector position (m, base frame)"),
            ("S", 1, "1 if |dx| is below the success radius, else 0"),
        ];
        if self.with_pinv {
            parts.push((
                "qd_pinv",
                n,
                "the base controller's joint velocities toward the target (rad/s): DLS, or DLS with joint-limit handling (see base_controller)",
            ));
        }
        if self.with_orientation {
            parts.push((
                "dq",
                4,
                "orientation difference q_ee * q_target^-1 as a unit quaternion (w, x, y, z), w >= 0",
            ));
        }
        if self.with_positions {
            parts.push(("x_ee", 3, "end-effector position (m, base frame)"));
            parts.push(("x_target", 3, "target position (m, base frame)"));
        }
        if self.nearest > 0 {
            parts.push((
                "d_near",
                self.nearest,
                "the smallest signed distances of the sphere model's tested link pairs, ascending, each min(d, R)/R with R = env.proximity.range: 1 at R or farther, 0 or below in contact",
            ));
        }
        if self.with_distance_gradient {
            parts.push((
                "grad_d",
                n,
                "the joint-space gradient of the smallest of those distances (m/rad) while it is below R, else 0",
            ));
        }
        let mut start = 0;
        parts
            .into_iter()
            .map(|(name, len, meaning)| {
                let s = ObsSlice { name, start, len, meaning };
                start += len;
                s
            })
            .collect()
    }

    /// ‖dx‖ read back from one environment's observation `row` (len = `dim()`).
    #[inline]
    pub fn distance(&self, row: &[Real]) -> Real {
        let dx = &row[2 * self.dof..2 * self.dof + 3];
        (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt()
    }

    /// Writes the observation into `out` (len = `dim()`): one environment's row for `f32`
    /// lanes, the observation's columns for wider ones. `near` is read only where the layout
    /// holds distances.
    #[inline(always)]
    pub fn write<L: Lane>(
        &self,
        q: &[L],
        qd: &[L],
        m: &Measure<L>,
        near: &Proximity<L>,
        success_radius: Real,
        out: &mut [L],
    ) {
        let n = self.dof;
        out[..n].copy_from_slice(&q[..n]);
        out[n..2 * n].copy_from_slice(&qd[..n]);
        out[2 * n] = m.dx.x();
        out[2 * n + 1] = m.dx.y();
        out[2 * n + 2] = m.dx.z();
        let success = m.dx.length().lt(L::splat(success_radius));
        out[2 * n + 3] = L::select(success, L::splat(1.0), L::splat(0.0));
        let mut o = 2 * n + 4;
        if self.with_pinv {
            out[o..o + n].copy_from_slice(&m.qd_pinv[..n]);
            o += n;
        }
        if self.with_orientation {
            out[o] = m.dq.w();
            out[o + 1] = m.dq.x();
            out[o + 2] = m.dq.y();
            out[o + 3] = m.dq.z();
            o += 4;
        }
        if self.with_positions {
            // The target as the end-effector plus the error, as the GPU kernel writes it.
            let target = m.ee_pos + m.dx;
            for (k, x) in
                [m.ee_pos.x(), m.ee_pos.y(), m.ee_pos.z(), target.x(), target.y(), target.z()].into_iter().enumerate()
            {
                out[o + k] = x;
            }
            o += 6;
        }
        out[o..o + self.nearest].copy_from_slice(&near.nearest[..self.nearest]);
        o += self.nearest;
        if self.with_distance_gradient {
            out[o..o + n].copy_from_slice(&near.gradient[..n]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slices_tile_the_observation() {
        let p = EnvParams::new(Task::Pose, Control::Hybrid);
        let l = ObsLayout::new(7, &p);
        let s = l.slices();
        let names: Vec<&str> = s.iter().map(|s| s.name).collect();
        assert_eq!(names, ["q", "qd", "dx", "S", "qd_pinv", "dq"]);
        assert_eq!((s[4].start, s[4].len, s[5].start), (18, 7, 25));
        assert_eq!(s.iter().map(|s| s.len).sum::<usize>(), l.dim());
        assert!(s.iter().all(|s| !s.meaning.contains(';')), "the export joins the parts with '; '");
        let reach_pure = ObsLayout::new(6, &EnvParams::new(Task::Reach, Control::Pure)).slices();
        assert_eq!(reach_pure.last().map(|s| (s.name, s.start + s.len)), Some(("S", 16)));
        let with_positions = EnvParams { observe_positions: true, ..EnvParams::new(Task::Pose, Control::Hybrid) };
        let l = ObsLayout::new(7, &with_positions);
        let s = l.slices();
        assert_eq!(
            s[6..].iter().map(|s| (s.name, s.start, s.len)).collect::<Vec<_>>(),
            [("x_ee", 29, 3), ("x_target", 32, 3)]
        );
        assert_eq!(l.dim(), 35);
        assert!(l.dim() <= MAX_OBS_DIM);
        let proximity = crate::env::ProximityParams { observe: 3, gradient: true, ..crate::env::ProximityParams::OFF };
        let l = ObsLayout::new(7, &EnvParams { proximity, ..with_positions });
        assert_eq!(
            l.slices()[8..].iter().map(|s| (s.name, s.start, s.len)).collect::<Vec<_>>(),
            [("d_near", 35, 3), ("grad_d", 38, 7)]
        );
        assert_eq!(l.dim(), 45);
        let widest = crate::env::ProximityParams { observe: MAX_NEAREST as u32, gradient: true, ..proximity };
        let l = ObsLayout::new(MAX_DOF, &EnvParams { proximity: widest, ..with_positions });
        assert_eq!(l.dim(), MAX_OBS_DIM);
    }
}
