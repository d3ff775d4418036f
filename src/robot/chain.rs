//! The flat serial chain that every kinematics routine and both backends work on.
//!
//! Arrays, not node graphs, so the same numbers upload to the GPU. The chain is canonical: every
//! joint moves about (revolute, continuous) or along (prismatic) the local z axis of its joint
//! frame. The URDF adapter folds each joint's axis into the fixed origins, so kinematics never
//! needs an arbitrary-axis rotation.

use crate::math::{Iso, Real, PI};

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Rotation about local z within [lower, upper].
    Revolute,
    /// Rotation about local z without limits; angles are kept wrapped to [-π, π).
    Continuous,
    /// Translation along local z within [lower, upper].
    Prismatic,
}

/// One movable joint of the chain.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Lower position limit (rad or m); −π for continuous joints (the sampling range).
    pub lower: Real,
    /// Upper position limit; π for continuous joints.
    pub upper: Real,
    /// Velocity limit (rad/s or m/s), > 0.
    pub velocity: Real,
}

impl Joint {
    /// Whether position limits apply (false for continuous joints).
    pub fn is_limited(&self) -> bool {
        self.kind != JointKind::Continuous
    }
}

/// A link rigidly attached to the chain: its frame is `offset` after the moving frame of joint
/// `after_joint` (or after the base when `None`).
#[derive(Clone, Debug)]
pub struct LinkFrame {
    /// The URDF link name.
    pub name: String,
    /// The last movable chain joint above this link.
    pub after_joint: Option<usize>,
    /// Fixed transform from that joint's moving frame (canonical) to the link frame.
    pub offset: Iso,
}

/// A serial kinematic chain from a base link to an end-effector link.
#[derive(Clone, Debug)]
pub struct Chain {
    /// Robot name.
    pub name: String,
    /// Base link name: the frame every pose is expressed in.
    pub base_link: String,
    /// End-effector link name.
    pub ee_link: String,
    /// The movable joints, base to tip.
    pub joints: Vec<Joint>,
    /// `origins[i]`: fixed transform from the moving frame of joint i−1 (the base for i = 0) to
    /// the frame of joint i, whose z axis is the joint axis.
    pub origins: Vec<Iso>,
    /// Fixed transform from the last joint's moving frame to the end-effector frame.
    pub ee_offset: Iso,
    /// Every link on or rigidly attached to the chain (off-chain joints at their held values).
    pub links: Vec<LinkFrame>,
}

impl Chain {
    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Joint names, comma-separated (for messages).
    pub fn joint_names(&self) -> String {
        self.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
    }

    /// The sampling range of joint `i`: its limits, or [−π, π] for continuous joints.
    pub fn sample_range(&self, i: usize) -> (Real, Real) {
        let j = &self.joints[i];
        match j.kind {
            JointKind::Continuous => (-PI, PI),
            _ => (j.lower, j.upper),
        }
    }
}
