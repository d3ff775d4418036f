//! The batched CPU environment: determinism, episode bookkeeping, limits, observation layout,
//! and the pseudo-inverse actually reaching targets.

use std::sync::Arc;

use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::env::integrate::integrate;
use reachrl::env::{Actuator, Control, EnvParams, ObsLayout, Task};
use reachrl::rng::KeyedRng;
use reachrl::robot::{load_robot, Chain};
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn setup(robot: &str) -> (Chain, Arc<Workspace>) {
    let r = load_robot(robot).unwrap();
    let z = r.config.z_range();
    let mut spec = WorkspaceSpec::new([z[0] as f32, z[1] as f32]);
    spec.samples = 20_000;
    let ws = Workspace::sample(&r.chain, &spec, None);
    (r.chain, Arc::new(ws))
}

fn run(chain: &Chain, ws: &Arc<Workspace>, params: EnvParams, threads: usize, steps: u32) -> CpuBackend {
    let n = 300;
    let mut env = CpuBackend::new(chain.clone(), params, ws.clone(), n, 42, threads);
    env.reset();
    let rng = KeyedRng { seed: 5 };
    let dof = chain.dof();
    for t in 0..steps {
        let actions: Vec<f32> = (0..n * dof).map(|i| 0.3 * rng.normals(i as u32, t, 0)[0]).collect();
        env.step(&actions);
    }
    env
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let (chain, ws) = setup("panda");
    for task in [Task::Reach, Task::Pose] {
        let mut p = EnvParams::new(task, Control::Hybrid);
        p.episode_len = 50;
        let a = run(&chain, &ws, p, 1, 120);
        let b = run(&chain, &ws, p, 2, 120);
        assert_eq!(a.state(), b.state(), "{task:?}: state differs between 1 and 2 threads");
        assert_eq!(a.outputs(), b.outputs(), "{task:?}: outputs differ between 1 and 2 threads");
    }
}

#[test]
fn episodes_truncate_at_the_time_limit_and_restart() {
    let (chain, ws) = setup("jaco7");
    let mut p = EnvParams::new(Task::Reach, Control::Hybrid);
    p.episode_len = 30;
    let env = run(&chain, &ws, p, 2, 29);
    assert!(env.outputs().truncated.iter().all(|&f| f == 0));
    assert!(env.state().t.iter().all(|&t| t == 29));
    let env = run(&chain, &ws, p, 2, 30);
    let o = env.outputs();
    assert!(o.truncated.iter().all(|&f| f == 1) && o.terminated.iter().all(|&f| f == 0));
    assert!(o.ends.length.iter().all(|&l| l == 30));
    assert!(env.state().t.iter().all(|&t| t == 0), "auto-reset restarts the clock");
    // Returns are sums of rewards in (−∞, 1] per step for reach.
    assert!(o.ends.ret.iter().all(|&r| r <= 30.0 && r.is_finite()));
}

