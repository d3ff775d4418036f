//! The CPU step at the vector width against the scalar reference. Every SIMD kernel this
//! processor has (AVX-512: 16 lanes, AVX2: 8) steps random batches of every shipped robot and
//! planar2, both tasks, from the same states as the scalar kernel, with batch sizes that leave a
//! partial block; the scalar kernel itself is checked against the per-environment functions.
//!
//! Integration, clamps, resets and episode bookkeeping use the same IEEE operations at every
//! width, so configurations, velocities and flags agree exactly; FK, Jacobian, DLS, rotation
//! errors and rewards differ by f32 rounding (fused multiply-adds, polynomial sin/cos/exp/atan2).
//! Measured over these batches (AVX-512 and AVX2 agree with each other bit for bit): |Δdx|,
//! |Δdq| ≤ 2.4e-7, |Δqd_pinv| ≤ 8e-5·(1 + |qd_pinv|) (the damped solve amplifies rounding by up
//! to its condition number), |Δreward| ≤ 1e-6; asserted: 2e-6, 5e-4, 1e-5.

use std::sync::Arc;

use reachrl::backend::cpu::{measure_batch, Kernel};
use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::collision::CollisionModel;
use reachrl::env::integrate::{command, integrate};
use reachrl::env::observation::MAX_OBS_DIM;
use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::reward::reward;
use reachrl::env::{measure, Actuator, Control, EnvParams, ObsLayout, Proximity, ServoModel, Task};
use reachrl::math::{Quat, Vec3};
use reachrl::rng::KeyedRng;
use reachrl::robot::{load_robot, Robot};
use reachrl::workspace::{Workspace, WorkspaceSpec};

/// The shipped robots and planar2, each with a sampled workspace.
fn robots() -> Vec<(Robot, Arc<Workspace>)> {
    let planar2 = format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"));
    ["panda", "jaco7", "jaco6", "ur5", planar2.as_str()]
        .into_iter()
        .map(|name| {
            let r = load_robot(name).unwrap();
            let z = r.config.z_range();
            let mut spec = WorkspaceSpec::new([z[0] as f32, z[1] as f32]);
            spec.samples = 5_000;
            let ws = Arc::new(Workspace::sample(&r.chain, &spec, None));
            (r, ws)
        })
        .collect()
}

/// The SIMD kernels to check here (none on a processor without AVX2: only the scalar one runs).
fn simd_kernels() -> Vec<Kernel> {
    let k: Vec<Kernel> = Kernel::all_available().into_iter().filter(|&k| k != Kernel::Scalar).collect();
    for kernel in Kernel::ALL {
        reachrl::host::ran_on(k.contains(kernel), &format!("SIMD env kernel {}", kernel.name()));
    }
    k
}

/// Actions of env `e` at step `t` that do not depend on the batch size.
fn actions(rng: &KeyedRng, n: usize, dof: usize, t: u32) -> Vec<f32> {
    (0..n * dof).map(|i| 0.5 * rng.normals(i as u32, t, 0)[0]).collect()
}

fn max_abs(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

/// The largest differences seen: kinematic errors in the observation (dx, dq; absolute), DLS
/// velocities (relative to 1 + |qd_pinv|) and rewards.
#[derive(Clone, Copy, Debug, Default)]
struct Worst {
    errors: f32,
    pinv: f32,
    reward: f32,
}

impl std::fmt::Display for Worst {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "|Δdx, Δdq| {:.1e}, |Δqd_pinv|/(1+|qd_pinv|) {:.1e}, |Δreward| {:.1e}",
            self.errors, self.pinv, self.reward
        )
    }
}

impl Worst {
    fn max(self, o: Worst) -> Worst {
        Worst { errors: self.errors.max(o.errors), pinv: self.pinv.max(o.pinv), reward: self.reward.max(o.reward) }
    }

