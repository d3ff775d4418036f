//! Throughput measurements printed by `reachrl bench` (criterion benches in `benches/` time the
//! same code paths).

use std::sync::Arc;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::backend::cpu::{measure_batch, Kernel};
use crate::backend::{make_backend, BackendSpec, CpuBackend, EnvBackend};
use crate::collision::spheres::{collides, SphereModel};
use crate::env::{Control, EnvParams, Task};
use crate::policy::matmul::Precision;
use crate::robot::Chain;
use crate::workspace::Workspace;

/// One measured cell.
#[derive(Clone, Debug, Serialize)]
pub struct Throughput {
    /// What was measured ("fk+jacobian+dls" or "env step").
    pub what: String,
    /// Task.
    pub task: Task,
    /// Environments.
    pub n_envs: usize,
    /// Worker threads.
    pub threads: usize,
    /// Environment-steps per second.
    pub steps_per_s: f64,
    /// Nanoseconds per environment-step (wall time × threads / steps: CPU cost per step).
    pub ns_per_step_per_thread: f64,
}

fn finish(what: &str, task: Task, n_envs: usize, threads: usize, steps: u64, elapsed: Duration) -> Throughput {
    let s = elapsed.as_secs_f64();
    Throughput {
        what: what.to_owned(),
        task,
        n_envs,
        threads,
        steps_per_s: steps as f64 / s,
        ns_per_step_per_thread: s * 1e9 * threads as f64 / steps as f64,
    }
}

/// Repeats `f` (which performs `per_call` env-steps) for at least `min_time`, after one warm-up.
fn time_loop(min_time: Duration, per_call: u64, f: impl FnMut()) -> (u64, Duration) {
    time_calls(min_time, 0, per_call, f)
}

/// [`time_loop`] over at least `min_calls` calls too.
fn time_calls(min_time: Duration, min_calls: u64, per_call: u64, mut f: impl FnMut()) -> (u64, Duration) {
    f();
    let start = Instant::now();
    let mut steps = 0;
    while start.elapsed() < min_time || steps < min_calls * per_call {
        f();
        steps += per_call;
    }
    (steps, start.elapsed())
}

/// FK + Jacobian + DLS alone, for `n_envs` configurations and targets from the workspace, batched
/// at the processor's vector width like the env step.
pub fn kinematics_throughput(
    chain: &Chain,
    ws: &Workspace,
    task: Task,
    n_envs: usize,
    threads: usize,
    min_time: Duration,
) -> Throughput {
    let params = EnvParams::new(task, Control::Hybrid);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let (dof, n) = (chain.dof(), n_envs);
    let pick = |e: usize| e * 7919 % ws.len();
    let (mut q, mut target_pos, mut target_quat) = (vec![0.0; dof * n], vec![0.0; 3 * n], vec![0.0; 4 * n]);
    for e in 0..n {
        let (i, t) = (pick(e), pick(e + 1));
        ws.joints(i).iter().enumerate().for_each(|(k, &x)| q[k * n + e] = x);
        ws.pos[t].iter().enumerate().for_each(|(k, &x)| target_pos[k * n + e] = x);
        ws.quat[t].iter().enumerate().for_each(|(k, &x)| target_quat[k * n + e] = x);
    }
    let mut qd_pinv = vec![0.0; dof * n];
    let kernel = Kernel::detect();
    let (steps, elapsed) = time_loop(min_time, n as u64, || {
        measure_batch(kernel, &pool, chain, &params, &q, &target_pos, &target_quat, &mut qd_pinv);
        std::hint::black_box(&qd_pinv);
    });
    finish("fk+jacobian+dls", task, n_envs, threads, steps, elapsed)
}

/// The whole batched env step (hybrid control, zero corrective action: no policy); with a
/// collision model, the collision-aware task (test, penalty, termination). Timed over whole
/// episodes from a reset, as training steps them: a step's cost depends on the episode's phase
/// (an arm still moving toward its target tests its pairs more often than one holding there).
pub fn env_step_throughput(
    chain: &Chain,
    ws: &Arc<Workspace>,
    task: Task,
    n_envs: usize,
    threads: usize,
    min_time: Duration,
    collision: Option<Arc<SphereModel>>,
) -> Throughput {
    let mut params = EnvParams::new(task, Control::Hybrid);
    params.collisions = collision.is_some();
    let env = CpuBackend::new(chain.clone(), params, ws.clone(), n_envs, 0, threads);
    let mut env = match collision {
        Some(m) => env.with_collisions(m),
        None => env,
    };
    env.reset();
    let actions = vec![0.0; n_envs * chain.dof()];
    let (steps, elapsed) = time_calls(min_time, params.episode_len as u64, n_envs as u64, || env.step(&actions));
    let what = if params.collisions { "env step + collisions" } else { "env step" };
    finish(what, task, n_envs, threads, steps, elapsed)
}

