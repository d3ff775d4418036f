//! Forward kinematics: joint frames (position and world axis of every movable joint) and the
//! end-effector pose, all in the base-link frame.

use crate::math::{Iso, Lane, Real, Transform, Vector3, MAX_DOF};
use crate::robot::{Chain, JointKind};

/// Position and world-aligned axis of each movable joint, as the Jacobian needs them (one value
/// per lane of `L`).
#[derive(Clone, Copy, Debug)]
pub struct JointFrames<L: Lane = Real> {
    /// Origin of joint i's frame.
    pub pos: [L::Vec3; MAX_DOF],
    /// Joint i's axis (z of its frame), unit length.
    pub axis: [L::Vec3; MAX_DOF],
}

impl<L: Lane> Default for JointFrames<L> {
    #[inline(always)]
    fn default() -> Self {
        JointFrames { pos: [L::Vec3::zero(); MAX_DOF], axis: [L::Vec3::zero(); MAX_DOF] }
    }
}

/// Applies joint motion `v` about/along the local z axis to frame `t`, in place.
#[inline(always)]
fn move_along_z<L: Lane>(t: &mut L::Iso, kind: JointKind, v: L) {
    let [x, y, z] = t.axes();
    match kind {
        JointKind::Prismatic => t.set_translation(z.mul_add(v, t.translation())),
        _ => {
            let (s, c) = v.sin_cos();
            t.set_axes([y.mul_add(s, x * c), y.mul_add(c, -(x * s)), z]);
        }
    }
}

/// Forward kinematics at joint values `q` (len = dof): fills `frames` and returns the
/// end-effector pose in the base frame.
#[inline(always)]
pub fn forward<L: Lane>(chain: &Chain, q: &[L], frames: &mut JointFrames<L>) -> L::Iso {
    let mut t = L::Iso::identity();
    for (i, (origin, joint)) in chain.origins.iter().zip(&chain.joints).enumerate() {
        t = t.then(origin);
        frames.pos[i] = t.translation();
        frames.axis[i] = t.axes()[2];
        move_along_z(&mut t, joint.kind, q[i]);
    }
    t.then(&chain.ee_offset)
}

/// Frames of every link of the chain (and links rigidly attached to it) at `q`, in
/// `chain.links` order, written into `out[..chain.links.len()]` without allocating (one value
/// per lane of `L`).
#[inline(always)]
pub fn link_frames<L: Lane>(chain: &Chain, q: &[L], out: &mut [L::Iso]) {
    let mut moving = [L::Iso::identity(); MAX_DOF];
    let mut t = L::Iso::identity();
    for (i, (origin, joint)) in chain.origins.iter().zip(&chain.joints).enumerate() {
        t = t.then(origin);
        move_along_z(&mut t, joint.kind, q[i]);
        moving[i] = t;
    }
    for (l, o) in chain.links.iter().zip(out.iter_mut()) {
        *o = l.after_joint.map_or(L::Iso::identity(), |i| moving[i]).then(&l.offset);
    }
}

/// Poses of every link of the chain (and links rigidly attached to it) at `q`, in
/// `chain.links` order, with their names.
pub fn link_poses(chain: &Chain, q: &[Real]) -> Vec<(String, Iso)> {
    let mut frames = vec![Iso::IDENTITY; chain.links.len()];
    link_frames(chain, q, &mut frames);
    chain.links.iter().map(|l| l.name.clone()).zip(frames).collect()
}
