//! What the environment measures at a configuration: end-effector pose, errors to the target and
//! the DLS velocity toward it (FK → Jacobian → DLS, steps 1–3 of the hot loop), for one
//! environment per lane of `L`.

use super::params::{EnvParams, Task};
use crate::kinematics::{
    dls_pose, dls_position, forward, jacobian, orientation_difference, rotation_angle, rotation_error, JointFrames,
};
use crate::math::{Lane, Quaternion, Real, Transform, MAX_DOF};
use crate::robot::Chain;

/// Measurements at one configuration (per lane of `L`).
#[derive(Clone, Copy, Debug)]
pub struct Measure<L: Lane = Real> {
    /// End-effector position.
    pub ee_pos: L::Vec3,
    /// End-effector orientation.
    pub ee_quat: L::Quat,
    /// Position error `x_target − x_ee`.
    pub dx: L::Vec3,
    /// Orientation difference `q_cur ⊗ q_target⁻¹` with w ≥ 0.
    pub dq: L::Quat,
    /// Its rotation angle β (rad).
    pub beta: L,
    /// DLS joint velocity toward the target (first dof entries).
    pub qd_pinv: [L; MAX_DOF],
}

/// FK, Jacobian and DLS at `q` for the given target.
#[inline(always)]
pub fn measure<L: Lane>(
    chain: &Chain,
    p: &EnvParams,
    q: &[L],
    target_pos: L::Vec3,
    target_quat: L::Quat,
) -> Measure<L> {
    let mut frames = JointFrames::default();
    let ee = forward(chain, q, &mut frames);
    let ee_pos = ee.translation();
    let [x, y, z] = ee.axes();
    let ee_quat = L::Quat::from_rotation_axes(x, y, z).normalize();
    let dx = target_pos - ee_pos;
    let dq = orientation_difference(ee_quat, target_quat);
    let jac = jacobian(chain, &frames, ee_pos);
    let mut qd_pinv = [L::splat(0.0); MAX_DOF];
    let gain = L::splat(p.gain);
    match p.task {
        Task::Reach => dls_position(&jac, p.damping, dx * gain, &mut qd_pinv),
        Task::Pose => {
            let e_rot = rotation_error(ee_quat, target_quat);
            dls_pose(&jac, p.damping, dx * gain, e_rot * gain, &mut qd_pinv)
        }
    }
    Measure { ee_pos, ee_quat, dx, dq, beta: rotation_angle(dq), qd_pinv }
}