/// The self-collision test alone (link frames and sphere test) at `n_envs` workspace
/// configurations.
pub fn collision_throughput(
    chain: &Chain,
    model: &SphereModel,
    ws: &Workspace,
    n_envs: usize,
    threads: usize,
    min_time: Duration,
) -> Throughput {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let (steps, elapsed) = time_loop(min_time, n_envs as u64, || {
        pool.install(|| {
            (0..n_envs).into_par_iter().with_min_len(64).for_each(|e| {
                std::hint::black_box(collides(chain, model, ws.joints(e * 7919 % ws.len())));
            })
        })
    });
    finish("collision test", Task::Reach, n_envs, threads, steps, elapsed)
}

/// The GPU environment kernel alone: `steps` control steps per submission, no readback between
/// (zero corrective action: no policy); the clock includes one final wait for the device.
pub fn gpu_env_step_throughput(
    ctx: std::sync::Arc<crate::backend::gpu::GpuContext>,
    chain: &Chain,
    ws: &Workspace,
    task: Task,
    n_envs: usize,
    min_time: Duration,
) -> Throughput {
    use crate::backend::gpu::GpuBackend;
    let params = EnvParams::new(task, Control::Hybrid);
    let mut env = GpuBackend::new(ctx, chain, params, ws, None, n_envs, 0);
    eprintln!("gpu {task:?} {n_envs} envs: {} bytes of device memory per environment", env.bytes_per_env());
    env.reset();
    let batch = 50u32;
    let (steps, elapsed) = time_loop(min_time, n_envs as u64 * batch as u64, || env.run_steps(batch));
    finish("env step (gpu kernel)", task, n_envs, 1, steps, elapsed)
}

/// A synthetic rollout of `n_envs × n_steps` samples with Panda reach (hybrid) observation and
/// action sizes, and everything the PPO update needs, built once so that only the update is timed.
pub struct UpdateBench {
    buf: crate::ppo::RolloutBuffer,
    ac: crate::policy::ActorCritic,
    adam: crate::policy::Adam,
    updater: crate::ppo::Updater,
    rng: crate::rng::KeyedRng,
    pool: rayon::ThreadPool,
    /// The operands and outputs of [`UpdateBench::run_products`], one pair of networks per chunk
    /// of a minibatch, allocated once.
    products: Vec<[NetProducts; 2]>,
}

impl UpdateBench {
    /// The rollout and networks; `epochs` passes with minibatches of `batch_size`, products in
    /// `precision`.
    pub fn new(
        n_envs: usize,
        n_steps: usize,
        epochs: usize,
        batch_size: usize,
        threads: usize,
        precision: Precision,
    ) -> Self {
        use crate::policy::{ActorCritic, Adam};
        use crate::ppo::update::UpdateSettings;
        use crate::ppo::{RolloutBuffer, Updater};
        let (obs_dim, act_dim) = (25, 7);
        let rng = crate::rng::KeyedRng { seed: 1 };
        let mut buf = RolloutBuffer::new(n_steps, n_envs, obs_dim, act_dim);
        let fill =
            |v: &mut Vec<f32>, s: u32| v.iter_mut().enumerate().for_each(|(i, x)| *x = rng.normals(i as u32, s, 0)[0]);
        fill(&mut buf.obs, 0);
        fill(&mut buf.actions, 1);
        fill(&mut buf.advantages, 2);
        fill(&mut buf.returns, 3);
        buf.log_probs.iter_mut().for_each(|x| *x = -8.0);
        let ac = ActorCritic::new(obs_dim, act_dim, &[128, 128, 128], 0.0, 0).with_precision(precision);
        let adam = Adam::new(ac.params.len(), 3e-4, 1e-5);
        let thesis = crate::config::train::PpoSection::default();
        let updater = Updater::new(UpdateSettings { epochs, batch_size, ..UpdateSettings::from(&thesis) });
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
        let chunk = crate::ppo::update::CHUNK;
        let products = (0..batch_size.div_ceil(chunk))
            .map(|_| [NetProducts::new(&ac.actor, chunk), NetProducts::new(&ac.critic, chunk)])
            .collect();
        UpdateBench { buf, ac, adam, updater, rng, pool, products }
    }

