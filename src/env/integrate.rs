//! Turning a commanded joint velocity into motion: clamp to velocity limits, move the joint as
//! the actuator does (kinematic: at the command; servo: [`super::actuator`]), clamp to position
//! limits (continuous joints wrap), and report the velocity read back.

use super::actuator::Actuator;
use super::params::{Control, EnvParams};
use crate::math::{wrap_angle, Lane, Real, MAX_DOF};
use crate::robot::Chain;

/// `qd_cmd` from the DLS velocity and the action, before the joints' velocity limits: with an
/// action bound b, the action and then the command are clipped to ±b (per lane of `L`).
#[inline(always)]
pub fn command<L: Lane>(p: &EnvParams, qd_pinv: &[L], action: &[L], dof: usize) -> [L; MAX_DOF] {
    let mut cmd = [L::splat(0.0); MAX_DOF];
    let bounded = p.action_bound > 0.0;
    let (lo, hi) = (L::splat(-p.action_bound), L::splat(p.action_bound));
    let bound = |v: L| if bounded { v.clamp(lo, hi) } else { v };
    for i in 0..dof {
        cmd[i] = match p.control {
            Control::Pure => bound(action[i]),
            Control::Hybrid => bound(qd_pinv[i] + bound(action[i])),
            Control::Pinv => bound(qd_pinv[i]),
        };
    }
    cmd
}

/// Integrates `q` in place under `qd_cmd` for `dt` with `actuator`. `qd` holds the velocity
/// read back after the previous step (the servo model's memory) and receives this step's.
/// Kinematic: a joint held at a position limit reads back the velocity it achieved.
#[inline(always)]
pub fn integrate<L: Lane>(chain: &Chain, dt: Real, actuator: &Actuator, q: &mut [L], qd_cmd: &[L], qd: &mut [L]) {
    let step = L::splat(dt);
    for (i, j) in chain.joints.iter().enumerate() {
        let v = qd_cmd[i].clamp(L::splat(-j.velocity), L::splat(j.velocity));
        let (rate, reading) = match actuator {
            Actuator::Kinematic => (v, v),
            Actuator::Servo(s) => (
                v * L::splat(s.displacement) + qd[i] * L::splat(s.displacement_carry),
                v * L::splat(s.readback) + qd[i] * L::splat(s.readback_carry),
            ),
        };
        if j.is_limited() {
            let free = q[i] + rate * step;
            let next = free.clamp(L::splat(j.lower), L::splat(j.upper));
            let achieved = (next - q[i]) / step;
            qd[i] = match actuator {
                Actuator::Kinematic => achieved,
                // Stopped at a limit: the rate achieved; else the servo's reading.
                Actuator::Servo(_) => L::select(!next.lt(free) & !free.lt(next), reading, achieved),
            };
            q[i] = next;
        } else {
            q[i] = wrap_angle(q[i] + rate * step);
            qd[i] = reading;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::actuator::ServoModel;
    use crate::env::Task;

    fn cmd(control: Control, bound: Real, qd_pinv: Real, action: Real) -> Real {
        let p = EnvParams { action_bound: bound, ..EnvParams::new(Task::Reach, control) };
        command::<Real>(&p, &[qd_pinv], &[action], 1)[0]
    }

    /// Hand-computed: the action is bounded, then the hybrid sum; without a bound nothing is.
    #[test]
    fn the_action_bound_clips_the_action_then_the_sum() {
        assert_eq!(cmd(Control::Hybrid, 1.0, 0.8, 0.7), 1.0);
        assert_eq!(cmd(Control::Hybrid, 1.0, -0.75, 1.5), 0.25, "the action is clipped to 1 first");
        assert_eq!(cmd(Control::Hybrid, 1.0, 0.25, 0.5), 0.75);
        assert_eq!(cmd(Control::Pure, 1.0, 0.0, -3.0), -1.0);
        assert_eq!(cmd(Control::Pinv, 1.0, 2.0, 0.0), 1.0);
        assert_eq!(cmd(Control::Hybrid, 0.0, 0.75, 1.5), 2.25, "bound 0 is off");
    }

    /// Hand-computed servo steps: rate and reading from command and previous reading; at a
    /// limit the joint stops there and reads back the rate it achieved.
    #[test]
    fn the_servo_moves_and_reads_back_by_its_model() {
        let chain = crate::robot::load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap().chain;
        let servo = Actuator::Servo(ServoModel {
            displacement: 0.5,
            displacement_carry: 0.25,
            readback: 0.4,
            readback_carry: 0.5,
        });
        let (mut q, mut qd) = ([0.0 as Real, 0.0], [0.2 as Real, 0.0]);
        integrate::<Real>(&chain, 0.01, &servo, &mut q, &[1.0, -0.5], &mut qd);
        // Joint 1: rate 0.5·1 + 0.25·0.2 = 0.55, reading 0.4 + 0.1 = 0.5; joint 2: −0.25, −0.2.
        assert!((q[0] - 0.0055).abs() < 1e-7 && (qd[0] - 0.5).abs() < 1e-6, "{q:?} {qd:?}");
        assert!((q[1] + 0.0025).abs() < 1e-7 && (qd[1] + 0.2).abs() < 1e-6, "{q:?} {qd:?}");
        let j = &chain.joints[0];
        assert!(j.is_limited());
        let (mut q, mut qd) = ([j.upper - 0.001, 0.0], [0.0 as Real, 0.0]);
        integrate::<Real>(&chain, 0.01, &servo, &mut q, &[1.0, 0.0], &mut qd);
        assert_eq!(q[0], j.upper);
        assert!((qd[0] - 0.1).abs() < 1e-3, "stopped at the limit after 0.001 rad: {}", qd[0]);
        let (mut q, mut qd) = ([0.3 as Real, 0.0], [0.7 as Real, 0.0]);
        integrate::<Real>(&chain, 0.01, &Actuator::Kinematic, &mut q, &[0.5, 0.0], &mut qd);
        assert_eq!(qd[0], (q[0] - 0.3) / 0.01, "kinematic: the previous reading is not used");
    }
}
