//! The training loop, top-down as the algorithm: rollout (T steps × N envs) → GAE → epochs ×
//! minibatches → log → curriculum → checkpoint; at the end, the final evaluation on the fixed
//! test episodes.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::checkpoint::{self, TrainerState};
use super::curriculum::Curriculum;
use super::divergence::diverged;
use super::log::{IterationLog, MetricsLog};
use super::progress::{Progress, RunShape};
use crate::backend::gpu::policy::GpuRollout;
use crate::backend::{make_backend, BackendSpec, EndedEpisode, EnvBackend};
use crate::collision::{CollisionModel, SphereModel};
use crate::config::TrainConfig;
use crate::env::{EnvParams, ObsLayout};
use crate::error::{Error, Result};
use crate::eval::policy::{clip_actions, policy_actions};
use crate::eval::{evaluate, test_episodes, EpisodeFinals, FailureBreakdown, Metrics};
use crate::io::atomic::remove_stale_temps;
use crate::io::cache_dir::cache_dir;
use crate::io::lock::{DirLock, RUN_LOCK};
use crate::policy::actor_critic::{output, Caches};
use crate::policy::matmul::Precision;
use crate::policy::normalize::{ObsNorm, CLIP};
use crate::policy::{ActorCritic, Adam, MlpCache};
use crate::ppo::loss::Coefs;
use crate::ppo::{act, compute_returns, update, RolloutBuffer, Updater};
use crate::report::eval_table::EvalRow;
use crate::rng::{index, KeyedRng, Stream};
use crate::robot::{load_robot, Robot};
use crate::thesis::thesis_row_for;
use crate::workspace::cache::load_or_sample;
use crate::workspace::sample::MIN_REGION_POINTS;
use crate::workspace::{Workspace, WorkspaceSpec};

/// A training run in memory.
pub struct Trainer {
    /// The run's configuration.
    pub cfg: TrainConfig,
    /// Where it writes.
    pub run_dir: PathBuf,
    /// The robot.
    pub robot: Robot,
    ws: Arc<Workspace>,
    /// The sphere model of collision-aware runs.
    collision: Option<Arc<SphereModel>>,
    params: EnvParams,
    env: Box<dyn EnvBackend>,
    /// The networks.
    pub ac: ActorCritic,
    adam: Adam,
    updater: Updater,
    buf: RolloutBuffer,
    rng: KeyedRng,
    pool: rayon::ThreadPool,
    /// Counters and curriculum.
    pub state: TrainerState,
    limits: Vec<f32>,
    log: MetricsLog,
    obs_norm: Option<ObsNorm>,
    gpu_rollout: Option<GpuRollout>,
    /// The run directory's lock while this trainer may write it (none when opened to evaluate).
    _lock: Option<DirLock>,
}

/// How a call to [`Trainer::run`] ended.
#[derive(Clone, Debug, Serialize)]
pub struct TrainOutcome {
    /// Iterations run by this call.
    pub iterations_run: u64,
    /// Whether the run reached its total steps.
    pub finished: bool,
    /// Wall time of this call (s).
    pub wall_s: f64,
}

/// Evaluation figures of a trained policy, without and with switching.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct FinalEval {
    /// Robot.
    pub robot: String,
    /// Run name.
    pub run: String,
    /// Environment steps trained.
    pub env_steps: u64,
    /// Deterministic policy.
    pub policy: Metrics,
    /// With switching (hybrid agents).
    pub switching: Option<Metrics>,
}

impl FinalEval {
    /// The table rows: the policy, and with switching, each beside the thesis's row.
    pub fn rows(&self, pose: bool, agent: u8) -> Vec<EvalRow> {
        let row = |label: String, metrics: Metrics, sw: bool| EvalRow {
            robot: self.robot.clone(),
            agent: label,
            metrics,
            thesis: thesis_row_for(&self.robot, pose, metrics.collision_rate.is_some(), agent, sw),
        };
        let mut rows = vec![row(agent.to_string(), self.policy, false)];
        if let Some(m) = self.switching {
            rows.push(row(format!("{agent}/Sw"), m, true));
        }
        rows
    }
}

/// Means over the episodes that ended in a rollout (NaN when none did).
struct RolloutStats {
    ret: f64,
    len: f64,
    sr1: f64,
    sr5: f64,
    dist_cm: f64,
    /// Share that ended before `episode_len` steps: terminations, i.e. self-collisions.
    collision_rate: f64,
}