    /// The network parameters (after the updates run so far).
    pub fn params(&self) -> &[f32] {
        &self.ac.params
    }

    /// One update; returns its statistics.
    pub fn run(&mut self) -> crate::ppo::LossStats {
        crate::ppo::update(&mut self.updater, &mut self.ac, &mut self.adam, &self.buf, &self.rng, 0, &self.pool)
    }

    /// Floating-point operations of the update's matrix products per sample and epoch (both
    /// networks, forward and backward).
    pub fn flops_per_sample(&self) -> u64 {
        self.ac.actor.train_flops_per_row() + self.ac.critic.train_flops_per_row()
    }

    /// The update's matrix products alone, as [`UpdateBench::run`] multiplies them: every
    /// epoch's minibatches in chunks of [`crate::ppo::update::CHUNK`] rows, each chunk's forward,
    /// weight-gradient and input-gradient products of both networks, the chunks in parallel on
    /// the same pool and kernel — without the gathers, elementwise passes, loss, gradient
    /// reduction and optimiser step. Its rate is the limit the host's kernels set for the
    /// update.
    pub fn run_products(&mut self) {
        use crate::ppo::update::CHUNK;
        let (n, od, batch) = (self.buf.capacity(), self.buf.obs_dim, self.updater.settings.batch_size);
        let (ac, scratch) = (&self.ac, &mut self.products);
        let obs = &self.buf.obs;
        for _ in 0..self.updater.settings.epochs {
            for mb in (0..n).step_by(batch) {
                let end = (mb + batch).min(n);
                let chunks: Vec<(usize, usize)> = (mb..end).step_by(CHUNK).map(|c| (c, CHUNK.min(end - c))).collect();
                self.pool.install(|| {
                    scratch.par_iter_mut().zip(chunks.par_iter()).for_each(|([actor, critic], &(start, rows))| {
                        let x = &obs[start * od..(start + rows) * od];
                        actor.run(ac.kernel, &ac.actor, &ac.params[ac.actor_range()], x, rows);
                        critic.run(ac.kernel, &ac.critic, &ac.params[ac.critic_range()], x, rows);
                    })
                });
            }
        }
    }
}

/// One network's products on a chunk, with their operands and outputs.
struct NetProducts {
    acts: Vec<Vec<f32>>,
    dz: Vec<Vec<f32>>,
    grads: Vec<f32>,
}

impl NetProducts {
    fn new(shape: &crate::policy::mlp::MlpShape, rows: usize) -> Self {
        let outs = || shape.sizes[1..].iter().map(|&w| vec![0.01; rows * w]).collect();
        NetProducts { acts: outs(), dz: outs(), grads: vec![0.0; shape.n_params()] }
    }

    /// The products `mlp::forward` and `mlp::backward` make on `rows` rows of `x`.
    fn run(
        &mut self,
        kernel: crate::policy::matmul::Kernel,
        shape: &crate::policy::mlp::MlpShape,
        params: &[f32],
        x: &[f32],
        rows: usize,
    ) {
        use crate::policy::matmul::{gemm, View};
        let layers = shape.layers();
        let weights = |l: usize| {
            let (n_in, n_out, off) = (shape.sizes[l], shape.sizes[l + 1], shape.offset(l));
            View::rows(&params[off..off + n_out * n_in], n_out, n_in)
        };
        for l in 0..layers {
            let (n_in, n_out) = (shape.sizes[l], shape.sizes[l + 1]);
            let (prev, rest) = self.acts.split_at_mut(l);
            let input = if l == 0 { x } else { &prev[l - 1][..] };
            gemm(
                kernel,
                1.0,
                View::rows(&input[..rows * n_in], rows, n_in),
                weights(l).t(),
                0.0,
                &mut rest[0][..rows * n_out],
            );
        }
        for l in (0..layers).rev() {
            let (n_in, n_out, off) = (shape.sizes[l], shape.sizes[l + 1], shape.offset(l));
            let input = if l == 0 { x } else { &self.acts[l - 1][..rows * n_in] };
            let (lower, upper) = self.dz.split_at_mut(l);
            let dz = View::rows(&upper[0][..rows * n_out], rows, n_out);
            gemm(kernel, 1.0, dz.t(), View::rows(input, rows, n_in), 0.0, &mut self.grads[off..off + n_out * n_in]);
            if l > 0 {
                gemm(kernel, 1.0, dz, weights(l), 0.0, &mut lower[l - 1][..rows * n_in]);
            }
        }
    }
}

