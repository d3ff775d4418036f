//! Exact per-link collision shapes, built with parry3d from a robot's `<collision>` elements:
//! boxes, cylinders, capsules and spheres as parry primitives, meshes (STL, COLLADA, OBJ, read
//! with `mesh-loader`) as the convex hulls of their scaled vertices. Each part also keeps its
//! surface as a triangle mesh in the link frame, which the sphere fit samples.

use std::path::Path;

use glam::{DAffine3, Quat, Vec3};
use parry3d::math::Pose;
use parry3d::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};

use crate::error::{Error, Result};
use crate::robot::{CollisionElement, CollisionGeometry, Robot};

/// One convex part of a link's geometry.
#[derive(Clone)]
pub struct Part {
    /// The part's frame in the link frame.
    pub pose: Pose,
    /// The shape in its own frame.
    pub shape: SharedShape,
    /// Surface triangles in the link frame: vertices and index triples.
    pub surface: (Vec<Vec3>, Vec<[u32; 3]>),
    /// What the part came from ("box", "mesh meshes/link1.stl"), for messages and figures.
    pub source: String,
}

/// The collision geometry of one link of the chain.
#[derive(Clone)]
pub struct LinkShapes {
    /// Index into `chain.links`.
    pub link: u32,
    /// The link's name.
    pub name: String,
    /// Its convex parts.
    pub parts: Vec<Part>,
}

/// Every link of the chain that has collision geometry.
#[derive(Clone, Default)]
pub struct RobotGeometry {
    /// Links with at least one part, in `chain.links` order.
    pub links: Vec<LinkShapes>,
}

impl RobotGeometry {
    /// Builds the shapes of every `<collision>` element on a link of the chain. Elements on links
    /// that are not part of the chain (above the base link, or behind a moving off-chain joint)
    /// are left out; [`RobotGeometry::from_robot`]'s second value names them.
    pub fn from_robot(robot: &Robot) -> Result<(Self, Vec<String>)> {
        let mut links: Vec<LinkShapes> = Vec::new();
        let mut outside = Vec::new();
        for el in &robot.collision {
            let Some(index) = robot.chain.links.iter().position(|l| l.name == el.link) else {
                if !outside.contains(&el.link) {
                    outside.push(el.link.clone());
                }
                continue;
            };
            let part = build_part(&robot.urdf_path, el)?;
            match links.iter_mut().find(|l| l.link == index as u32) {
                Some(l) => l.parts.push(part),
                None => links.push(LinkShapes { link: index as u32, name: el.link.clone(), parts: vec![part] }),
            }
        }
        links.sort_by_key(|l| l.link);
        Ok((RobotGeometry { links }, outside))
    }
}

fn to_pose(a: &DAffine3) -> Pose {
    let (_, rot, t) = a.to_scale_rotation_translation();
    Pose::from_parts(t.as_vec3(), rot.as_quat())
}

fn bad(urdf: &Path, el: &CollisionElement, what: String) -> Error {
    Error::BadGeometry { path: urdf.to_owned(), link: el.link.clone(), what }
}

/// Checks that every value is finite and positive.
fn positive(urdf: &Path, el: &CollisionElement, what: &str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite() && *v > 0.0) {
        Ok(())
    } else {
        Err(bad(urdf, el, format!("{what} {values:?}: every value must be a finite number > 0")))
    }
}

fn build_part(urdf: &Path, el: &CollisionElement) -> Result<Part> {
    let origin = to_pose(&el.origin);
    let (pose, shape, (verts, tris), source) = match &el.geometry {
        CollisionGeometry::Box { size } => {
            positive(urdf, el, "box size", size)?;
            let c = Cuboid::new(Vec3::from_array(size.map(|v| v as f32 / 2.0)));
            (origin, SharedShape::new(c), c.to_trimesh(), "box".to_owned())
        }
        CollisionGeometry::Cylinder { radius, length } => {
            positive(urdf, el, "cylinder radius and length", &[*radius, *length])?;
            // parry's cylinder runs along y; the URDF's along z.
            let pose = origin * Pose::from_rotation(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2));
            let c = Cylinder::new(*length as f32 / 2.0, *radius as f32);
            (pose, SharedShape::new(c), c.to_trimesh(32), "cylinder".to_owned())
        }
        CollisionGeometry::Capsule { radius, length } => {
            positive(urdf, el, "capsule radius", &[*radius])?;
            if !(length.is_finite() && *length >= 0.0) {
                return Err(bad(urdf, el, format!("capsule length {length}: must be a finite number >= 0")));
            }
            let c = Capsule::new_z(*length as f32 / 2.0, *radius as f32);
            (origin, SharedShape::new(c), c.to_trimesh(24, 12), "capsule".to_owned())
        }
        CollisionGeometry::Sphere { radius } => {
            positive(urdf, el, "sphere radius", &[*radius])?;
            let b = Ball::new(*radius as f32);
            (origin, SharedShape::new(b), b.to_trimesh(24, 12), "sphere".to_owned())
        }
        CollisionGeometry::Mesh { filename, file, scale } => {
            positive(urdf, el, &format!("mesh '{filename}' scale"), scale)?;
            let hull = mesh_hull(urdf, el, filename, file, scale)?;
            let surface = hull.to_trimesh();
            (origin, SharedShape::new(hull), surface, format!("mesh {filename}"))
        }
    };
    let verts = verts.into_iter().map(|v| pose.transform_point(v)).collect();
    Ok(Part { pose, shape, surface: (verts, tris), source })
}

/// The convex hull of a mesh file's vertices, scaled.
fn mesh_hull(
    urdf: &Path,
    el: &CollisionElement,
    filename: &str,
    file: &Path,
    scale: &[f64; 3],
) -> Result<ConvexPolyhedron> {
    let scene = mesh_loader::Loader::default().load(file).map_err(|e| {
        bad(
            urdf,
            el,
            format!(
                "mesh '{filename}' ({}) cannot be read: {e}; readable formats are STL, COLLADA (.dae) and OBJ",
                file.display()
            ),
        )
    })?;
    let s = Vec3::new(scale[0] as f32, scale[1] as f32, scale[2] as f32);
    let points: Vec<Vec3> =
        scene.meshes.iter().flat_map(|m| m.vertices.iter()).map(|v| Vec3::from_array(*v) * s).collect();
    if points.is_empty() {
        return Err(bad(urdf, el, format!("mesh '{filename}' ({}) has no vertices", file.display())));
    }
    if points.iter().any(|p| !p.is_finite()) {
        return Err(bad(urdf, el, format!("mesh '{filename}' ({}) has non-finite vertices", file.display())));
    }
    let flat = || {
        bad(
            urdf,
            el,
            format!(
                "mesh '{filename}' ({}) is flat or degenerate: its {} vertices enclose no volume",
                file.display(),
                points.len()
            ),
        )
    };
    let hull = ConvexPolyhedron::from_convex_hull(&points).ok_or_else(flat)?;
    if hull_volume(&hull) <= 1e-12 {
        return Err(flat());
    }
    Ok(hull)
}

/// Volume of a convex hull (divergence theorem over its triangles).
fn hull_volume(hull: &ConvexPolyhedron) -> f32 {
    let (v, idx) = hull.to_trimesh();
    idx.iter().map(|t| v[t[0] as usize].dot(v[t[1] as usize].cross(v[t[2] as usize]))).sum::<f32>().abs() / 6.0
}
