//! The exact self-collision test: parry3d tests between the parts of two links placed at their
//! frames, on the meshes' own triangles — the reference the sphere model is measured against
//! and the test behind the allowed-collision matrix — or on the meshes' convex hulls, kept to
//! measure how far a hull test departs from it.
//!
//! Two triangle meshes touch when their surfaces intersect or when one lies wholly inside the
//! other; the second case is found by testing one vertex of each part against the other part,
//! which needs a closed surface (a part whose mesh is open is tested by its surface only). The
//! hulls are triangle meshes too: parry's convex-polyhedron builder merges nearly coplanar
//! faces and can lie several millimetres inside the points it was built from.

use glam::Quat;
use parry3d::bounding_volume::BoundingVolume;
use parry3d::math::{Pose, Real, Vector};
use parry3d::query::details::{intersection_test_composite_shape_shape, intersection_test_shape_composite_shape};
use parry3d::query::{
    ClosestPoints, Contact, DefaultQueryDispatcher, NonlinearRigidMotion, QueryDispatcher, ShapeCastHit,
    ShapeCastOptions, ShapeDistance, ShapeIntersection, Unsupported,
};
use parry3d::shape::Shape;

use super::geometry::{LinkShapes, Part};
use super::triangle::triangles_intersect;
use crate::math::Iso;

/// parry's queries with triangle pairs decided by [`triangles_intersect`]; every other query
/// as parry's default dispatcher answers it.
struct MeshDispatcher;

impl QueryDispatcher for MeshDispatcher {
    fn intersection_test(
        &self,
        pos12: &Pose,
        g1: &dyn Shape,
        g2: &dyn Shape,
    ) -> Result<ShapeIntersection, Unsupported> {
        if let (Some(t1), Some(t2)) = (g1.as_triangle(), g2.as_triangle()) {
            let a = [t1.a, t1.b, t1.c].map(|p| p.as_dvec3());
            let b = [t2.a, t2.b, t2.c].map(|p| pos12.transform_point(p).as_dvec3());
            return Ok(ShapeIntersection::new(triangles_intersect(&a, &b)));
        }
        // Composites recurse through this dispatcher, so their triangle pairs come back here.
        if let Some(c1) = g1.as_composite_shape() {
            return Ok(intersection_test_composite_shape_shape(self, pos12, c1, g2));
        }
        if let Some(c2) = g2.as_composite_shape() {
            return Ok(intersection_test_shape_composite_shape(self, pos12, g1, c2));
        }
        DefaultQueryDispatcher.intersection_test(pos12, g1, g2)
    }

    fn distance(&self, pos12: &Pose, g1: &dyn Shape, g2: &dyn Shape) -> Result<ShapeDistance, Unsupported> {
        DefaultQueryDispatcher.distance(pos12, g1, g2)
    }

    fn contact(
        &self,
        pos12: &Pose,
        g1: &dyn Shape,
        g2: &dyn Shape,
        prediction: Real,
    ) -> Result<Option<Contact>, Unsupported> {
        DefaultQueryDispatcher.contact(pos12, g1, g2, prediction)
    }

    fn closest_points(
        &self,
        pos12: &Pose,
        g1: &dyn Shape,
        g2: &dyn Shape,
        max_dist: Real,
    ) -> Result<ClosestPoints, Unsupported> {
        DefaultQueryDispatcher.closest_points(pos12, g1, g2, max_dist)
    }

    fn cast_shapes(
        &self,
        pos12: &Pose,
        local_vel12: Vector,
        g1: &dyn Shape,
        g2: &dyn Shape,
        options: ShapeCastOptions,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        DefaultQueryDispatcher.cast_shapes(pos12, local_vel12, g1, g2, options)
    }

    fn cast_shapes_nonlinear(
        &self,
        motion1: &NonlinearRigidMotion,
        g1: &dyn Shape,
        motion2: &NonlinearRigidMotion,
        g2: &dyn Shape,
        start_time: Real,
        end_time: Real,
        stop_at_penetration: bool,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        DefaultQueryDispatcher.cast_shapes_nonlinear(
            motion1,
            g1,
            motion2,
            g2,
            start_time,
            end_time,
            stop_at_penetration,
        )
    }
}

/// Which shapes stand for the mesh parts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shapes {
    /// The meshes' own triangles.
    Mesh,
    /// The meshes' convex hulls.
    Hull,
}

/// A link frame as a parry pose.
pub fn to_pose(frame: &Iso) -> Pose {
    Pose::from_parts(frame.translation.into(), Quat::from_mat3a(&frame.matrix3).normalize())
}

/// Whether part `a` of the link at `la` and part `b` of the link at `lb` touch, with `shapes`
/// standing for meshes.
fn parts_touch(a: &Part, la: &Pose, b: &Part, lb: &Pose, shapes: Shapes) -> bool {
    let (pa, pb) = (&(la * a.pose), &(lb * b.pose));
    let (sa, sb) = match shapes {
        Shapes::Mesh => (a.shape.as_ref(), b.shape.as_ref()),
        Shapes::Hull => (a.hull.as_ref(), b.hull.as_ref()),
    };
    let (box_a, box_b) = (sa.compute_aabb(pa), sb.compute_aabb(pb));
    if !box_a.intersects(&box_b) {
        return false;
    }
    let surfaces = MeshDispatcher
        .intersection_test(&pa.inv_mul(pb), sa, sb)
        .map(|r| r.intersecting)
        .expect("parry tests every pair of the primitives and triangle meshes `geometry` builds");
    if surfaces {
        return true;
    }
    // One part wholly inside the other: any one of its surface points is inside (hulls are
    // closed; `surface` is in the link frame).
    let inside = |outer: &Part, po: &Pose, inner: &Part, li: &Pose| {
        let (shape, solid) = match shapes {
            Shapes::Mesh => (outer.shape.as_ref(), outer.solid),
            Shapes::Hull => (outer.hull.as_ref(), true),
        };
        solid && inner.surface.0.first().is_some_and(|&v| shape.contains_point(po, li.transform_point(v)))
    };
    inside(b, pb, a, la) || inside(a, pa, b, lb)
}

/// Whether any part of link `a` touches any part of link `b` when the links sit at the frames
/// `frames` (indexed like `chain.links`).
pub fn links_intersect(a: &LinkShapes, b: &LinkShapes, frames: &[Iso], shapes: Shapes) -> bool {
    let (fa, fb) = (to_pose(&frames[a.link as usize]), to_pose(&frames[b.link as usize]));
    a.parts.iter().any(|pa| b.parts.iter().any(|pb| parts_touch(pa, &fa, pb, &fb, shapes)))
}
