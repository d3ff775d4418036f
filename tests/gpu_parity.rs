//! The WGSL environment kernel against the CPU reference: same seed, same actions, same
//! trajectories within a stated tolerance (measured on llvmpipe: |Δq| ≤ 8e-6 rad, |Δobs| ≤ 3e-4,
//! |Δreward| ≤ 1e-5 over 200 steps with resets; asserted: 1e-4, 5e-3, 1e-4). Runs on any adapter; in CI (CI=true) a missing adapter
//! is a failure (CI installs Mesa's software Vulkan driver), elsewhere the test says why it skips.

use std::sync::Arc;

use reachrl::backend::gpu::{AdapterChoice, GpuBackend, GpuContext};
use reachrl::backend::{CpuBackend, EnvBackend};
use reachrl::collision::{CollisionModel, SphereModel};
use reachrl::env::params::{Base, JointLimitParams};
use reachrl::env::{Control, EnvParams, Task};
use reachrl::rng::KeyedRng;
use reachrl::robot::load_robot;
use reachrl::workspace::{Workspace, WorkspaceSpec};

fn context() -> Option<Arc<GpuContext>> {
    match GpuContext::new(AdapterChoice::Any) {
        Ok(c) => {
            reachrl::host::ran_on(true, &format!("GPU parity on adapter {}", c.adapter));
            Some(Arc::new(c))
        }
        Err(e) if std::env::var("CI").is_err() => {
            reachrl::host::ran_on(false, &format!("GPU parity ({e})"));
            None
        }
        Err(e) => panic!("CI must provide a GPU adapter: {e}"),
    }
}

/// 20,000 workspace points of `chain` with end-effector heights in `z`, collision-free under
/// `model` where one is given.
fn workspace(chain: &reachrl::robot::Chain, z: [f32; 2], model: Option<&SphereModel>) -> Arc<Workspace> {
    let mut spec = WorkspaceSpec::new(z);
    spec.samples = 20_000;
    Arc::new(Workspace::sample(chain, &spec, model))
}

/// The robot's stored sphere model.
fn sphere_model(r: &reachrl::robot::Robot) -> Arc<SphereModel> {
    Arc::new(CollisionModel::for_robot(r, std::path::Path::new("/nonexistent")).unwrap().spheres)
}

fn max_abs(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

#[test]
fn gpu_rollout_matches_cpu() {
    let Some(ctx) = context() else { return };
    let limits = Base::Nullspace(JointLimitParams::default());
    for (robot, task, control, base, authors) in [
        ("panda", Task::Reach, Control::Hybrid, Base::Dls, false),
        ("panda", Task::Pose, Control::Hybrid, Base::Dls, false),
        ("jaco7", Task::Pose, Control::Pure, Base::Dls, false),
        ("ur5", Task::Reach, Control::Pinv, Base::Dls, false),
        // Agent 6, and a hybrid agent on its base.
        ("panda", Task::Reach, Control::Pinv, limits, false),
        ("jaco6", Task::Pose, Control::Hybrid, limits, false),
        // The thesis author's action bound (±1 rad/s) and far-error scaling (÷3 beyond 0.5 m),
        // with the servo actuator, positions in the observation and the RPY orientation error.
        ("ur5", Task::Reach, Control::Pinv, Base::Dls, true),
        ("panda", Task::Reach, Control::Hybrid, Base::Dls, true),
        ("jaco6", Task::Pose, Control::Pinv, Base::Dls, true),
    ] {
        let r = load_robot(robot).unwrap();
        let z = r.config.z_range();
        let ws = workspace(&r.chain, [z[0] as f32, z[1] as f32], None);
        let mut p = EnvParams::new(task, control);
        p.episode_len = 60;
        p.base = base;
        if authors {
            (p.action_bound, p.far_error_distance, p.far_error_divisor) = (1.0, 0.5, 3.0);
            p.actuator = reachrl::config::profile::Profile::ThesisCode.actuator(robot);
            p.observe_positions = true;
            p.orientation_error = reachrl::env::params::OrientationError::Rpy;
        }
        // Actions large enough to meet the bound where there is one.
        let scale = if authors { 1.5 } else { 0.2 };
        let n = 64;
        let mut cpu = CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 9, 2);
        let mut gpu = GpuBackend::new(ctx.clone(), &r.chain, p, &ws, None, n, 9);
        let region = ws.region_indices(3);
        cpu.set_reset_points(&region);
        gpu.set_reset_points(&region);
        cpu.reset();
        gpu.reset();
        assert!(max_abs(&cpu.outputs().obs, &gpu.outputs().obs) < 1e-4, "{robot}: reset observations");
        let rng = KeyedRng { seed: 2 };
        let dof = r.chain.dof();
        let (mut worst_q, mut worst_obs, mut worst_r) = (0.0f32, 0.0f32, 0.0f32);
        for t in 0..200 {
            let actions: Vec<f32> = if control == Control::Pinv {
                Vec::new()
            } else {
                (0..n * dof).map(|i| scale * rng.normals(i as u32, t, 0)[0]).collect()
            };
            cpu.step(&actions);
            gpu.step(&actions);
            let (c, g) = (cpu.outputs(), gpu.outputs());
            assert_eq!(c.truncated, g.truncated, "{robot} step {t}: truncation flags");
            assert_eq!(cpu.state().clock, gpu.state().clock);
            worst_q = worst_q.max(max_abs(&cpu.state().q, &gpu.state().q));
            worst_obs = worst_obs.max(max_abs(&c.obs, &g.obs));
            worst_r = worst_r.max(max_abs(&c.reward, &g.reward));
        }
        eprintln!("{robot} {task:?} {control:?} {base:?} author's bound {authors}: max |Δq| {worst_q:.2e} rad, max |Δobs| {worst_obs:.2e}, max |Δreward| {worst_r:.2e}");
        assert!(worst_q < 1e-4, "{robot}: joint positions diverge by {worst_q}");
        assert!(worst_obs < 5e-3, "{robot}: observations diverge by {worst_obs}");
        assert!(worst_r < 1e-4, "{robot}: rewards diverge by {worst_r}");
    }
}

