//! What the environment measures at a configuration: end-effector pose, errors to the target and
//! the base controller's velocity toward it (FK → Jacobian → DLS, steps 1–3 of the hot loop;
//! with Agent 6's base, DLS with joint-limit handling away from the target), for one
//! environment per lane of `L`.

use super::params::{Base, EnvParams, OrientationError, Task};
use crate::kinematics::joint_limits::limit_terms;
use crate::kinematics::{
    dls_pose, dls_position, dls_weighted, forward, jacobian, orientation_difference, rotation_angle, rotation_error,
    rpy_error, JointFrames,
};
use crate::math::{Lane, Quaternion, Real, Transform, Vector3, MAX_DOF};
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
    /// The base controller's joint velocity toward the target (first dof entries).
    pub qd_pinv: [L; MAX_DOF],
}

/// The factor on a reach error of length `len`: 1 / `far_error_divisor` beyond
/// `far_error_distance`, else 1.
#[inline(always)]
fn far_error_scale<L: Lane>(p: &EnvParams, len: L) -> L {
    if p.far_error_distance > 0.0 {
        L::select(L::splat(p.far_error_distance).lt(len), L::splat(1.0 / p.far_error_divisor), L::splat(1.0))
    } else {
        L::splat(1.0)
    }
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
    let (v, w) = match p.task {
        Task::Reach => (dx * (gain * far_error_scale(p, dx.length())), None),
        Task::Pose => {
            let w = match p.orientation_error {
                OrientationError::RotationVector => rotation_error(ee_quat, target_quat),
                OrientationError::Rpy => rpy_error(ee_quat, target_quat),
            };
            (dx * gain, Some(w * gain))
        }
    };
    match w {
        None => dls_position(&jac, p.damping, v, &mut qd_pinv),
        Some(w) => dls_pose(&jac, p.damping, v, w, &mut qd_pinv),
    }
    if let Base::Nullspace(lim) = &p.base {
        let t = limit_terms(chain, lim, q, &qd_pinv);
        let mut qd = [L::splat(0.0); MAX_DOF];
        match w {
            None => dls_weighted(&jac, p.damping, [v.x(), v.y(), v.z()], &t.inv_weight, &t.z, &mut qd),
            Some(w) => {
                dls_weighted(&jac, p.damping, [v.x(), v.y(), v.z(), w.x(), w.y(), w.z()], &t.inv_weight, &t.z, &mut qd)
            }
        }
        // Plain DLS within the hand-over distance.
        let near = dx.length().lt(L::splat(lim.handover));
        for (plain, limited) in qd_pinv.iter_mut().zip(&qd).take(chain.dof()) {
            *plain = L::select(near, *plain, *limited);
        }
    }
    Measure { ee_pos, ee_quat, dx, dq, beta: rotation_angle(dq), qd_pinv }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load_robot;

    /// The DLS solve is linear in the task velocity, so the far-error scaling divides the
    /// velocity by the divisor beyond the distance and leaves it alone within it.
    #[test]
    fn far_errors_are_divided_before_the_solve() {
        let chain = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap().chain;
        let plain = EnvParams::new(Task::Reach, crate::env::Control::Pinv);
        let far = EnvParams { far_error_distance: 0.5, far_error_divisor: 3.0, ..plain };
        let q = [0.3 as Real, 0.5];
        let id = glam::Quat::IDENTITY;
        for (target, divided) in [([0.0, 0.6, 0.1], true), ([0.5, 0.3, 0.1], false)] {
            let t = glam::Vec3A::from_array(target);
            let (a, b) = (measure(&chain, &plain, &q, t, id), measure(&chain, &far, &q, t, id));
            assert_eq!(a.dx.length() > 0.5, divided, "{target:?}: {}", a.dx.length());
            for k in 0..2 {
                let want = if divided { a.qd_pinv[k] / 3.0 } else { a.qd_pinv[k] };
                assert!(
                    (b.qd_pinv[k] - want).abs() <= 1e-6 * (1.0 + want.abs()),
                    "{target:?} joint {k}: {} vs {want}",
                    b.qd_pinv[k]
                );
            }
        }
    }
}
