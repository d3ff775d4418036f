//! Turning a commanded joint velocity into motion: clamp to velocity limits, integrate over dt,
//! clamp to position limits (continuous joints wrap), and report the actual velocity.

use super::params::{Control, EnvParams};
use crate::math::{wrap_angle, Lane, Real, MAX_DOF};
use crate::robot::Chain;

/// `qd_cmd` from the DLS velocity and the action, before clamping (per lane of `L`).
#[inline(always)]
pub fn command<L: Lane>(p: &EnvParams, qd_pinv: &[L], action: &[L], dof: usize) -> [L; MAX_DOF] {
    let mut cmd = [L::splat(0.0); MAX_DOF];
    for i in 0..dof {
        cmd[i] = match p.control {
            Control::Pure => action[i],
            Control::Hybrid => qd_pinv[i] + action[i],
            Control::Pinv => qd_pinv[i],
        };
    }
    cmd
}

/// Integrates `q` in place under `qd_cmd` for `dt`; writes the actual velocity into `qd`.
/// A joint held at a position limit has zero actual velocity.
#[inline(always)]
pub fn integrate<L: Lane>(chain: &Chain, dt: Real, q: &mut [L], qd_cmd: &[L], qd: &mut [L]) {
    let dt = L::splat(dt);
    for (i, j) in chain.joints.iter().enumerate() {
        let v = qd_cmd[i].clamp(L::splat(-j.velocity), L::splat(j.velocity));
        if j.is_limited() {
            let next = (q[i] + v * dt).clamp(L::splat(j.lower), L::splat(j.upper));
            qd[i] = (next - q[i]) / dt;
            q[i] = next;
        } else {
            q[i] = wrap_angle(q[i] + v * dt);
            qd[i] = v;
        }
    }
}
