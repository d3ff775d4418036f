//! Self-collision geometry for the batched environments: links approximated by spheres, tested
//! pair by pair (the approach of GPU motion planners). The same model serves the CPU and GPU.

pub mod spheres;

pub use spheres::{Sphere, SphereModel};
