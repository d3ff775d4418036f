//! The geometric Jacobian of the end-effector, world-aligned: column i is
//! `[a_i × (p_ee − p_i); a_i]` for a revolute joint and `[a_i; 0]` for a prismatic one.

use super::fk::JointFrames;
use crate::math::{Lane, Real, Vector3, MAX_DOF};
use crate::robot::{Chain, JointKind};

/// A 6×dof Jacobian stored by columns: linear part (rows 0–2) and angular part (rows 3–5), one
/// value per lane of `L`.
#[derive(Clone, Copy, Debug)]
pub struct Jacobian<L: Lane = Real> {
    /// Linear-velocity rows of each column.
    pub lin: [L::Vec3; MAX_DOF],
    /// Angular-velocity rows of each column.
    pub ang: [L::Vec3; MAX_DOF],
    /// Number of columns in use.
    pub dof: usize,
}

/// The Jacobian at the configuration `frames` describes, for an end-effector at `p_ee`.
#[inline(always)]
pub fn jacobian<L: Lane>(chain: &Chain, frames: &JointFrames<L>, p_ee: L::Vec3) -> Jacobian<L> {
    let mut j = Jacobian { lin: [L::Vec3::zero(); MAX_DOF], ang: [L::Vec3::zero(); MAX_DOF], dof: chain.dof() };
    for (i, joint) in chain.joints.iter().enumerate() {
        let a = frames.axis[i];
        if joint.kind == JointKind::Prismatic {
            j.lin[i] = a;
        } else {
            j.lin[i] = a.cross(p_ee - frames.pos[i]);
            j.ang[i] = a;
        }
    }
    j
}

impl Jacobian {
    /// Row `r` (0–5), column `c` as a plain number (for printing and tests).
    pub fn get(&self, r: usize, c: usize) -> f32 {
        if r < 3 {
            self.lin[c][r]
        } else {
            self.ang[c][r - 3]
        }
    }
}
