//! Robots: the robot config, the URDF adapter that builds a flat serial chain, mesh-path
//! resolution, and the robots shipped with the program.

pub mod chain;
pub mod config;
pub mod joint_values;
pub mod load;
pub mod mesh_path;
pub mod shipped;
mod urdf_adapter;

pub use chain::{Chain, Joint, JointKind, LinkFrame};
pub use config::RobotConfig;
pub use load::{load_robot, Robot};