#[test]
fn limits_clamp_and_continuous_joints_wrap() {
    let panda = load_robot("panda").unwrap().chain;
    let mut q: Vec<f32> = panda.joints.iter().map(|j| j.upper).collect();
    let cmd = vec![10.0; 7];
    let mut qd = vec![0.0; 7];
    integrate(&panda, 0.01, &Actuator::Kinematic, &mut q, &cmd, &mut qd);
    assert!(qd.iter().all(|&v| v == 0.0), "a joint held at its limit has zero velocity: {qd:?}");
    let mut q: Vec<f32> = panda.joints.iter().map(|j| 0.5 * (j.lower + j.upper)).collect();
    integrate(&panda, 0.01, &Actuator::Kinematic, &mut q, &cmd, &mut qd);
    for (v, j) in qd.iter().zip(&panda.joints) {
        assert!((v - j.velocity).abs() < 1e-3, "velocity clamped to the limit: {v} vs {}", j.velocity);
    }
    let jaco = load_robot("jaco7").unwrap().chain;
    assert_eq!(format!("{:?}", jaco.joints[0].kind), "Continuous");
    let mut q = vec![3.139, 3.0, 0.0, 3.0, 0.0, 3.0, 0.0];
    let mut qd = vec![0.0; 7];
    integrate(&jaco, 0.01, &Actuator::Kinematic, &mut q, &[0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &mut qd);
    assert!(q[0] < -3.13, "wrapped to −π side: {}", q[0]);
    assert!((qd[0] - 0.6).abs() < 1e-6);
}

#[test]
fn observation_layout_lengths() {
    let n = 7;
    let len = |task, control| ObsLayout::new(n, &EnvParams::new(task, control)).dim();
    assert_eq!(len(Task::Reach, Control::Hybrid), 7 + 7 + 3 + 1 + 7);
    assert_eq!(len(Task::Pose, Control::Hybrid), 7 + 7 + 3 + 1 + 7 + 4);
    assert_eq!(len(Task::Reach, Control::Pure), 7 + 7 + 3 + 1);
    assert_eq!(len(Task::Pose, Control::Pure), 7 + 7 + 3 + 1 + 4);
}

#[test]
fn observation_holds_state_and_errors() {
    let (chain, ws) = setup("ur5");
    let p = EnvParams::new(Task::Pose, Control::Hybrid);
    let mut env = CpuBackend::new(chain.clone(), p, ws.clone(), 4, 1, 1);
    env.reset_to(&[0, 1, 2, 3], &[0, 5, 6, 7]);
    let dim = env.layout().dim();
    let o = env.outputs();
    // Env 0 starts at its own target: zero error, success flag set, identity orientation error.
    let row = &o.obs[..dim];
    assert_eq!(&row[..6], ws.joints(0));
    assert!(row[12..15].iter().all(|v| v.abs() < 1e-5), "{:?}", &row[12..15]);
    assert_eq!(row[15], 1.0);
    assert!((row[dim - 4] - 1.0).abs() < 1e-5, "dq.w = {}", row[dim - 4]);
    let row1 = &o.obs[dim..2 * dim];
    let want = glam::Vec3A::from_array(ws.pos[5]) - glam::Vec3A::from_array(ws.pos[1]);
    assert!((glam::Vec3A::from_slice(&row1[12..15]) - want).length() < 1e-5);
}

#[test]
fn pseudo_inverse_reaches_most_targets() {
    let (chain, ws) = setup("panda");
    let p = EnvParams::new(Task::Reach, Control::Pinv);
    let n = 100;
    let (starts, targets) = reachrl::eval::test_episodes(&ws, n);
    let mut env = CpuBackend::new(chain, p, ws, n, 0, 2);
    let f = reachrl::eval::evaluate(&mut env, &starts, &targets, p.episode_len, |_, _| {});
    let within_5cm = f.distance.iter().filter(|&&d| d < 0.05).count();
    assert!(within_5cm >= 75, "only {within_5cm}/100 within 5 cm");
}

#[test]
fn pseudo_inverse_failures_end_at_joint_limits_and_a_higher_gain_arrives_sooner() {
    let (chain, ws) = setup("panda");
    let n = 200;
    let (starts, targets) = reachrl::eval::test_episodes(&ws, n);
    let breakdown = |gain: f32| {
        let p = EnvParams { gain, ..EnvParams::new(Task::Reach, Control::Pinv) };
        let mut env = CpuBackend::new(chain.clone(), p, ws.clone(), n, 0, 2);
        let f = reachrl::eval::evaluate(&mut env, &starts, &targets, p.episode_len, |_, _| {});
        let successes = f.distance.iter().filter(|&&d| d < 0.05).count();
        let b = reachrl::eval::FailureBreakdown::explain(&chain, &f, Some((&p, &*ws, &targets[..])));
        assert_eq!(b.failures, n - successes);
        assert!(b.arrived >= successes, "{b:?}");
        b
    };
    let (slow, fast) = (breakdown(1.0), breakdown(8.0));
    eprint!("gain 1: {slow}gain 8: {fast}");
    assert!(slow.failures > 0 && 10 * slow.at_limit >= 9 * slow.failures, "{slow:?}");
    // Escaping a trap is a manoeuvre, not a nudge: most escapes first move away from the target,
    // and the median one lasts tens of control steps at full joint speed.
    let escapes = slow.escapes.clone().unwrap();
    assert_eq!(escapes.failures, slow.failures);
    assert!(5 * escapes.moving_away >= 4 * escapes.failures, "{escapes:?}");
    assert!(escapes.steps.unwrap()[1] >= 10, "{escapes:?}");
    assert!(fast.failures < slow.failures, "{fast:?} vs {slow:?}");
    let (s, f) = (slow.mean_arrival_step.unwrap(), fast.mean_arrival_step.unwrap());
    assert!(f < 0.5 * s, "mean arrival step: gain 8 {f}, gain 1 {s}");
}
