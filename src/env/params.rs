//! Task and environment parameters, with the thesis values as defaults.

use serde::{Deserialize, Serialize};

use super::actuator::Actuator;
use super::damper::DamperParams;
use super::proximity::ProximityParams;
pub use crate::kinematics::joint_limits::JointLimitParams;
use crate::math::Real;

/// What the end-effector must reach.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// A 3D position; DLS uses the 3×n position Jacobian.
    Reach,
    /// A full 6D pose; DLS uses the 6×n Jacobian with a rotation-vector error.
    Pose,
}

/// How the commanded joint velocity is formed from the DLS velocity and the action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Control {
    /// `qd_cmd = a` (agents 1–2).
    Pure,
    /// `qd_cmd = qd_pinv + a` (agents 3–4).
    Hybrid,
    /// `qd_cmd = qd_pinv`; actions are ignored (agent 5).
    Pinv,
}

/// The base controller: the velocity Agents 5/6 follow and the hybrid agents correct.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Base {
    /// Damped least squares (the thesis's pseudo-inverse).
    #[default]
    Dls,
    /// DLS with joint-limit handling (Agent 6).
    Nullspace(JointLimitParams),
}

/// The pose task's orientation error, the angular velocity the base controller tracks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum OrientationError {
    /// The rotation vector of `target ⊗ cur⁻¹` (axis × angle).
    #[default]
    RotationVector,
    /// Roll, pitch and yaw of the same rotation (the thesis author's KDL `GetRPY`).
    Rpy,
}

/// Reward coefficients of `r = exp(−λ_pos‖dx‖²) − λ_vel‖qd‖/(1+‖dx‖) − λ_coll·c + exp(−λ_ori·β²)`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RewardWeights {
    /// λ_pos (1/m²).
    pub position: Real,
    /// λ_vel (s/rad).
    pub velocity: Real,
    /// λ_ori (1/rad²); the term is dropped for the reach task.
    pub orientation: Real,
    /// λ_coll; the term is dropped when collisions are ignored.
    pub collision: Real,
}

impl Default for RewardWeights {
    fn default() -> Self {
        RewardWeights { position: 100.0, velocity: 0.1, orientation: 50.0, collision: 10.0 }
    }
}

/// Everything the per-environment step needs besides the chain.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct EnvParams {
    /// Reach or pose.
    pub task: Task,
    /// How actions combine with the DLS velocity.
    pub control: Control,
    /// Control period (s).
    pub dt: Real,
    /// DLS damping k.
    pub damping: Real,
    /// Task-space gain K (1/s): DLS tracks `v = K·e`.
    pub gain: Real,
    /// Steps per episode before truncation.
    pub episode_len: u32,
    /// Radius (m) of the success flag S in the observation.
    pub success_radius: Real,
    /// Reward coefficients.
    pub reward: RewardWeights,
    /// Whether self-collisions are penalised and end episodes.
    pub collisions: bool,
    /// The base controller behind `qd_pinv`.
    #[serde(default)]
    pub base: Base,
    /// The bound (rad/s) every commanded joint velocity is clipped to before the joint's own
    /// limit: the action, and for hybrids the sum of DLS velocity and action, each clipped to
    /// ±bound; for Agent 5 its velocity. 0: no bound but the joints' limits (the thesis
    /// author's code bounds them at 1).
    #[serde(default)]
    pub action_bound: Real,
    /// Reach task: the position error is divided by [`EnvParams::far_error_divisor`] where it
    /// is longer than this (m) before the DLS solve (the thesis author's Agent 5: 3 beyond
    /// 0.5 m); 0: never.
    #[serde(default)]
    pub far_error_distance: Real,
    /// See [`EnvParams::far_error_distance`].
    #[serde(default = "one")]
    pub far_error_divisor: Real,
    /// How commands become motion and velocity readings.
    #[serde(default)]
    pub actuator: Actuator,
    /// Pose task: the orientation error the base controller tracks.
    #[serde(default)]
    pub orientation_error: OrientationError,
    /// Whether the observation also holds the end-effector and target positions (`x_ee`,
    /// `x_target`; the thesis author's `achieved_goal` and `desired_goal`).
    #[serde(default)]
    pub observe_positions: bool,
    /// The self-collision velocity damper on the base controller's velocity (Agent 7; off by
    /// default). It reads the sphere model, which every backend then loads.
    #[serde(default)]
    pub damper: DamperParams,
    /// Self-collision distances in the observation and the reward (off by default). They read
    /// the sphere model, which every backend then loads.
    #[serde(default)]
    pub proximity: ProximityParams,
}

fn one() -> Real {
    1.0
}

impl EnvParams {
    /// Whether the environments need the robot's sphere model: collision-aware tasks, the
    /// damper and distance observations or penalties.
    pub fn needs_spheres(&self) -> bool {
        self.collisions || self.damper.on() || self.proximity.on()
    }
}

impl EnvParams {
    /// The thesis defaults for a task and control mode.
    pub fn new(task: Task, control: Control) -> Self {
        EnvParams {
            task,
            control,
            dt: 0.01,
            damping: 0.05,
            gain: 1.0,
            episode_len: 1000,
            success_radius: 0.01,
            reward: RewardWeights::default(),
            collisions: false,
            base: Base::Dls,
            action_bound: 0.0,
            far_error_distance: 0.0,
            far_error_divisor: 1.0,
            actuator: Actuator::Kinematic,
            orientation_error: OrientationError::RotationVector,
            observe_positions: false,
            damper: DamperParams::OFF,
            proximity: ProximityParams::OFF,
        }
    }
}
