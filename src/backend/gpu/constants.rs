//! The constants the kernels share with their Rust sides, in one place: the prelude writes them
//! into every kernel source (`prelude.rs`), and the Rust twins of the kernels (`env_step.rs`,
//! `policy.rs`, `collision.rs`) and the dispatches (`mod.rs`) import them from here.

/// Invocations per workgroup of the per-environment kernels (`WORKGROUP` in the prelude).
pub const WORKGROUP: u32 = 64;

// The env step's chain table and uniform codes.

/// Floats per joint in the chain table: the origin (rotation columns, translation: 12), then
/// kind, lower and upper limit and velocity at these positions.
pub const JOINT_FLOATS: usize = 16;
/// Position of the joint's kind code in its row.
pub const JOINT_KIND: usize = 12;
/// Position of the lower limit in a joint's row.
pub const JOINT_LOWER: usize = 13;
/// Position of the upper limit in a joint's row.
pub const JOINT_UPPER: usize = 14;
/// Position of the velocity limit in a joint's row.
pub const JOINT_VELOCITY: usize = 15;

/// The chain table's code of a revolute joint.
pub const JOINT_REVOLUTE: u32 = 0;
/// The chain table's code of a continuous joint.
pub const JOINT_CONTINUOUS: u32 = 1;
/// The chain table's code of a prismatic joint.
pub const JOINT_PRISMATIC: u32 = 2;

/// `Params::task` of reach targets.
pub const TASK_REACH: u32 = 0;
/// `Params::task` of pose targets.
pub const TASK_POSE: u32 = 1;
/// `Params::control` of pure RL (the action is the joint velocity).
pub const CONTROL_PURE: u32 = 0;
/// `Params::control` of hybrid control (DLS velocity + action).
pub const CONTROL_HYBRID: u32 = 1;
/// `Params::control` of DLS alone.
pub const CONTROL_PINV: u32 = 2;
/// `Params::base` of plain DLS.
pub const BASE_DLS: u32 = 0;
/// `Params::base` of DLS with joint-limit handling (Agent 6).
pub const BASE_NULLSPACE: u32 = 1;
/// `Params::orientation_error` of the rotation vector.
pub const ORIENTATION_ROTATION_VECTOR: u32 = 0;
/// `Params::orientation_error` of roll, pitch and yaw.
pub const ORIENTATION_RPY: u32 = 1;
/// `Params::actuator` of the kinematic arm.
pub const ACTUATOR_KINEMATIC: u32 = 0;
/// `Params::actuator` of the servo model.
pub const ACTUATOR_SERVO: u32 = 1;

// The policy kernel's limits.

/// The widest layer the kernel's per-invocation buffers hold (`MAX_WIDTH` in the prelude): the
/// observation, every hidden layer and the action.
pub const MAX_WIDTH: usize = 256;

/// The most layers (hidden layers + the head) the uniform's `MAX_LAYERS + 1` widths describe.
pub const MAX_LAYERS: usize = 15;

// The collision kernel's tables.

/// Links the kernels hold frames for.
pub const MAX_LINKS: usize = crate::collision::spheres::MAX_LINKS;

/// Floats per link in the collision table: the joint it follows (−1 for the base), its offset.
pub const LINK_FLOATS: usize = 13;
/// Floats per sphere: centre, radius.
pub const SPHERE_FLOATS: usize = 4;
/// Floats per sphere chunk: first sphere, count, 0, 0, bounding centre, bounding radius.
pub const CHUNK_FLOATS: usize = 8;
/// Floats per sphere group: link, first chunk, chunk count, 0, bounding centre, bounding radius.
pub const GROUP_FLOATS: usize = 8;
/// Floats per tested pair: two group indices.
pub const PAIR_FLOATS: usize = 2;