#[test]
fn gpu_collision_aware_steps_match_cpu() {
    let Some(ctx) = context() else { return };
    for robot in ["panda", "ur5"] {
        let r = load_robot(robot).unwrap();
        let model = sphere_model(&r);
        let ws = workspace(&r.chain, [-0.1, 0.9], Some(&model));
        let mut p = EnvParams::new(Task::Reach, Control::Pure);
        p.collisions = true;
        p.episode_len = 100;
        let n = 64;
        let mut cpu = CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 5, 2).with_collisions(model.clone());
        let mut gpu = GpuBackend::new(ctx.clone(), &r.chain, p, &ws, Some(&model), n, 5);
        cpu.reset();
        gpu.reset();
        let rng = KeyedRng { seed: 3 };
        let dof = r.chain.dof();
        let (mut terminations, mut mismatches, mut worst_r) = (0, 0, 0.0f32);
        for t in 0..150 {
            // A fixed random direction per environment at speed: arms sweep into themselves or
            // their limits within a few dozen steps.
            let actions: Vec<f32> = (0..n * dof).map(|i| 2.0 * rng.normals(i as u32, t / 50, 0)[0]).collect();
            cpu.step(&actions);
            gpu.step(&actions);
            let (c, g) = (cpu.outputs(), gpu.outputs());
            terminations += c.terminated.iter().filter(|&&x| x != 0).count();
            mismatches += c.terminated.iter().zip(&g.terminated).filter(|(a, b)| a != b).count();
            if mismatches == 0 {
                worst_r = worst_r.max(max_abs(&c.reward, &g.reward));
            }
        }
        eprintln!(
            "{robot}: {terminations} collision terminations, {mismatches} flag mismatches, max |Δreward| {worst_r:.1e}"
        );
        assert!(terminations > 10, "{robot}: the motion should end episodes in collisions");
        // A contact decided by less than the kernels' rounding could flip one flag.
        assert!(mismatches <= 1, "{robot}: {mismatches} termination flags differ");
        assert!(worst_r < 1e-4, "{robot}: rewards differ by {worst_r}");
    }
}