/// The PPO update's throughput, and that of its products alone on the same kernel and threads.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct UpdateThroughput {
    /// Samples × epochs per second.
    pub samples_per_s: f64,
    /// The update's wall time, seconds.
    pub wall_s: f64,
    /// Floating-point operations of the products per sample and epoch.
    pub flops_per_sample: u64,
    /// The products' operations over the update's wall time, GFLOP/s.
    pub gflops: f64,
    /// The same products alone ([`UpdateBench::run_products`]), GFLOP/s: the update's limit here.
    pub products_gflops: f64,
}

impl UpdateThroughput {
    /// The update's share of the limit its products set.
    pub fn fraction_of_limit(&self) -> f64 {
        self.gflops / self.products_gflops
    }
}

/// The PPO update's throughput and that of its products alone: `epochs` passes, one epoch at a
/// time, each followed by the same epoch's products alone, so that both see the same machine
/// when its speed drifts.
pub fn ppo_update_throughput(
    n_envs: usize,
    n_steps: usize,
    epochs: usize,
    batch_size: usize,
    threads: usize,
    precision: Precision,
) -> UpdateThroughput {
    let mut b = UpdateBench::new(n_envs, n_steps, 1, batch_size, threads, precision);
    let flops_per_sample = b.flops_per_sample();
    let (mut samples, mut wall_s, mut products_s) = (0, 0.0, 0.0);
    for _ in 0..epochs {
        let start = Instant::now();
        samples += b.run().samples;
        wall_s += start.elapsed().as_secs_f64();
        let start = Instant::now();
        b.run_products();
        products_s += start.elapsed().as_secs_f64();
    }
    let gflops = |s: f64| (samples * flops_per_sample) as f64 / s / 1e9;
    UpdateThroughput {
        samples_per_s: samples as f64 / wall_s,
        wall_s,
        flops_per_sample,
        gflops: gflops(wall_s),
        products_gflops: gflops(products_s),
    }
}

