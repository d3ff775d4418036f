//! The deployed controller (`reachrl::eval::controller`) against the batched environment step:
//! from the state alone it rebuilds every observation entry and the command the step applied.

use std::sync::Arc;

use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::collision::CollisionModel;
use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, DamperParams, EnvParams, Task};
use reachrl::eval::controller::{ControlState, Controller};
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn state_of(
    s: &reachrl::backend::EnvState,
    n: usize,
    dof: usize,
    e: usize,
) -> (Vec<f32>, Vec<f32>, [f32; 3], [f32; 4]) {
    let col = |v: &[f32], k: usize| (0..k).map(|i| v[i * n + e]).collect::<Vec<_>>();
    let tp = col(&s.target_pos, 3);
    let tq = col(&s.target_quat, 4);
    (col(&s.q, dof), col(&s.qd, dof), [tp[0], tp[1], tp[2]], [tq[0], tq[1], tq[2], tq[3]])
}

/// Hybrid Panda agents on Agent 7's base (DLS, joint limits, damper), reach and pose: after a
/// few steps of random residuals, the controller's observation equals the environment's, and
/// the command it gives for the next residual is the velocity the kinematic arm then moves at.
#[test]
fn the_controller_rebuilds_the_observation_and_the_command_of_the_env_step() {
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let spheres = Arc::new(CollisionModel::for_robot(&robot, cache.path()).unwrap().spheres);
    let ws = Arc::new(Workspace::sample(&robot.chain, &WorkspaceSpec::for_robot(&robot.config, 4000, 0), None));
    let (n, dof) = (48, robot.chain.dof());
    for task in [Task::Reach, Task::Pose] {
        let params = EnvParams {
            base: Base::Nullspace(JointLimitParams::default()),
            damper: DamperParams::AGENT7,
            action_bound: 0.8,
            ..EnvParams::new(task, Control::Hybrid)
        };
        let ctrl = Controller::new(robot.chain.clone(), params, Some(spheres.clone())).unwrap();
        let mut env =
            CpuBackend::new(robot.chain.clone(), params, ws.clone(), n, 7, 2).with_collisions(spheres.clone());
        env.reset();
        let rng = reachrl::rng::KeyedRng { seed: 3 };
        let action = |step: u32| -> Vec<f32> {
            (0..n * dof).map(|i| (reachrl::rng::unit_f32(rng.words(i as u32, step, 0)[0]) - 0.5) * 1.5).collect()
        };
        for step in 0..5 {
            env.step(&action(step));
        }
        let (state, obs) = env.snapshot();
        let dim = ctrl.layout.dim();
        let a = action(99);
        let mut commands = Vec::new();
        for e in 0..n {
            let (q, qd, tp, tq) = state_of(&state, n, dof, e);
            let s = ControlState { q: &q, qd: &qd, target_pos: tp, target_quat: tq };
            let mut mine = vec![0.0; dim];
            let qd_pinv = ctrl.observe(&s, &mut mine).unwrap();
            for (i, (x, y)) in mine.iter().zip(&obs[e * dim..(e + 1) * dim]).enumerate() {
                assert!((x - y).abs() < 2e-4 * (1.0 + y.abs()), "{task:?} env {e} obs[{i}]: {x} vs {y}");
            }
            commands.push(ctrl.command(&qd_pinv[..dof], Some(&a[e * dof..(e + 1) * dof])));
        }
        env.step(&a);
        let (after, _) = env.snapshot();
        let mut compared = 0;
        for (e, cmd) in commands.iter().enumerate() {
            if after.t[e] != 6 {
                continue; // ended and restarted
            }
            let (q0, ..) = state_of(&state, n, dof, e);
            let (q1, qd1, ..) = state_of(&after, n, dof, e);
            for (k, j) in robot.chain.joints.iter().enumerate() {
                let free = (q1[k] - j.lower).abs() > 1e-3 && (q1[k] - j.upper).abs() > 1e-3;
                if free {
                    let want = cmd[k].clamp(-j.velocity, j.velocity);
                    assert!((qd1[k] - want).abs() < 2e-4 * (1.0 + want.abs()), "{task:?} env {e} joint {k}");
                    assert!((q1[k] - q0[k] - want * params.dt).abs() < 1e-5);
                    compared += 1;
                }
            }
        }
        assert!(compared > n * dof / 2, "{task:?}: only {compared} joints compared");
        // Without a residual the command is the base velocity within the action bound.
        let (q, qd, tp, tq) = state_of(&state, n, dof, 0);
        let s = ControlState { q: &q, qd: &qd, target_pos: tp, target_quat: tq };
        let mut o = vec![0.0; dim];
        let base = ctrl.observe(&s, &mut o).unwrap();
        let cmd = ctrl.command(&base[..dof], None);
        for k in 0..dof {
            assert_eq!(cmd[k], base[k].clamp(-0.8, 0.8));
        }
    }
}

/// A state of the wrong length names the joints it needs.
#[test]
fn a_state_of_the_wrong_length_is_an_error_naming_the_joints() {
    let robot = load_robot("ur5").unwrap();
    let ctrl = Controller::new(robot.chain.clone(), EnvParams::new(Task::Reach, Control::Hybrid), None).unwrap();
    let q = [0.0; 5];
    let s = ControlState { q: &q, qd: &q, target_pos: [0.3, 0.0, 0.3], target_quat: [0.0, 0.0, 0.0, 1.0] };
    let err = ctrl.observe(&s, &mut vec![0.0; ctrl.layout.dim()]).unwrap_err().to_string();
    assert!(err.contains("6 entries") && err.contains("shoulder_pan_joint"), "{err}");
    let damped = EnvParams { damper: DamperParams::AGENT7, ..EnvParams::new(Task::Reach, Control::Pinv) };
    assert!(Controller::new(robot.chain.clone(), damped, None).is_err());
}
