//! Self-collision distances for learned agents (`[env] proximity`): what the environment step
//! observes and rewards against what a fresh test of every pair gives, and what they need.

use std::sync::Arc;

mod common;

use reachrl::backend::{BackendKind, CpuBackend, EnvBackend};
use reachrl::collision::CollisionModel;
use reachrl::env::{Control, EnvParams, Proximity, ProximityParams, Task};
use reachrl::eval::controller::{ControlState, Controller};
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

const NEAR: ProximityParams = ProximityParams { observe: 3, gradient: true, penalty: 2.0, range: 0.1 };

/// Panda and UR5 hybrids with collisions on, pushed by random residuals toward themselves: at
/// every one of 60 steps, each environment's observed distances and gradient, which the step
/// takes from its carried clearances, equal the deployed controller's, which tests every pair
/// from the configuration alone; and the reward differs from the same run's without the
/// penalty by exactly −λ_prox·(1 − d_near[0]).
#[test]
fn the_step_observes_and_rewards_what_a_fresh_test_of_every_pair_gives() {
    for name in ["panda", "ur5"] {
        let robot = load_robot(name).unwrap();
        let cache = tempfile::tempdir().unwrap();
        let spheres = Arc::new(CollisionModel::for_robot(&robot, cache.path()).unwrap().spheres);
        let spec = WorkspaceSpec::for_robot(&robot.config, 4000, 0);
        let ws = Arc::new(Workspace::sample(&robot.chain, &spec, Some(&spheres)));
        let (n, dof) = (40, robot.chain.dof());
        let shaped = EnvParams { collisions: true, proximity: NEAR, ..EnvParams::new(Task::Reach, Control::Hybrid) };
        let plain = EnvParams { proximity: ProximityParams { penalty: 0.0, ..NEAR }, ..shaped };
        let ctrl = Controller::new(robot.chain.clone(), shaped, Some(spheres.clone())).unwrap();
        let env = |p| CpuBackend::new(robot.chain.clone(), p, ws.clone(), n, 3, 2).with_collisions(spheres.clone());
        let (mut with_penalty, mut without) = (env(shaped), env(plain));
        with_penalty.reset();
        without.reset();
        let layout = ctrl.layout;
        let dim = layout.dim();
        let slice = |name: &str| layout.slices().into_iter().find(|s| s.name == name).unwrap();
        let (d_near, grad_d) = (slice("d_near"), slice("grad_d"));
        let rng = reachrl::rng::KeyedRng { seed: 5 };
        let (mut near_seen, mut compared) = (0, 0);
        for step in 0..60u32 {
            // A random direction per environment held for 20 steps.
            let a: Vec<f32> = (0..n * dof).map(|i| 1.2 * rng.normals(i as u32, step / 20, 0)[0]).collect();
            with_penalty.step(&a);
            without.step(&a);
            let (state, obs) = with_penalty.snapshot();
            let (rewards, plain_rewards) = (&with_penalty.outputs().reward, &without.outputs().reward);
            for e in 0..n {
                let col = |v: &[f32], k: usize| (0..k).map(|i| v[i * n + e]).collect::<Vec<_>>();
                let (q, qd, tp, tq) =
                    (col(&state.q, dof), col(&state.qd, dof), col(&state.target_pos, 3), col(&state.target_quat, 4));
                let s = ControlState {
                    q: &q,
                    qd: &qd,
                    target_pos: [tp[0], tp[1], tp[2]],
                    target_quat: [tq[0], tq[1], tq[2], tq[3]],
                };
                let mut mine = vec![0.0; dim];
                ctrl.observe(&s, &mut mine).unwrap();
                let row = &obs[e * dim..(e + 1) * dim];
                for i in d_near.start..grad_d.start + grad_d.len {
                    assert!(
                        (mine[i] - row[i]).abs() < 1e-4,
                        "{name} step {step} env {e} obs[{i}]: {} vs {}",
                        mine[i],
                        row[i]
                    );
                }
                let d0 = row[d_near.start];
                if d0 < 1.0 {
                    near_seen += 1;
                }
                if state.t[e] > 0 {
                    // Not restarted this step: the observation is the rewarded configuration's.
                    let want = -2.0 * (1.0 - d0.clamp(0.0, 1.0));
                    let got = rewards[e] - plain_rewards[e];
                    assert!((got - want).abs() < 1e-4, "{name} step {step} env {e}: reward gap {got} vs {want}");
                    compared += 1;
                }
            }
        }
        eprintln!("{name}: {near_seen} env-steps with a pair within 10 cm, {compared} rewards compared");
        assert!(near_seen > 100 && compared > 1000, "{name}: {near_seen} near, {compared} compared");
    }
}