/// A Panda reach agent-3 training run in a scratch directory, with `extra` TOML appended to its
/// config; `f` measures it, then the directory is removed.
fn with_scratch_trainer<T>(
    extra: &str,
    cache: Option<&std::path::PathBuf>,
    f: impl FnOnce(&mut crate::train::Trainer) -> crate::Result<T>,
) -> crate::Result<T> {
    use crate::config::TrainConfig;
    use crate::train::Trainer;
    let text = format!("name = \"bench\"\nrobot = \"panda\"\ntask = \"reach\"\nagent = 3\n{extra}");
    let cfg = TrainConfig::parse(&text, std::path::Path::new("<bench>"))?;
    let dir = std::env::temp_dir().join(format!("reachrl-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Trainer::create(cfg, &dir, cache).and_then(|mut t| f(&mut t));
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// Whole-training throughput (env steps per second, rollout and update included) of the
/// thesis's Panda reach agent-3 settings, over `iterations` iterations in a scratch directory.
pub fn training_throughput(
    iterations: u32,
    threads: usize,
    precision: Precision,
    cache: Option<&std::path::PathBuf>,
) -> crate::Result<(f64, Duration)> {
    with_scratch_trainer(&format!("threads = {threads}\nprecision = \"{}\"\n", precision.name()), cache, |t| {
        let steps = (iterations as usize * t.policy.cfg.rollout_len()) as f64;
        let out = t.run(Some(iterations), false)?;
        Ok((steps / out.wall_s, Duration::from_secs_f64(out.wall_s)))
    })
}

/// Rollout throughput with the policy (env steps per second, actor and critic forward and
/// sampling included): one `n_steps`-step rollout of `n_envs` Panda reach environments (agent 3)
/// on `backend` — on a GPU backend the lockstep rollout, one readback at the end.
pub fn rollout_throughput(
    backend: crate::backend::BackendKind,
    n_envs: usize,
    n_steps: usize,
    threads: usize,
    cache: Option<&std::path::PathBuf>,
) -> crate::Result<f64> {
    let extra = format!(
        "threads = {threads}\nbackend = \"{}\"\n[ppo]\nn_envs = {n_envs}\nn_steps = {n_steps}\nbatch_size = 2\n",
        backend.name()
    );
    with_scratch_trainer(&extra, cache, |t| {
        t.sample_rollout(); // warm-up: pipelines, buffers
        let start = Instant::now();
        t.sample_rollout();
        Ok((n_envs * n_steps) as f64 / start.elapsed().as_secs_f64())
    })
}

/// Actor forward throughput (observations per second) of the thesis network for Panda reach
/// (agent 3 observation and action sizes) at batch `batch`, products in `precision`.
pub fn policy_forward_throughput(batch: usize, precision: Precision, min_time: Duration) -> f64 {
    use crate::env::ObsLayout;
    use crate::policy::{ActorCritic, MlpCache};
    let layout = ObsLayout::new(7, &EnvParams::new(Task::Reach, Control::Hybrid));
    let ac = ActorCritic::new(layout.dim(), 7, &[128, 128, 128], 0.0, 0).with_precision(precision);
    let rng = crate::rng::KeyedRng { seed: 1 };
    let obs: Vec<f32> = (0..batch * layout.dim()).map(|i| rng.normals(i as u32, 0, 0)[0]).collect();
    let mut cache = MlpCache::default();
    let (steps, elapsed) = time_loop(min_time, batch as u64, || {
        ac.forward_actor(&obs, batch, &mut cache);
        std::hint::black_box(&cache);
    });
    steps as f64 / elapsed.as_secs_f64()
}

/// Batched IK of `n` reachable pose targets (single start in the middle of the joint ranges):
/// targets solved per second and the share solved to 1 mm / 0.05 rad.
pub fn ik_throughput(
    kind: crate::backend::BackendKind,
    chain: &Chain,
    ws: &Arc<Workspace>,
    n: usize,
    threads: usize,
) -> crate::Result<(f64, f64)> {
    use crate::ik::{ik_params, random_targets, solve, with_restarts, IkOptions};
    let opts = IkOptions::default();
    let problems = with_restarts(chain, ws, &random_targets(ws, n as u32, true), 1);
    let (mut env, _) = make_backend(BackendSpec {
        kind,
        chain,
        params: ik_params(true, &opts),
        workspace: ws.clone(),
        collision: None,
        n_envs: n,
        seed: 0,
        threads,
    })?;
    let start = Instant::now();
    let sol = solve(env.as_mut(), chain, &problems.starts, &problems.targets, &opts);
    let secs = start.elapsed().as_secs_f64();
    let solved = sol.iter().filter(|s| s.success).count() as f64 / n.max(1) as f64;
    Ok((n as f64 / secs, solved))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::matmul::Kernel;
    use crate::policy::mlp::MlpShape;

    /// The replay multiplies what the training pass multiplies: on a 2 → 2 → 1 network, the
    /// forward products (no bias, no tanh), the weight gradients dZᵀ·A and the input gradient
    /// dZ·W, by hand.
    #[test]
    fn replayed_products_are_the_training_pass_products() {
        let shape = MlpShape::new(2, &[2], 1);
        // Layer 0: W = [[1, 2], [3, 4]], bias [9, 9]; layer 1: W = [[1, -1]], bias [9].
        let params = [1.0, 2.0, 3.0, 4.0, 9.0, 9.0, 1.0, -1.0, 9.0];
        let x = [1.0, 1.0, 0.0, 2.0]; // two rows
        let mut p = NetProducts::new(&shape, 2);
        p.run(Kernel::Fp32, &shape, &params, &x, 2);
        assert_eq!(p.acts[0], [3.0, 7.0, 4.0, 8.0], "X·W0ᵀ");
        assert_eq!(p.acts[1], [-4.0, -4.0], "A0·W1ᵀ");
        // dZ starts at 0.01 everywhere; dZ0 = dZ1·W1 = [0.01, −0.01] per row.
        let close = |got: &[f32], want: &[f32]| got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-6);
        assert!(close(&p.dz[0], &[0.01, -0.01, 0.01, -0.01]), "{:?}", p.dz[0]);
        // Weight gradients: layer 1 dZ1ᵀ·A0 = 0.01·[3 + 4, 7 + 8]; layer 0 dZ0ᵀ·X.
        assert!(close(&p.grads[6..8], &[0.07, 0.15]), "{:?}", &p.grads[6..8]);
        assert!(close(&p.grads[0..4], &[0.01, 0.03, -0.01, -0.03]), "{:?}", &p.grads[0..4]);
        assert_eq!(&p.grads[4..6], [0.0, 0.0], "biases take no product");
    }
}
