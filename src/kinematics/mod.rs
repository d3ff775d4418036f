//! Kinematics of the flat chain: forward kinematics, the geometric Jacobian, the damped
//! least-squares solve (plain, and weighted with a null-space term for joint limits) and rotation
//! errors. Small pure functions over fixed-size arrays, written
//! so that the kernels mirror them line by line: `shaders/frames.wgsl` the joint motion and
//! transforms, `shaders/env_step.wgsl` FK, the Jacobian and the DLS solve.

pub mod dls;
pub mod fk;
pub mod jacobian;
pub mod joint_limits;
pub mod rotation;

pub use dls::{dls_pose, dls_position, dls_weighted};
pub use fk::{forward, link_frames, link_poses, JointFrames};
pub use jacobian::{jacobian, Jacobian};
pub use rotation::{orientation_difference, rotation_angle, rotation_error, rpy_error};
