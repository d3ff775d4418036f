//! The workspace: uniformly sampled joint vectors with their end-effector poses, kept
//! when the end-effector lies in the robot's height range, outside the base sphere and in front
//! of the robot; split into four nested curriculum regions; cached on disk; drawn as figures.

pub mod cache;
pub mod fixed_points;
pub mod plot;
pub mod point_set;
pub mod regions;
pub mod sample;
pub mod summary;

pub use regions::RegionSpec;
pub use sample::{Rejections, Workspace, WorkspaceSpec};
pub use summary::WorkspaceSummary;