fn rollout_stats(ends: &[EndedEpisode], episode_len: u32) -> RolloutStats {
    let n = ends.len() as f64;
    let mean = |f: &dyn Fn(&EndedEpisode) -> f64| ends.iter().map(f).sum::<f64>() / n;
    RolloutStats {
        ret: mean(&|e| e.ret as f64),
        len: mean(&|e| e.length as f64),
        sr1: mean(&|e| (e.distance < 0.01) as u8 as f64),
        sr5: mean(&|e| (e.distance < 0.05) as u8 as f64),
        dist_cm: mean(&|e| 100.0 * e.distance as f64),
        collision_rate: mean(&|e| (e.length < episode_len) as u8 as f64),
    }
}

/// Takes the lock of `run_dir`, then removes the temporaries a killed writer left there.
fn lock_run(run_dir: &Path) -> Result<DirLock> {
    let lock = DirLock::acquire(run_dir, RUN_LOCK, "run")?;
    remove_stale_temps(run_dir);
    remove_stale_temps(&run_dir.join("checkpoints"));
    Ok(lock)
}

impl Trainer {
    /// A fresh run of `cfg` in `runs_dir/<name>`, holding the run directory's lock; refuses a
    /// name that is not a plain file name, a run another process holds, and overwriting a run
    /// that has checkpoints.
    pub fn create(mut cfg: TrainConfig, runs_dir: &Path, cache: Option<&PathBuf>) -> Result<Self> {
        cfg.precision.get_or_insert_with(Precision::fastest);
        let run_dir = crate::config::train::run_dir(runs_dir, &cfg.name)?;
        let lock = lock_run(&run_dir)?;
        if run_dir.join("checkpoints/latest").exists() {
            return Err(Error::InvalidValue {
                what: "run directory".into(),
                value: run_dir.display().to_string(),
                valid: "a new run name (this run has checkpoints: continue it with `reachrl train --resume DIR`)"
                    .into(),
            });
        }
        crate::io::write_atomic(&run_dir.join("config.toml"), cfg.to_toml().as_bytes())?;
        let mut t = Self::build(cfg, run_dir, cache)?;
        t.log = MetricsLog::open(&t.run_dir, 0)?;
        t._lock = Some(lock);
        Ok(t)
    }

    /// The resolved config a run directory holds; runs stored before the precision was a
    /// choice trained in fp32.
    fn read_config(run_dir: &Path) -> Result<TrainConfig> {
        let cfg_path = run_dir.join("config.toml");
        let text = std::fs::read_to_string(&cfg_path).map_err(|e| Error::reading(&cfg_path, e))?;
        let mut cfg = TrainConfig::parse(&text, &cfg_path)?;
        cfg.precision.get_or_insert(Precision::Fp32);
        Ok(cfg)
    }

    /// Continues the run in `run_dir` from its newest intact checkpoint, holding the run
    /// directory's lock.
    pub fn resume(run_dir: &Path, cache: Option<&PathBuf>) -> Result<Self> {
        let cfg = Self::read_config(run_dir)?;
        let lock = lock_run(run_dir)?;
        let mut t = Self::build(cfg, run_dir.to_owned(), cache)?;
        t._lock = Some(lock);
        let ck = checkpoint::load(
            run_dir,
            t.ac.params.len(),
            t.cfg.ppo.n_envs,
            t.robot.chain.dof(),
            t.ac.obs_dim,
            t.cfg.ppo.normalize_observations,
        )?;
        if Some(ck.precision) != t.cfg.precision {
            return Err(Error::BadData {
                path: ck.dir.join("trainer.json"),
                message: format!(
                    "the checkpoint was trained in {}, but the run's config.toml says precision = {}",
                    ck.precision.name(),
                    t.cfg.precision.map_or("none", Precision::name)
                ),
            });
        }
        t.log = MetricsLog::open(run_dir, ck.state.iteration)?;
        t.ac.params = ck.params;
        t.adam = ck.adam;
        t.env.restore(ck.env, ck.obs);
        t.state = ck.state;
        t.obs_norm = ck.obs_norm;
        let region = t.ws.checked_region(&t.robot.chain.name, t.state.curriculum.region, MIN_REGION_POINTS)?;
        t.env.set_reset_points(&region);
        eprintln!(
            "resumed {} at iteration {} ({} steps) from {}",
            t.cfg.name,
            t.state.iteration,
            t.state.env_steps,
            ck.dir.display()
        );
        Ok(t)
    }