/// Agent 7 (Agent 6 with the self-collision damper) and agent 3 on its base, collisions on:
/// the WGSL damper corrects the base velocity as the CPU's does, through auto-resets. The damper
/// must act in these episodes (the trajectories without it differ by far more than the backends
/// do).
#[test]
fn gpu_damper_steps_match_cpu() {
    use reachrl::env::DamperParams;
    let Some(ctx) = context() else { return };
    let limits = Base::Nullspace(JointLimitParams::default());
    for (robot, task, control) in [
        ("ur5", Task::Reach, Control::Pinv),
        ("panda", Task::Reach, Control::Hybrid),
        ("jaco6", Task::Pose, Control::Hybrid),
    ] {
        let r = load_robot(robot).unwrap();
        let model = sphere_model(&r);
        let z = r.config.z_range();
        let ws = workspace(&r.chain, [z[0] as f32, z[1] as f32], Some(&model));
        let params = |damper| EnvParams {
            base: limits,
            damper,
            collisions: true,
            episode_len: 60,
            ..EnvParams::new(task, control)
        };
        let n = 64;
        let backends = |damper| {
            let p = params(damper);
            let cpu = CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 7, 2).with_collisions(model.clone());
            let gpu = GpuBackend::new(ctx.clone(), &r.chain, p, &ws, Some(&model), n, 7);
            (cpu, gpu)
        };
        let (mut cpu, mut gpu) = backends(DamperParams::AGENT7);
        let (mut undamped, _) = backends(DamperParams::OFF);
        for b in [&mut cpu as &mut dyn EnvBackend, &mut gpu, &mut undamped] {
            b.reset();
        }
        let rng = KeyedRng { seed: 4 };
        let dof = r.chain.dof();
        let (mut worst_q, mut worst_obs, mut worst_r, mut mismatches, mut effect) = (0.0f32, 0.0f32, 0.0f32, 0, 0.0f32);
        for t in 0..150 {
            let actions: Vec<f32> = if control == Control::Pinv {
                Vec::new()
            } else {
                (0..n * dof).map(|i| 0.5 * rng.normals(i as u32, t / 25, 0)[0]).collect()
            };
            cpu.step(&actions);
            gpu.step(&actions);
            undamped.step(&actions);
            let (c, g) = (cpu.outputs(), gpu.outputs());
            mismatches += c.terminated.iter().zip(&g.terminated).filter(|(a, b)| a != b).count();
            if mismatches == 0 {
                worst_q = worst_q.max(max_abs(&cpu.state().q, &gpu.state().q));
                worst_obs = worst_obs.max(max_abs(&c.obs, &g.obs));
                worst_r = worst_r.max(max_abs(&c.reward, &g.reward));
                effect = effect.max(max_abs(&cpu.state().q, &undamped.state().q));
            }
        }
        eprintln!(
            "{robot} {task:?} {control:?} on Agent 7: max |Δq| {worst_q:.2e} rad, max |Δobs| {worst_obs:.2e}, \
             max |Δreward| {worst_r:.2e}, {mismatches} flag mismatches; the damper moves q by up to {effect:.2e}"
        );
        assert!(effect > 1e-2, "{robot}: the damper should act in these episodes ({effect})");
        assert!(mismatches <= 1, "{robot}: {mismatches} termination flags differ");
        assert!(worst_q < 1e-3, "{robot}: joint positions diverge by {worst_q}");
        assert!(worst_obs < 5e-3, "{robot}: observations diverge by {worst_obs}");
        assert!(worst_r < 1e-3, "{robot}: rewards diverge by {worst_r}");
    }
}

