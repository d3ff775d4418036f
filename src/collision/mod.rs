//! Self-collision: exact per-link shapes from the URDF ([`geometry`], parry3d), the
//! allowed-collision matrix ([`matrix`]), links approximated by fitted spheres ([`fit`],
//! [`spheres`]) — the batched test of both backends — and the file that stores a robot's model
//! ([`model_file`]); per-pair distances with witnesses and joint-space gradients ([`distance`]);
//! the clearance bound that lets a stepping environment skip the test ([`clearance`]).

pub mod agreement;
pub mod clearance;
pub mod distance;
pub mod exact;
pub mod fit;
pub mod geometry;
pub mod matrix;
pub mod mesh;
pub mod mesh_file;
pub mod model;
pub mod model_file;
pub mod plot;
pub mod spheres;
pub mod triangle;

pub use geometry::RobotGeometry;
pub use model::CollisionModel;
pub use spheres::{ClosestSpheres, Sphere, SphereModel};