    /// Everything a run needs, freshly initialised; the metrics log is not opened for writing
    /// (`create` and `resume` do that).
    fn build(cfg: TrainConfig, run_dir: PathBuf, cache: Option<&PathBuf>) -> Result<Self> {
        let robot = load_robot(&cfg.robot)?;
        let params = cfg.env_params();
        let layout = ObsLayout::new(robot.chain.dof(), &params);
        cfg.check_memory(layout.dim(), robot.chain.dof())?;
        let spec = WorkspaceSpec::for_robot(&robot.config, cfg.workspace.samples, cfg.workspace.seed);
        let collision = CollisionModel::spheres_if(cfg.collisions, &robot, &cache_dir(cache))?;
        let (ws, _, _) = load_or_sample(&robot.chain, &spec, collision.as_deref(), &cache_dir(cache))?;
        let ws = Arc::new(ws);
        let n = cfg.ppo.n_envs;
        let curriculum = Curriculum::new(cfg.agent.curriculum(), &cfg.curriculum, cfg.collisions);
        let region = ws.checked_region(&robot.chain.name, curriculum.region, MIN_REGION_POINTS)?;
        let (mut env, device) = make_backend(BackendSpec {
            kind: cfg.backend,
            chain: &robot.chain,
            params,
            workspace: ws.clone(),
            collision: collision.clone(),
            n_envs: n,
            seed: cfg.seed,
            threads: cfg.threads,
        })?;
        if env.as_gpu().is_some() && !cfg.ppo.normalize_observations {
            crate::backend::gpu::policy::check_shape(layout.dim(), robot.chain.dof(), &cfg.ppo.hidden)?;
        }
        eprintln!("environments on {device}");
        env.set_reset_points(&region);
        env.reset();
        let ac = ActorCritic::new(layout.dim(), robot.chain.dof(), &cfg.ppo.hidden, cfg.ppo.log_std_init, cfg.seed)
            .with_precision(cfg.precision.unwrap_or(Precision::Fp32));
        let adam = Adam::new(ac.params.len(), cfg.ppo.learning_rate, cfg.ppo.adam_eps);
        let p = &cfg.ppo;
        let updater = Updater::new(
            p.epochs,
            p.batch_size,
            Coefs { clip_range: p.clip_range, vf_coef: p.vf_coef },
            p.ent_coef,
            p.max_grad_norm,
        );
        let buf = RolloutBuffer::new(p.n_steps, n, layout.dim(), robot.chain.dof());
        let pool = crate::backend::threads::pool(cfg.threads);
        let limits = robot.chain.joints.iter().map(|j| j.velocity).collect();
        let cfg_norm = cfg.ppo.normalize_observations;
        let log = MetricsLog::open_readonly(&run_dir);
        Ok(Trainer {
            rng: KeyedRng { seed: cfg.seed },
            state: TrainerState { iteration: 0, env_steps: 0, clock: 0, curriculum },
            cfg,
            run_dir,
            robot,
            ws,
            collision,
            params,
            env,
            ac,
            adam,
            updater,
            buf,
            pool,
            limits,
            log,
            obs_norm: cfg_norm.then(|| ObsNorm::new(layout.dim(), CLIP)),
            gpu_rollout: None,
            _lock: None,
        })
    }

    /// Iterations the whole run takes.
    pub fn total_iterations(&self) -> u64 {
        self.cfg.total_iterations()
    }

    /// Trains until the run's total steps, or for at most `max_iterations` more iterations,
    /// checkpointing every `checkpoint.every` iterations and at the end of the call; with
    /// `progress`, a bar on a terminal or one line per iteration elsewhere. A non-finite loss,
    /// gradient or weight stops the run with [`Error::Diverged`] before the next checkpoint, so
    /// `latest` keeps the newest finite weights.
    pub fn run(&mut self, max_iterations: Option<u32>, progress: bool) -> Result<TrainOutcome> {
        let p = Progress::for_stderr(progress);
        let outcome = self.run_reporting(max_iterations, &p);
        p.finish();
        outcome
    }

