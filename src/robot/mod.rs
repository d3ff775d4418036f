//! Robots: the robot config, the URDF adapter that builds a flat serial chain, mesh-path
//! resolution, uniform joint draws, and the robots shipped with the program.

pub mod chain;
pub mod collision_element;
pub mod config;
pub mod joint_draw;
pub mod joint_values;
pub mod load;
pub mod mesh_path;
pub mod shipped;
mod urdf_adapter;

pub use chain::{Chain, Joint, JointKind, LinkFrame};
pub use collision_element::{CollisionElement, CollisionGeometry};
pub use config::RobotConfig;
pub use joint_draw::draw_joints;
pub use load::{load_robot, read_collision_elements, Robot};