/// Hybrids observing their self-collision distances (`[env] proximity`: the 3 smallest, the
/// smallest's gradient, the distance-shaped penalty), collisions on, driven toward themselves,
/// alone and on Agent 7's base: the WGSL step observes and rewards what the CPU's does.
#[test]
fn gpu_distance_observations_match_cpu() {
    use reachrl::env::{DamperParams, ProximityParams};
    let Some(ctx) = context() else { return };
    let near = ProximityParams { observe: 3, gradient: true, penalty: 2.0, range: 0.1 };
    let limits = Base::Nullspace(JointLimitParams::default());
    for (robot, base, damper) in [("panda", Base::Dls, DamperParams::OFF), ("ur5", limits, DamperParams::AGENT7)] {
        let r = load_robot(robot).unwrap();
        let model = sphere_model(&r);
        let ws = workspace(&r.chain, [-0.1, 0.9], Some(&model));
        let p = EnvParams {
            base,
            damper,
            proximity: near,
            collisions: true,
            episode_len: 60,
            ..EnvParams::new(Task::Reach, Control::Hybrid)
        };
        let n = 64;
        let mut cpu = CpuBackend::new(r.chain.clone(), p, ws.clone(), n, 5, 2).with_collisions(model.clone());
        let mut gpu = GpuBackend::new(ctx.clone(), &r.chain, p, &ws, Some(&model), n, 5);
        cpu.reset();
        gpu.reset();
        let layout = reachrl::env::ObsLayout::new(r.chain.dof(), &p);
        let d_near = layout.slices().into_iter().find(|s| s.name == "d_near").unwrap();
        let rng = KeyedRng { seed: 6 };
        let dof = r.chain.dof();
        let (mut worst_obs, mut worst_r, mut mismatches, mut closest) = (0.0f32, 0.0f32, 0, 1.0f32);
        for t in 0..120 {
            let actions: Vec<f32> = (0..n * dof).map(|i| 1.5 * rng.normals(i as u32, t / 30, 0)[0]).collect();
            cpu.step(&actions);
            gpu.step(&actions);
            let (c, g) = (cpu.outputs(), gpu.outputs());
            mismatches += c.terminated.iter().zip(&g.terminated).filter(|(a, b)| a != b).count();
            if mismatches == 0 {
                worst_obs = worst_obs.max(max_abs(&c.obs, &g.obs));
                worst_r = worst_r.max(max_abs(&c.reward, &g.reward));
                closest = c.obs.chunks(layout.dim()).map(|row| row[d_near.start]).fold(closest, f32::min);
            }
        }
        eprintln!(
            "{robot} with distances: max |Δobs| {worst_obs:.2e}, max |Δreward| {worst_r:.2e}, {mismatches} flag \
             mismatches; smallest observed d/R {closest:.3}"
        );
        assert!(closest < 0.5, "{robot}: the episodes should come near contact ({closest})");
        assert!(mismatches <= 1, "{robot}: {mismatches} termination flags differ");
        assert!(worst_obs < 5e-3, "{robot}: observations diverge by {worst_obs}");
        assert!(worst_r < 1e-3, "{robot}: rewards diverge by {worst_r}");
    }
}

#[test]
fn gpu_ik_matches_cpu() {
    use reachrl::ik::{ik_params, solve, IkOptions, IkTarget};
    let Some(ctx) = context() else { return };
    let r = load_robot("jaco7").unwrap();
    let ws = workspace(&r.chain, [-0.1, 0.9], None);
    let n = 128;
    let targets: Vec<IkTarget> =
        (0..n).map(|i| IkTarget { pos: ws.pos[i * 13], quat: Some(ws.quat[i * 13]) }).collect();
    let starts: Vec<f32> = (0..n).flat_map(|i| ws.joints(i * 13 + 5).to_vec()).collect();
    let opts = IkOptions::default();
    let params = ik_params(true, &opts);
    let mut cpu = CpuBackend::new(r.chain.clone(), params, ws.clone(), n, 0, 2);
    let mut gpu = GpuBackend::new(ctx, &r.chain, params, &ws, None, n, 0);
    let a = solve(&mut cpu, &r.chain, &starts, &targets, &opts);
    let b = solve(&mut gpu, &r.chain, &starts, &targets, &opts);
    let agree = a.iter().zip(&b).filter(|(x, y)| x.success == y.success).count();
    assert!(agree >= n - 2, "success flags agree on {agree}/{n}");
    for (x, y) in a.iter().zip(&b) {
        if x.success && y.success {
            assert!(x.pos_err < opts.tol_pos && y.pos_err < opts.tol_pos);
        }
    }
}

#[test]
fn lockstep_gpu_rollout_matches_the_cpu_rollout() {
    use reachrl::config::TrainConfig;
    use reachrl::train::Trainer;
    if context().is_none() {
        return;
    }
    let runs = tempfile::tempdir().unwrap();
    let cache = runs.path().join("cache");
    let mut buffers = Vec::new();
    for backend in ["cpu", "gpu-software"] {
        // Panda pose, hybrid: every observation part, the 6×n DLS and the truncation bootstrap.
        // The policy kernel computes in fp32, so the CPU side does too (bf16 is the default
        // where AMX tiles are).
        let text = format!(
            "name = \"{backend}\"\nrobot = \"panda\"\ntask = \"pose\"\nagent = 3\nthreads = 2\nbackend = \"{backend}\"\nprecision = \"fp32\"\n[env]\nepisode_len = 30\n[ppo]\nn_envs = 16\nn_steps = 80\nbatch_size = 200\nepochs = 1\n[workspace]\nsamples = 5000\n"
        );
        let cfg = TrainConfig::parse(&text, std::path::Path::new("gpu.toml")).unwrap();
        let mut t = Trainer::create(cfg, runs.path(), Some(&cache)).unwrap();
        buffers.push(t.sample_rollout().clone());
    }
    let (c, g) = (&buffers[0], &buffers[1]);
    assert_eq!(c.dones, g.dones, "episode ends");
    let d = |a: &[f32], b: &[f32]| max_abs(a, b);
    let (obs, act, logp, val, rew) = (
        d(&c.obs, &g.obs),
        d(&c.actions, &g.actions),
        d(&c.log_probs, &g.log_probs),
        d(&c.values, &g.values),
        d(&c.rewards, &g.rewards),
    );
    eprintln!("rollout CPU vs GPU: |Δobs| {obs:.1e}, |Δaction| {act:.1e}, |Δlog π| {logp:.1e}, |Δvalue| {val:.1e}, |Δreward| {rew:.1e}");
    // Measured on llvmpipe: 3.3e-4, 4.5e-6, 1.9e-6, 1.5e-5, 1.3e-5.
    assert!(obs < 5e-3 && act < 1e-4 && logp < 1e-4 && val < 1e-3 && rew < 1e-4);
}

