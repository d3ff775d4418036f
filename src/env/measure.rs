//! What the environment measures at a configuration: end-effector pose, errors to the target and
//! the DLS velocity toward it (FK → Jacobian → DLS, steps 1–3 of the hot loop).

use super::params::{EnvParams, Task};
use crate::kinematics::{
    dls_pose, dls_position, forward, jacobian, orientation_difference, rotation_angle, rotation_error, JointFrames,
};
use crate::math::{Quat, Real, Vec3, MAX_DOF};
use crate::robot::Chain;

/// Measurements at one configuration.
#[derive(Clone, Copy, Debug)]
pub struct Measure {
    /// End-effector position.
    pub ee_pos: Vec3,
    /// End-effector orientation.
    pub ee_quat: Quat,
    /// Position error `x_target − x_ee`.
    pub dx: Vec3,
    /// Orientation difference `q_cur ⊗ q_target⁻¹` with w ≥ 0.
    pub dq: Quat,
    /// Its rotation angle β (rad).
    pub beta: Real,
    /// DLS joint velocity toward the target (first dof entries).
    pub qd_pinv: [Real; MAX_DOF],
}

/// FK, Jacobian and DLS at `q` for the given target.
#[inline]
pub fn measure(chain: &Chain, p: &EnvParams, q: &[Real], target_pos: Vec3, target_quat: Quat) -> Measure {
    let mut frames = JointFrames::default();
    let ee = forward(chain, q, &mut frames);
    let ee_pos = ee.translation;
    let ee_quat = Quat::from_mat3a(&ee.matrix3).normalize();
    let dx = target_pos - ee_pos;
    let dq = orientation_difference(ee_quat, target_quat);
    let jac = jacobian(chain, &frames, ee_pos);
    let mut qd_pinv = [0.0; MAX_DOF];
    match p.task {
        Task::Reach => dls_position(&jac, p.damping, dx * p.gain, &mut qd_pinv),
        Task::Pose => {
            let e_rot = rotation_error(ee_quat, target_quat);
            dls_pose(&jac, p.damping, dx * p.gain, e_rot * p.gain, &mut qd_pinv)
        }
    }
    Measure { ee_pos, ee_quat, dx, dq, beta: rotation_angle(dq), qd_pinv }
}