    /// Compares two observation rows of `layout`, asserting that q, qd and the success flag agree
    /// exactly.
    fn rows(self, layout: ObsLayout, a: &[f32], b: &[f32], what: &str) -> Worst {
        let n = layout.dof;
        assert_eq!(a[..2 * n], b[..2 * n], "{what}: q, qd");
        assert_eq!(a[2 * n + 3], b[2 * n + 3], "{what}: success flag");
        let pinv = a[2 * n + 4..3 * n + 4].iter().zip(&b[2 * n + 4..3 * n + 4]);
        Worst {
            errors: self
                .errors
                .max(max_abs(&a[2 * n..2 * n + 3], &b[2 * n..2 * n + 3]))
                .max(max_abs(&a[3 * n + 4..], &b[3 * n + 4..])),
            pinv: pinv.fold(self.pinv, |w, (x, y)| w.max((x - y).abs() / (1.0 + x.abs()))),
            reward: self.reward,
        }
    }
}

/// Steps `simd` and `scalar` from the same state `steps` times (hybrid control: the observation
/// holds qd_pinv); returns the largest differences after asserting what must agree exactly.
fn compare_steps(scalar: &mut CpuBackend, simd: &mut CpuBackend, dof: usize, steps: u32, what: &str) -> Worst {
    let rng = KeyedRng { seed: 11 };
    let (n, layout, dim) = (scalar.n_envs(), scalar.layout(), scalar.layout().dim());
    let mut worst = Worst::default();
    for t in 0..steps {
        let (state, o) = scalar.snapshot();
        simd.restore(state, o);
        let a = actions(&rng, n, dof, t);
        scalar.step(&a);
        simd.step(&a);
        let what = format!("{what} step {t}");
        let (s, v) = (scalar.state(), simd.state());
        assert_eq!((&s.q, &s.qd), (&v.q, &v.qd), "{what}: configurations");
        assert_eq!((&s.t, &s.clock), (&v.t, &v.clock), "{what}: clocks");
        assert_eq!((&s.target_pos, &s.target_quat), (&v.target_pos, &v.target_quat), "{what}: targets");
        let (so, vo) = (scalar.outputs(), simd.outputs());
        assert_eq!((&so.terminated, &so.truncated), (&vo.terminated, &vo.truncated), "{what}: flags");
        worst.reward = worst.reward.max(max_abs(&so.reward, &vo.reward));
        for e in 0..n {
            let row = |x: &[f32]| x[e * dim..(e + 1) * dim].to_vec();
            worst = worst.rows(layout, &row(&so.obs), &row(&vo.obs), &what);
            if so.truncated[e] != 0 {
                assert_eq!(so.ends.length[e], vo.ends.length[e]);
                worst = worst.rows(layout, &row(&so.ends.obs), &row(&vo.ends.obs), &what);
                worst.reward = worst.reward.max((so.ends.ret[e] - vo.ends.ret[e]).abs() / so.ends.length[e] as f32);
            }
        }
    }
    worst
}

#[test]
fn simd_steps_match_the_scalar_kernel() {
    let kernels = simd_kernels();
    let mut worst = Worst::default();
    for (r, ws) in robots() {
        let dof = r.chain.dof();
        // Agent 6's base as well as plain DLS; the servo model with positions observed.
        let bases = [Base::Dls, Base::Nullspace(JointLimitParams::default())];
        let cases = [Task::Reach, Task::Pose].into_iter().flat_map(|t| bases.map(|b| (t, b, false)));
        for (task, base, servo) in cases.chain([(Task::Reach, Base::Dls, true), (Task::Pose, Base::Dls, true)]) {
            let mut p = EnvParams::new(task, Control::Hybrid);
            p.episode_len = 20;
            p.base = base;
            if servo {
                p.actuator = Actuator::Servo(ServoModel {
                    displacement: 0.6,
                    displacement_carry: 0.6,
                    readback: 0.26,
                    readback_carry: 0.56,
                });
                p.observe_positions = true;
                p.orientation_error = reachrl::env::params::OrientationError::Rpy;
            }
            // 37 = 2·16 + 5 = 4·8 + 5: a partial block at either width; 1: a lone environment.
            for n in [37, 1] {
                for &kernel in &kernels {
                    let base = if base == Base::Dls { "dls" } else { "nullspace" };
                    let arm = if servo { " servo" } else { "" };
                    let what = format!("{} {task:?} {base}{arm} {n} envs {}", r.chain.name, kernel.name());
                    let new = |k| CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 3, 2).with_kernel(k);
                    let (mut scalar, mut simd) = (new(Kernel::Scalar), new(kernel));
                    scalar.reset();
                    let w = compare_steps(&mut scalar, &mut simd, dof, 45, &what);
                    eprintln!("{what}: {w}");
                    worst = worst.max(w);
                }
            }
        }
    }
    eprintln!("worst: {worst}");
    assert!(worst.errors < 2e-6 && worst.pinv < 5e-4 && worst.reward < 1e-5, "{worst}");
}

