//! The exact self-collision test: parry3d intersection tests between the convex parts of two
//! links placed at their frames. It is the reference the sphere model is measured against and
//! the test behind the allowed-collision matrix.

use glam::Quat;
use parry3d::math::Pose;
use parry3d::query;

use super::geometry::LinkShapes;
use crate::math::Iso;

/// A link frame as a parry pose.
pub fn to_pose(frame: &Iso) -> Pose {
    Pose::from_parts(frame.translation.into(), Quat::from_mat3a(&frame.matrix3).normalize())
}

/// Whether any part of link `a` intersects any part of link `b` when the links sit at the frames
/// `frames` (indexed like `chain.links`).
pub fn links_intersect(a: &LinkShapes, b: &LinkShapes, frames: &[Iso]) -> bool {
    let (fa, fb) = (to_pose(&frames[a.link as usize]), to_pose(&frames[b.link as usize]));
    a.parts.iter().any(|pa| {
        b.parts.iter().any(|pb| {
            query::intersection_test(&(fa * pa.pose), pa.shape.as_ref(), &(fb * pb.pose), pb.shape.as_ref())
                .map(|r| r.intersecting)
                .expect("parry tests every pair of the convex shapes `geometry` builds")
        })
    })
}