    /// The shape of the whole run, for progress reports.
    pub fn shape(&self) -> RunShape {
        RunShape {
            total_iterations: self.total_iterations(),
            total_steps: self.cfg.total_steps(),
            curriculum: self.cfg.agent.curriculum(),
        }
    }

    /// [`Trainer::run`] reporting to `progress`.
    pub fn run_reporting(&mut self, max_iterations: Option<u32>, progress: &Progress) -> Result<TrainOutcome> {
        let start = Instant::now();
        let total = self.total_iterations();
        let shape = self.shape();
        progress.start(&shape, self.state.iteration, self.state.env_steps);
        let mut ran = 0u64;
        while self.state.iteration < total && max_iterations.is_none_or(|m| ran < u64::from(m)) {
            let row = self.iteration();
            self.log.append(&row)?;
            ran += 1;
            progress.iteration(&shape, &row, start, ran);
            if let Some(what) = diverged(&row.loss, &self.ac, &self.adam) {
                return Err(Error::Diverged {
                    run: self.cfg.name.clone(),
                    iteration: self.state.iteration,
                    what,
                    kept: checkpoint::latest_name(&self.run_dir).unwrap_or_else(|| "none yet".into()),
                });
            }
            if self.state.curriculum.due(self.state.env_steps) {
                self.curriculum_check()?;
            }
            if self.state.iteration.is_multiple_of(u64::from(self.cfg.checkpoint.every))
                || self.state.iteration == total
            {
                self.checkpoint()?;
            }
        }
        if ran > 0
            && !self.state.iteration.is_multiple_of(u64::from(self.cfg.checkpoint.every))
            && self.state.iteration != total
        {
            self.checkpoint()?;
        }
        Ok(TrainOutcome {
            iterations_run: ran,
            finished: self.state.iteration >= total,
            wall_s: start.elapsed().as_secs_f64(),
        })
    }

    fn checkpoint(&self) -> Result<PathBuf> {
        let (env, obs) = self.env.snapshot();
        checkpoint::save(
            &self.run_dir,
            self.cfg.checkpoint.keep,
            &self.ac,
            &self.adam,
            self.obs_norm.as_ref(),
            &env,
            &obs,
            &self.state,
        )
    }

    /// One iteration: rollout, returns, update.
    fn iteration(&mut self) -> IterationLog {
        let t0 = Instant::now();
        let (ends, last_values) = match self.rollout_on_gpu() {
            Some(r) => r,
            None => {
                let ends = self.rollout();
                (ends, self.last_values())
            }
        };
        let t1 = Instant::now();
        let p = &self.cfg.ppo;
        let b = &mut self.buf;
        compute_returns(
            b.n_envs,
            &b.rewards,
            &b.values,
            &b.dones,
            &last_values,
            p.gamma,
            p.gae_lambda,
            &mut b.advantages,
            &mut b.returns,
        );
        let loss = update(
            &mut self.updater,
            &mut self.ac,
            &mut self.adam,
            &self.buf,
            &self.rng,
            // The minibatch draw is keyed on the iteration's low 32 bits, wrapping like the
            // clock does.
            self.state.iteration as u32,
            &self.pool,
        );
        let t2 = Instant::now();
        self.state.iteration += 1;
        let steps = self.cfg.rollout_len() as u64;
        self.state.env_steps += steps;
        let s = rollout_stats(&ends, self.params.episode_len);
        IterationLog {
            iteration: self.state.iteration,
            env_steps: self.state.env_steps,
            sps: steps as f64 / (t2 - t0).as_secs_f64(),
            region: self.state.curriculum.region,
            episodes: ends.len(),
            episode_return: s.ret,
            episode_length: s.len,
            success_1cm: s.sr1,
            success_5cm: s.sr5,
            final_distance_cm: s.dist_cm,
            collision_rate: s.collision_rate,
            loss,
            rollout_s: (t1 - t0).as_secs_f64(),
            update_s: (t2 - t1).as_secs_f64(),
        }
    }

    fn last_values(&self) -> Vec<f32> {
        let mut cache = MlpCache::default();
        let mut input = Vec::new();
        self.network_input(&self.env.outputs().obs, &mut input);
        self.ac.forward_critic(&input, self.cfg.ppo.n_envs, &mut cache);
        output(&cache).to_vec()
    }