/// A fresh test of the Panda at a configuration folded onto itself reads a pair within range,
/// with a gradient that matches central differences of the smallest distance.
#[test]
fn the_observed_gradient_matches_finite_differences() {
    let robot = load_robot("panda").unwrap();
    let cache = tempfile::tempdir().unwrap();
    let spheres = CollisionModel::for_robot(&robot, cache.path()).unwrap().spheres;
    let p = ProximityParams { range: 0.3, ..NEAR };
    let mut checked = 0;
    for i in 0..40u32 {
        let q: Vec<f32> = robot
            .chain
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                j.lower + (j.upper - j.lower) * reachrl::rng::unit_f32(reachrl::rng::pcg4d(i, k as u32, 9, 1)[0])
            })
            .collect();
        let at = |q: &[f32]| Proximity::at(&robot.chain, &spheres, &p, q);
        let here = at(&q);
        if here.nearest[0] >= 1.0 || here.nearest[0] <= 0.0 {
            continue;
        }
        let h = 1e-3;
        let mut ok = true;
        for k in 0..q.len() {
            let (mut up, mut down) = (q.clone(), q.clone());
            up[k] += h;
            down[k] -= h;
            let fd = (at(&up).nearest[0] - at(&down).nearest[0]) * p.range / (2.0 * h);
            // The closest sphere pair may switch within the step: skip such configurations.
            ok &= (fd - here.gradient[k]).abs() < 5e-3;
        }
        checked += ok as usize;
    }
    assert!(checked >= 10, "only {checked} configurations matched their finite differences");
}

/// The distances read the sphere model: every backend refuses them without one, naming what
/// would be valid, and so does the deployed controller (their WGSL twin is checked in
/// `tests/gpu_parity.rs`).
#[test]
fn distances_need_a_sphere_model_on_every_backend() {
    let robot = load_robot(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/planar2")).unwrap();
    let params = EnvParams { proximity: NEAR, ..EnvParams::new(Task::Reach, Control::Hybrid) };
    for kind in [BackendKind::Cpu, BackendKind::GpuSoftware, BackendKind::Auto] {
        let err = common::planar_backend(kind, params, false).unwrap_err();
        assert!(err.contains("env.proximity") && err.contains("collision model"), "{kind:?}: {err}");
    }
    assert!(common::planar_backend(BackendKind::Cpu, params, true).unwrap().starts_with("cpu"));
    assert!(Controller::new(robot.chain.clone(), params, None).is_err());
}

/// A training config's `[env] proximity` reaches the environment, and a bad value is refused
/// naming its key.
#[test]
fn the_training_config_sets_and_checks_the_distances() {
    use reachrl::config::TrainConfig;
    let parse = |env: &str| {
        let text = format!("robot = \"panda\"\ntask = \"reach\"\nagent = 3\ncollisions = true\n[env]\n{env}\n");
        TrainConfig::parse(&text, std::path::Path::new("test.toml"))
    };
    let cfg = parse("proximity = { observe = 3, gradient = true, penalty = 2.0, range = 0.1 }").unwrap();
    assert_eq!(cfg.env_params().proximity, NEAR);
    let err = parse("proximity = { observe = 12 }").unwrap_err().to_string();
    assert!(err.contains("env.proximity.observe") && err.contains("0 to 8"), "{err}");
    let err = parse("proximity = { penalty = 1.0, range = -0.1 }").unwrap_err().to_string();
    assert!(err.contains("env.proximity.range"), "{err}");
}
