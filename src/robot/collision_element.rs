//! The `<collision>` elements of a URDF as the program keeps them: the link, the origin in the
//! link frame and the geometry, with mesh files already resolved to paths.

use std::path::PathBuf;

use glam::DAffine3;

/// One geometry of a `<collision>` element; each variant's doc names its fields (lengths in m).
#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionGeometry {
    /// `<box size>`: full edge lengths (m).
    Box { size: [f64; 3] },
    /// `<cylinder>` about the local z axis.
    Cylinder { radius: f64, length: f64 },
    /// `<capsule>` about the local z axis; `length` is the cylinder part between the caps.
    Capsule { radius: f64, length: f64 },
    /// `<sphere>`.
    Sphere { radius: f64 },
    /// `<mesh>`: `filename` as written, `file` where it resolved to, per-axis `scale`.
    Mesh { filename: String, file: PathBuf, scale: [f64; 3] },
}

/// One `<collision>` element of a link.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionElement {
    /// The URDF link the element belongs to.
    pub link: String,
    /// The element's `<origin>`: from the link frame to the geometry frame.
    pub origin: DAffine3,
    /// The geometry.
    pub geometry: CollisionGeometry,
}