#[test]
fn simd_collision_aware_steps_match_the_scalar_kernel() {
    for robot in ["panda", "ur5"] {
        let r = load_robot(robot).unwrap();
        let model = Arc::new(CollisionModel::for_robot(&r, std::path::Path::new("/nonexistent")).unwrap().spheres);
        let mut spec = WorkspaceSpec::new([-0.1, 0.9]);
        spec.samples = 5_000;
        let ws = Arc::new(Workspace::sample(&r.chain, &spec, Some(&model)));
        let mut p = EnvParams::new(Task::Reach, Control::Pure);
        p.collisions = true;
        for &kernel in &simd_kernels() {
            let new = |k| {
                CpuBackend::new(r.chain.clone(), p, ws.clone(), 37, 5, 2).with_kernel(k).with_collisions(model.clone())
            };
            let (mut scalar, mut simd) = (new(Kernel::Scalar), new(kernel));
            scalar.reset();
            let rng = KeyedRng { seed: 3 };
            let (dof, mut terminations) = (r.chain.dof(), 0);
            for t in 0..100 {
                let (state, o) = scalar.snapshot();
                simd.restore(state, o);
                // A fixed random direction per environment at speed: arms sweep into themselves.
                let a: Vec<f32> = (0..37 * dof).map(|i| 2.0 * rng.normals(i as u32, t / 50, 0)[0]).collect();
                scalar.step(&a);
                simd.step(&a);
                let (so, vo) = (scalar.outputs(), simd.outputs());
                assert_eq!(so.terminated, vo.terminated, "{robot} {}: step {t}", kernel.name());
                assert!(max_abs(&so.reward, &vo.reward) < 1e-4, "{robot} {}: step {t}", kernel.name());
                terminations += so.terminated.iter().filter(|&&x| x != 0).count();
            }
            assert!(terminations > 5, "{robot}: the motion should end episodes in collisions");
        }
    }
}

#[test]
fn a_partial_block_computes_what_a_full_block_does() {
    let (r, ws) = robots().swap_remove(0);
    let dof = r.chain.dof();
    let p = EnvParams::new(Task::Pose, Control::Hybrid);
    let rng = KeyedRng { seed: 7 };
    let run = |n: usize| {
        let mut env = CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 1, 1);
        env.reset();
        for t in 0..30 {
            // Env e's action rows are the same whatever n.
            let a: Vec<f32> = (0..n * dof).map(|i| rng.normals(i as u32, t, 0)[0]).collect();
            env.step(&a);
        }
        env
    };
    let full = run(48);
    for n in [1, 5, 37] {
        let part = run(n);
        let (a, b) = (part.state(), full.state());
        for e in 0..n {
            let joints = |x: &[f32], m: usize| (0..dof).map(|k| x[k * m + e]).collect::<Vec<_>>();
            assert_eq!(joints(&a.qd_pinv, n), joints(&b.qd_pinv, 48), "env {e} of {n}: DLS velocity");
            assert_eq!(joints(&a.q, n), joints(&b.q, 48), "env {e} of {n}: configuration");
        }
        let dim = part.layout().dim();
        assert_eq!(part.outputs().obs[..n * dim], full.outputs().obs[..n * dim], "{n} envs: observations");
    }
}