#[test]
fn gpu_collision_test_matches_cpu() {
    use reachrl::backend::gpu::collision::min_distances;
    use reachrl::collision::spheres::min_distance;
    let Some(ctx) = context() else { return };
    for name in ["panda", "jaco6"] {
        let robot = load_robot(name).unwrap();
        let chain = &robot.chain;
        // The shipped model (fitted to the upstream meshes).
        let model = CollisionModel::for_robot(&robot, std::path::Path::new("/nonexistent")).unwrap().spheres;
        assert!(!model.pairs.is_empty());
        let rng = KeyedRng { seed: 4 };
        let qs: Vec<f32> =
            (0..2000u32).flat_map(|i| reachrl::robot::draw_joints(chain, &rng, i)[..chain.dof()].to_vec()).collect();
        let gpu = min_distances(&ctx, chain, &model, &qs);
        let mut worst = 0.0f32;
        let mut colliding = 0;
        for (i, g) in gpu.iter().enumerate() {
            let c = min_distance(chain, &model, &qs[i * chain.dof()..(i + 1) * chain.dof()]);
            worst = worst.max((c - g).abs());
            colliding += (c < 0.0) as usize;
            assert!((c < 0.0) == (*g < 0.0) || c.abs() < 1e-5, "{name}: configuration {i}: CPU {c}, GPU {g}");
        }
        eprintln!("{name}: {colliding}/2000 configurations collide; max |Δdistance| {worst:.1e} m");
        assert!(colliding > 0 && colliding < 2000, "the model should both collide and not");
        assert!(worst < 1e-4, "{name}: distances differ by {worst}");
    }
}

#[test]
fn gpu_pair_distances_match_cpu() {
    use reachrl::backend::gpu::collision::pair_distances;
    use reachrl::collision::distance::{batch_pair_distances, PAIR_DISTANCE_FLOATS};
    let Some(ctx) = context() else { return };
    for name in ["panda", "jaco6", "ur5"] {
        let robot = load_robot(name).unwrap();
        let chain = &robot.chain;
        let model = CollisionModel::for_robot(&robot, std::path::Path::new("/nonexistent")).unwrap().spheres;
        let rng = KeyedRng { seed: 6 };
        let qs: Vec<f32> =
            (0..500u32).flat_map(|i| reachrl::robot::draw_joints(chain, &rng, i)[..chain.dof()].to_vec()).collect();
        let (gpu, cpu) = (pair_distances(&ctx, chain, &model, &qs), batch_pair_distances(chain, &model, &qs));
        assert_eq!(gpu.len(), cpu.len());
        let (mut worst_d, mut worst_w, mut ties) = (0.0f32, 0.0f32, 0);
        for (g, c) in gpu.chunks(PAIR_DISTANCE_FLOATS).zip(cpu.chunks(PAIR_DISTANCE_FLOATS)) {
            worst_d = worst_d.max((g[0] - c[0]).abs());
            let w = max_abs(&g[1..], &c[1..]);
            // Two sphere pairs at the same distance within rounding: either witness is right.
            if w > 1e-4 {
                ties += 1;
            } else {
                worst_w = worst_w.max(w);
            }
        }
        let pairs = cpu.len() / PAIR_DISTANCE_FLOATS;
        eprintln!(
            "{name}: {pairs} pair distances, max |Δd| {worst_d:.1e} m, max |Δwitness| {worst_w:.1e} m, {ties} ties"
        );
        assert!(worst_d < 1e-4, "{name}: distances differ by {worst_d}");
        assert!(ties * 1000 <= pairs, "{name}: {ties} of {pairs} witnesses differ");
    }
}
