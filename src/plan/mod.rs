//! Agent 8, planning: a collision-free joint goal from batched IK with restarts, a joint path
//! to it checked on the sphere model (straight where free, else RRT-Connect with shortcutting,
//! [`path`]), and the tracker that follows it and hands over to the base controller at the goal
//! ([`agent8`]); and the same plans as the base a learned agent corrects ([`planned_env`]).

pub mod agent8;
pub mod path;
pub mod planned_env;

pub use planned_env::PlannedEnv;