/// The scalar kernel's step is the per-environment functions, for the kinematic arm and for
/// the servo model with positions in the observation (two steps, so that the servo's memory of
/// the previous reading counts).
#[test]
fn the_scalar_kernel_is_the_per_environment_functions() {
    let servo =
        Actuator::Servo(ServoModel { displacement: 0.68, displacement_carry: 0.4, readback: 0.4, readback_carry: 0.1 });
    for (r, ws) in robots() {
        let (chain, dof) = (&r.chain, r.chain.dof());
        for task in [Task::Reach, Task::Pose] {
            let kinematic = EnvParams::new(task, Control::Hybrid);
            let rpy = reachrl::env::params::OrientationError::Rpy;
            let authors = EnvParams { actuator: servo, observe_positions: true, orientation_error: rpy, ..kinematic };
            for p in [kinematic, authors] {
                let n = 9;
                let mut env = CpuBackend::new(chain.clone(), p, ws.clone(), n, 2, 1).with_kernel(Kernel::Scalar);
                env.reset();
                for step in 0..2 {
                    let a = actions(&KeyedRng { seed: 4 }, n, dof, step);
                    let before = env.state().clone();
                    env.step(&a);
                    let (s, o, dim) = (env.state(), env.outputs(), env.layout().dim());
                    for e in 0..n {
                        let get = |x: &[f32], rows: usize| (0..rows).map(|k| x[k * n + e]).collect::<Vec<_>>();
                        let (mut q, qd_pinv) = (get(&before.q, dof), get(&before.qd_pinv, dof));
                        let cmd = command(&p, &qd_pinv, &a[e * dof..(e + 1) * dof], dof);
                        let mut qd = get(&before.qd, dof);
                        integrate(chain, p.dt, &p.actuator, &mut q, &cmd[..dof], &mut qd);
                        let (tp, tq) = (get(&before.target_pos, 3), get(&before.target_quat, 4));
                        let m = measure(chain, &p, &q, Vec3::from_slice(&tp), Quat::from_slice(&tq));
                        let speed = qd.iter().map(|x| x * x).sum::<f32>().sqrt();
                        let rew = reward(&p, m.dx.length(), speed, m.beta, false, &Proximity::far()).total();
                        let mut row = [0.0; MAX_OBS_DIM];
                        env.layout().write(&q, &qd, &m, &Proximity::far(), p.success_radius, &mut row[..dim]);
                        let at = format!("{} {task:?} {:?} step {step} env {e}", chain.name, p.actuator);
                        assert_eq!(o.reward[e], rew, "{at}: reward");
                        assert_eq!(o.obs[e * dim..(e + 1) * dim], row[..dim], "{at}: observation");
                        assert_eq!(get(&s.qd_pinv, dof), m.qd_pinv[..dof], "{at}: DLS velocity");
                        assert_eq!(get(&s.qd, dof), qd, "{at}: velocity read back");
                        if p.observe_positions {
                            let x_ee = &row[dim - 6..dim - 3];
                            assert_eq!(x_ee, m.ee_pos.to_array(), "{at}: x_ee");
                            let x_target = &row[dim - 3..dim];
                            for k in 0..3 {
                                assert!((x_target[k] - tp[k]).abs() < 1e-6, "{at}: x_target {x_target:?} vs {tp:?}");
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn batched_kinematics_match_measure() {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let mut worst = 0.0f32;
    for (r, ws) in robots() {
        let (chain, dof, n) = (&r.chain, r.chain.dof(), 37);
        let soa =
            |rows: usize, f: &dyn Fn(usize, usize) -> f32| (0..rows * n).map(|i| f(i / n, i % n)).collect::<Vec<f32>>();
        let q = soa(dof, &|k, e| ws.joints(e * 13 % ws.len())[k]);
        let tp = soa(3, &|k, e| ws.pos[e * 17 % ws.len()][k]);
        let tq = soa(4, &|k, e| ws.quat[e * 17 % ws.len()][k]);
        for task in [Task::Reach, Task::Pose] {
            let p = EnvParams::new(task, Control::Hybrid);
            let column = |x: &[f32], rows: usize, e: usize| (0..rows).map(|k| x[k * n + e]).collect::<Vec<_>>();
            for &kernel in Kernel::all_available().iter() {
                let mut qd = vec![0.0; dof * n];
                measure_batch(kernel, &pool, chain, &p, &q, &tp, &tq, &mut qd);
                for e in 0..n {
                    let (tpe, tqe) = (column(&tp, 3, e), column(&tq, 4, e));
                    let m = measure(chain, &p, &column(&q, dof, e), Vec3::from_slice(&tpe), Quat::from_slice(&tqe));
                    let d = max_abs(&column(&qd, dof, e), &m.qd_pinv[..dof]);
                    if kernel == Kernel::Scalar {
                        assert_eq!(d, 0.0, "the scalar kernel is measure itself");
                    }
                    worst = worst.max(d);
                }
            }
        }
    }
    eprintln!("worst |Δqd_pinv| {worst:.1e}");
    assert!(worst < 5e-4, "|Δqd_pinv| {worst}");
}
