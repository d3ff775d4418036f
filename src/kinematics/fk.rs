//! Forward kinematics: joint frames (position and world axis of every movable joint) and the
//! end-effector pose, all in the base-link frame.

use crate::math::{Iso, Real, Vec3, MAX_DOF};
use crate::robot::{Chain, JointKind};

/// Position and world-aligned axis of each movable joint, as the Jacobian needs them.
#[derive(Clone, Copy, Debug)]
pub struct JointFrames {
    /// Origin of joint i's frame.
    pub pos: [Vec3; MAX_DOF],
    /// Joint i's axis (z of its frame), unit length.
    pub axis: [Vec3; MAX_DOF],
}

impl Default for JointFrames {
    fn default() -> Self {
        JointFrames { pos: [Vec3::ZERO; MAX_DOF], axis: [Vec3::ZERO; MAX_DOF] }
    }
}

/// Applies joint motion `v` about/along the local z axis to frame `t`, in place.
#[inline]
fn move_along_z(t: &mut Iso, kind: JointKind, v: Real) {
    match kind {
        JointKind::Prismatic => t.translation += t.matrix3.z_axis * v,
        _ => {
            let (s, c) = v.sin_cos();
            let x = t.matrix3.x_axis;
            let y = t.matrix3.y_axis;
            t.matrix3.x_axis = x * c + y * s;
            t.matrix3.y_axis = y * c - x * s;
        }
    }
}

/// Forward kinematics at joint values `q` (len = dof): fills `frames` and returns the
/// end-effector pose in the base frame.
#[inline]
pub fn forward(chain: &Chain, q: &[Real], frames: &mut JointFrames) -> Iso {
    let mut t = Iso::IDENTITY;
    for (i, (origin, joint)) in chain.origins.iter().zip(&chain.joints).enumerate() {
        t *= *origin;
        frames.pos[i] = t.translation;
        frames.axis[i] = t.matrix3.z_axis;
        move_along_z(&mut t, joint.kind, q[i]);
    }
    t * chain.ee_offset
}

/// Frames of every link of the chain (and links rigidly attached to it) at `q`, in
/// `chain.links` order, written into `out[..chain.links.len()]` without allocating.
#[inline]
pub fn link_frames(chain: &Chain, q: &[Real], out: &mut [Iso]) {
    let mut moving = [Iso::IDENTITY; MAX_DOF];
    let mut t = Iso::IDENTITY;
    for (i, (origin, joint)) in chain.origins.iter().zip(&chain.joints).enumerate() {
        t *= *origin;
        move_along_z(&mut t, joint.kind, q[i]);
        moving[i] = t;
    }
    for (l, o) in chain.links.iter().zip(out.iter_mut()) {
        *o = l.after_joint.map_or(Iso::IDENTITY, |i| moving[i]) * l.offset;
    }
}

/// Poses of every link of the chain (and links rigidly attached to it) at `q`, in
/// `chain.links` order, with their names.
pub fn link_poses(chain: &Chain, q: &[Real]) -> Vec<(String, Iso)> {
    let mut frames = vec![Iso::IDENTITY; chain.links.len()];
    link_frames(chain, q, &mut frames);
    chain.links.iter().map(|l| l.name.clone()).zip(frames).collect()
}