    /// The networks' input for raw observations: normalised when the run normalises.
    fn network_input(&self, raw: &[f32], out: &mut Vec<f32>) {
        match &self.obs_norm {
            Some(norm) => norm.apply(raw, out),
            None => {
                out.clear();
                out.extend_from_slice(raw);
            }
        }
    }

    /// Collects one rollout with the current policy, without updating it (inspection and
    /// backend parity tests); the environments and counters advance as in training.
    pub fn sample_rollout(&mut self) -> &RolloutBuffer {
        if self.rollout_on_gpu().is_none() {
            self.rollout();
        }
        &self.buf
    }

    /// The lockstep rollout, where the environments run on a GPU and observations are not
    /// normalised: T steps of policy and environment kernels in one submission, one readback.
    /// Returns the ended episodes and the last values, or `None` for the per-step path.
    fn rollout_on_gpu(&mut self) -> Option<(Vec<EndedEpisode>, Vec<f32>)> {
        if self.obs_norm.is_some() {
            return None;
        }
        let gpu = self.env.as_gpu()?;
        let p = &self.cfg.ppo;
        let r = self
            .gpu_rollout
            .get_or_insert_with(|| GpuRollout::new(gpu, &self.ac, p.n_steps, p.gamma, self.cfg.seed, &self.limits))
            .collect(gpu, &self.ac.params, self.state.clock, &mut self.buf);
        self.state.clock = self.state.clock.wrapping_add(p.n_steps as u32);
        Some((r.ends, r.last_values))
    }

    /// Fills the rollout buffer; returns each episode that ended.
    fn rollout(&mut self) -> Vec<EndedEpisode> {
        let n = self.cfg.ppo.n_envs;
        let dim = self.ac.obs_dim;
        let gamma = self.cfg.ppo.gamma;
        let (mut obs, mut actions, mut log_probs, mut values) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut clipped, mut rewards, mut dones, mut final_obs, mut trunc) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut caches = Caches::default();
        let mut critic = MlpCache::default();
        let mut ends = Vec::new();
        self.buf.clear();
        let mut final_input = Vec::new();
        for _ in 0..self.cfg.ppo.n_steps {
            if let Some(norm) = &mut self.obs_norm {
                norm.update(&self.env.outputs().obs, n);
            }
            self.network_input(&self.env.outputs().obs, &mut obs);
            act(&self.ac, &obs, n, &self.rng, self.state.clock, &mut caches, &mut actions, &mut log_probs, &mut values);
            clipped.clone_from(&actions);
            clip_actions(&mut clipped, &self.limits);
            self.env.step(&clipped);
            let o = self.env.outputs();
            rewards.clone_from(&o.reward);
            dones.clear();
            dones.extend((0..n).map(|e| (o.terminated[e] | o.truncated[e]) as f32));
            // Time-limit bootstrap: r += γ·V(s_final) where the episode was cut off, not ended.
            trunc.clear();
            trunc.extend((0..n).filter(|&e| o.truncated[e] != 0 && o.terminated[e] == 0));
            if !trunc.is_empty() {
                final_obs.clear();
                for &e in &trunc {
                    final_obs.extend_from_slice(&o.ends.obs[e * dim..(e + 1) * dim]);
                }
                self.network_input(&final_obs, &mut final_input);
                self.ac.forward_critic(&final_input, trunc.len(), &mut critic);
                for (k, &e) in trunc.iter().enumerate() {
                    rewards[e] += gamma * output(&critic)[k];
                }
            }
            for e in 0..n {
                if dones[e] != 0.0 {
                    ends.push(o.ends.episode(e));
                }
            }
            self.buf.record_step(&obs, &actions, &log_probs, &values, &rewards, &dones);
            self.state.clock = self.state.clock.wrapping_add(1);
        }
        ends
    }

    /// Evaluates the deterministic policy on `starts`/`targets` (point indices).
    fn evaluate_on(&self, starts: &[u32], targets: &[u32], switching: Option<f32>) -> Result<Metrics> {
        Ok(self.metrics_of(&self.finals_on(starts, targets, switching)?))
    }

    /// The evaluation metrics (MAE, RMSE, success rates, MJV) for this run's task.
    fn metrics_of(&self, f: &EpisodeFinals) -> Metrics {
        let pose = self.params.task == crate::env::Task::Pose;
        Metrics::from_finals(&f.distance, &f.speed, &f.angle, &f.collided, pose, self.params.collisions)
    }

    /// Each episode's final state under the deterministic policy on `starts`/`targets`.
    fn finals_on(&self, starts: &[u32], targets: &[u32], switching: Option<f32>) -> Result<EpisodeFinals> {
        let n = starts.len();
        let mut env = self.eval_backend(n)?;
        let layout = env.layout();
        let mut cache = MlpCache::default();
        let mut input = Vec::new();
        Ok(evaluate(env.as_mut(), starts, targets, self.params.episode_len, |obs, actions| {
            self.network_input(obs, &mut input);
            policy_actions(&self.ac, &input, obs, n, layout, &self.limits, switching, &mut cache, actions)
        }))
    }

    /// Records the first `episodes` test episodes of the deterministic policy (with switching
    /// if asked) to the MCAP file `path`.
    pub fn record_episodes(
        &self,
        episodes: usize,
        switching: bool,
        path: &Path,
    ) -> Result<(PathBuf, crate::eval::recording::RecordCounts)> {
        let (starts, targets) = test_episodes(&self.ws, episodes);
        let mut env = self.eval_backend(episodes)?;
        let layout = env.layout();
        let radius = switching.then_some(self.cfg.eval.switching_radius);
        let mut cache = MlpCache::default();
        let mut input = Vec::new();
        let chain = &self.robot.chain;
        crate::eval::recording::record_episodes(
            env.as_mut(),
            chain,
            &starts,
            &targets,
            &self.params,
            path,
            |obs, actions| {
                self.network_input(obs, &mut input);
                policy_actions(&self.ac, &input, obs, episodes, layout, &self.limits, radius, &mut cache, actions)
            },
        )
    }

    /// What an exported actor of this run needs beside its weights: observation layout, action
    /// meaning, units (the ONNX file's metadata).
    pub fn actor_metadata(&self) -> Vec<(String, String)> {
        crate::export::metadata::actor_metadata(&crate::export::metadata::ActorFacts {
            run: &self.cfg.name,
            chain: &self.robot.chain,
            params: &self.params,
            agent: u8::from(self.cfg.agent),
            env_steps: self.state.env_steps,
            limits: &self.limits,
            normalised: self.obs_norm.is_some(),
        })
    }

    /// The actor as ONNX, with the run's observation normalisation, action limits and
    /// [`Trainer::actor_metadata`].
    pub fn actor_onnx(&self) -> Vec<u8> {
        let doc = format!(
            "reachrl actor of run '{}' ({}, {:?}, agent {}, {} steps). Input: observation [batch, {}] in the layout of docs/design.md and the metadata's observation_layout. Outputs: action_mean, and action = action_mean clipped to the joint velocity limits (rad/s); hybrid agents (3, 4) command the DLS velocity plus action.",
            self.cfg.name,
            self.robot.chain.name,
            self.cfg.task,
            u8::from(self.cfg.agent),
            self.state.env_steps,
            self.ac.obs_dim
        );
        crate::export::onnx::actor_onnx(&self.ac, self.obs_norm.as_ref(), &self.limits, &doc, &self.actor_metadata())
    }

    /// The deterministic actions the program applies for raw observations `obs` `(n, obs_dim)`:
    /// the actor's mean after the run's normalisation, clipped to the velocity limits.
    pub fn deterministic_actions(&self, obs: &[f32], n: usize) -> Vec<f32> {
        let (mut input, mut cache, mut actions) = (Vec::new(), MlpCache::default(), Vec::new());
        self.network_input(obs, &mut input);
        let layout = crate::env::ObsLayout::new(self.robot.chain.dof(), &self.params);
        policy_actions(&self.ac, &input, obs, n, layout, &self.limits, None, &mut cache, &mut actions);
        actions
    }

    /// `n` environments like the run's, for evaluation.
    fn eval_backend(&self, n: usize) -> Result<Box<dyn EnvBackend>> {
        let (env, _) = make_backend(BackendSpec {
            kind: self.cfg.backend,
            chain: &self.robot.chain,
            params: self.params,
            workspace: self.ws.clone(),
            collision: self.collision.clone(),
            n_envs: n,
            seed: self.cfg.seed,
            threads: self.cfg.threads,
        })?;
        Ok(env)
    }

    fn curriculum_check(&mut self) -> Result<()> {
        let c = &self.cfg.curriculum;
        let region = self.ws.region_indices(self.state.curriculum.region);
        let key = Stream::CurriculumEval as u32 + self.state.curriculum.history.len() as u32;
        let len = region.len() as u32;
        let (starts, targets): (Vec<u32>, Vec<u32>) = (0..c.eval_episodes as u32)
            .map(|i| {
                let w = self.rng.words(i, 0, key);
                (region[index(w[0], len) as usize], region[index(w[1], len) as usize])
            })
            .unzip();
        let m = self.evaluate_on(&starts, &targets, None)?;
        let moved = self.state.curriculum.check(
            self.state.env_steps,
            &self.cfg.curriculum,
            self.cfg.collisions,
            m.mae_cm,
            m.mjv,
        );
        if moved {
            let next =
                self.ws.checked_region(&self.robot.chain.name, self.state.curriculum.region, MIN_REGION_POINTS)?;
            self.env.set_reset_points(&next);
        }
        eprintln!(
            "curriculum at {} steps: region {} MAE {:.2} cm MJV {:.3} → {}",
            self.state.env_steps,
            self.state.curriculum.region - moved as usize,
            m.mae_cm,
            m.mjv,
            if moved { format!("region {}", self.state.curriculum.region) } else { "stay".into() }
        );
        Ok(())
    }

    /// The final evaluation: the fixed test episodes, without and (hybrid agents) with switching.
    pub fn final_eval(&self) -> Result<FinalEval> {
        self.final_eval_with(self.cfg.eval.episodes, self.cfg.agent.hybrid())
    }

    /// The first `episodes` test episodes, without and (if `switching`) with switching.
    pub fn final_eval_with(&self, episodes: usize, switching: bool) -> Result<FinalEval> {
        Ok(self.final_eval_explained(episodes, switching, false)?.0)
    }

    /// [`Trainer::final_eval_with`], and from the same episodes why they fail, per agent label
    /// (`3`, `3/Sw`), with the escape survey of the failures if `escapes`.
    pub fn final_eval_explained(
        &self,
        episodes: usize,
        switching: bool,
        escapes: bool,
    ) -> Result<(FinalEval, Vec<(String, FailureBreakdown)>)> {
        let (starts, targets) = test_episodes(&self.ws, episodes);
        let agent = u8::from(self.cfg.agent);
        let chain = &self.robot.chain;
        let survey = escapes.then_some((&self.params, &*self.ws, &targets[..]));
        let explain = |label: String, f: &EpisodeFinals| (label, FailureBreakdown::explain(chain, f, survey));
        let plain = self.finals_on(&starts, &targets, None)?;
        let mut failures = vec![explain(agent.to_string(), &plain)];
        let switching = match switching {
            true => {
                let f = self.finals_on(&starts, &targets, Some(self.cfg.eval.switching_radius))?;
                failures.push(explain(format!("{agent}/Sw"), &f));
                Some(self.metrics_of(&f))
            }
            false => None,
        };
        let eval = FinalEval {
            robot: self.robot.chain.name.clone(),
            run: self.cfg.name.clone(),
            env_steps: self.state.env_steps,
            policy: self.metrics_of(&plain),
            switching,
        };
        Ok((eval, failures))
    }

    /// A finished or interrupted run opened for evaluation: its newest weights, nothing written.
    pub fn open(run_dir: &Path, cache: Option<&PathBuf>) -> Result<Self> {
        let mut t = Self::build(Self::read_config(run_dir)?, run_dir.to_owned(), cache)?;
        let (params, norm, state, dir) =
            checkpoint::load_params(run_dir, t.ac.params.len(), t.ac.obs_dim, t.cfg.ppo.normalize_observations)?;
        t.ac.params = params;
        t.obs_norm = norm;
        t.state = state;
        eprintln!("opened {} at iteration {} ({})", t.cfg.name, t.state.iteration, dir.display());
        Ok(t)
    }

    /// The metrics log file.
    pub fn metrics_path(&self) -> &Path {
        self.log.path()
    }
}
