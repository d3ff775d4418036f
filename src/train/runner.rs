//! The training loop, top-down as the algorithm: rollout (T steps × N envs) → GAE → epochs ×
//! minibatches → log → curriculum → checkpoint; at the end, the final evaluation on the fixed
//! test episodes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use super::curriculum::Curriculum;
use super::divergence::diverged;
use super::log::{IterationLog, MetricsLog};
use super::progress::{Progress, RunShape};
use super::rollout::{last_values, Rollout, RolloutStats};
use crate::backend::EnvBackend;
use crate::config::TrainConfig;
use crate::error::{Error, Result};
use crate::eval::FinalEval;
use crate::io::atomic::remove_stale_temps;
use crate::io::lock::{DirLock, RUN_LOCK};
use crate::policy::matmul::Precision;
use crate::policy::Adam;
use crate::ppo::{update, RolloutBuffer, Updater};
use crate::rng::{index, KeyedRng, Stream};
use crate::robot::load_robot;
use crate::run::checkpoint::{self, TrainerState};
use crate::run::policy::{read_config, TrainedPolicy};
use crate::run::World;
use crate::workspace::sample::MIN_REGION_POINTS;

/// A training run in memory.
pub struct Trainer {
    /// The policy being trained, with the run's config and robot and how far it has trained.
    pub policy: TrainedPolicy,
    /// The curriculum schedule.
    pub curriculum: Curriculum,
    /// Vector steps taken: the `step` of the action-noise key.
    pub clock: u32,
    /// Where it writes.
    pub run_dir: PathBuf,
    world: World,
    env: Box<dyn EnvBackend>,
    adam: Adam,
    updater: Updater,
    rollout: Rollout,
    rng: KeyedRng,
    pool: rayon::ThreadPool,
    log: MetricsLog,
    /// The run directory's lock while this trainer may write it.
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
    /// The signal that stopped the call early (after a checkpoint), if one did.
    pub stopped_by: Option<&'static str>,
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
        // The run directory's config.toml names a robot (and a point set) on disk by its
        // absolute path, so `eval`, `export` and `--resume` from any directory load the same.
        if crate::robot::shipped::find(&cfg.robot).is_none() {
            if let Ok(abs) = std::fs::canonicalize(&cfg.robot) {
                cfg.robot = abs.display().to_string();
            }
        }
        if let Some(set) = cfg.workspace.point_set.as_mut().filter(|s| !s.is_empty()) {
            if let Ok(abs) = std::fs::canonicalize(&*set) {
                *set = abs.display().to_string();
            }
        }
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

    /// Continues the run in `run_dir` from its newest intact checkpoint, holding the run
    /// directory's lock.
    pub fn resume(run_dir: &Path, cache: Option<&PathBuf>) -> Result<Self> {
        let cfg = read_config(run_dir)?;
        if checkpoint::is_shipped(run_dir) {
            return Err(Error::InvalidValue {
                what: "--resume".into(),
                value: run_dir.display().to_string(),
                valid: "a training run directory: this one holds a shipped policy (no optimiser or environment \
                        state), which `eval` and `export` read but training cannot continue; resume the run it was \
                        shipped from"
                    .into(),
            });
        }
        let lock = lock_run(run_dir)?;
        let mut t = Self::build(cfg, run_dir.to_owned(), cache)?;
        t._lock = Some(lock);
        if !checkpoint::any(run_dir) {
            eprintln!(
                "{}: no checkpoint yet (stopped before its first one): starting the run afresh from its config.toml",
                run_dir.display()
            );
            t.log = MetricsLog::open(run_dir, 0)?;
            return Ok(t);
        }
        let p = &mut t.policy;
        let ck = checkpoint::load(run_dir, &checkpoint::Expected::of(p))?;
        if Some(ck.precision) != p.cfg.precision {
            return Err(Error::BadData {
                path: ck.dir.join("trainer.json"),
                message: format!(
                    "the checkpoint was trained in {}, but the run's config.toml says precision = {}",
                    ck.precision.name(),
                    p.cfg.precision.map_or("none", Precision::name)
                ),
            });
        }
        t.log = MetricsLog::open(run_dir, ck.state.iteration)?;
        p.ac.params = ck.params;
        t.adam = ck.adam;
        t.env.restore(ck.env, ck.obs);
        t.env.restore_extra(&ck.env_file, &ck.dir.join("env.safetensors"))?;
        p.trained = ck.state.trained();
        (t.clock, t.curriculum) = (ck.state.clock, ck.state.curriculum);
        p.obs_norm = ck.obs_norm;
        let region = t.world.workspace.checked_region(&p.robot.chain.name, t.curriculum.region, MIN_REGION_POINTS)?;
        t.env.set_reset_points(&region);
        eprintln!(
            "resumed {} at iteration {} ({} steps) from {}",
            p.cfg.name,
            p.trained.iteration,
            p.trained.env_steps,
            ck.dir.display()
        );
        Ok(t)
    }

    /// Starts this new run's networks (and observation statistics) from the trained policy in
    /// `dir` (`train --init-from DIR`: fine-tuning, a new task setting, another seed's
    /// continuation), with a fresh optimiser and zero counters; the source must have the same
    /// observation layout, joints and network sizes. The run directory's `initialised_from`
    /// names the source and its iteration.
    pub fn init_from(&mut self, dir: &Path) -> Result<()> {
        let src = TrainedPolicy::load(dir)?;
        let p = &mut self.policy;
        let shape = |t: &TrainedPolicy| (t.layout, t.cfg.ppo.hidden.clone(), t.ac.params.len());
        if shape(&src) != shape(p) || src.obs_norm.is_some() != p.obs_norm.is_some() {
            return Err(Error::InvalidValue {
                what: "--init-from".into(),
                value: dir.display().to_string(),
                valid: format!(
                    "a run with this run's observation layout ({} entries), joints ({}), hidden sizes {:?} and observation normalisation ({}); it has {} entries, {} joints, {:?}, normalisation {}",
                    p.layout.dim(),
                    p.layout.dof,
                    p.cfg.ppo.hidden,
                    p.obs_norm.is_some(),
                    src.layout.dim(),
                    src.layout.dof,
                    src.cfg.ppo.hidden,
                    src.obs_norm.is_some()
                ),
            });
        }
        p.ac.params = src.ac.params;
        p.obs_norm = src.obs_norm;
        let note =
            format!("{} (iteration {}, {} steps)\n", dir.display(), src.trained.iteration, src.trained.env_steps);
        crate::io::write_atomic(&self.run_dir.join("initialised_from"), note.as_bytes())?;
        Ok(())
    }

    /// [`Trainer::resume`] with the run's total steps changed to `steps` (a finished run goes
    /// on, `train --resume DIR --steps N`); the run's config.toml records the new total.
    pub fn extend(run_dir: &Path, cache: Option<&PathBuf>, steps: u64) -> Result<Self> {
        let mut t = Self::resume(run_dir, cache)?;
        let done = t.policy.trained.env_steps;
        if steps <= done {
            return Err(Error::InvalidValue {
                what: "--steps".into(),
                value: steps.to_string(),
                valid: format!("more than the {done} steps {} has trained", run_dir.display()),
            });
        }
        t.policy.cfg.total_steps = Some(steps);
        crate::io::write_atomic(&run_dir.join("config.toml"), t.policy.cfg.to_toml().as_bytes())?;
        eprintln!("extending {} to {steps} steps", t.policy.cfg.name);
        Ok(t)
    }

    /// Everything a run needs, freshly initialised; the metrics log is not opened for writing
    /// (`create` and `resume` do that).
    fn build(cfg: TrainConfig, run_dir: PathBuf, cache: Option<&PathBuf>) -> Result<Self> {
        let robot = load_robot(&cfg.robot)?;
        let dof = robot.chain.dof();
        cfg.check_memory(crate::env::ObsLayout::new(dof, &cfg.env_params()).dim(), dof)?;
        let world = World::load(&cfg, &robot, cache)?;
        let curriculum = Curriculum::new(cfg.agent.curriculum(), &cfg.curriculum, cfg.collisions);
        let policy = TrainedPolicy::new(cfg, robot);
        let (cfg, chain) = (&policy.cfg, &policy.robot.chain);
        let region = world.workspace.checked_region(&chain.name, curriculum.region, MIN_REGION_POINTS)?;
        let (mut env, device) = world.backend(&policy, cfg.ppo.n_envs)?;
        if env.lockstep().is_some() && !cfg.ppo.normalize_observations {
            crate::backend::gpu::policy::check_shape(policy.layout.dim(), dof, &cfg.ppo.hidden)?;
        }
        eprintln!("environments on {device}");
        env.set_reset_points(&region);
        env.reset();
        let p = &cfg.ppo;
        let adam = Adam::new(policy.ac.params.len(), p.learning_rate, p.adam_eps);
        let updater = Updater::new(p.into());
        Ok(Trainer {
            rng: KeyedRng { seed: cfg.seed },
            pool: crate::backend::threads::pool(cfg.threads),
            log: MetricsLog::open_readonly(&run_dir),
            rollout: Rollout::new(&policy),
            run_dir,
            world,
            env,
            adam,
            updater,
            policy,
            curriculum,
            clock: 0,
            _lock: None,
        })
    }

    /// Iterations the whole run takes.
    pub fn total_iterations(&self) -> u64 {
        self.policy.cfg.total_iterations()
    }

    /// Trains until the run's total steps, or for at most `max_iterations` more iterations,
    /// checkpointing every `checkpoint.every` iterations and at the end of the call (also when a
    /// signal of [`super::stop`] ends it early, after the running iteration); with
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
        let cfg = &self.policy.cfg;
        RunShape {
            total_iterations: self.total_iterations(),
            total_steps: cfg.total_steps(),
            curriculum: cfg.agent.curriculum(),
        }
    }

    /// [`Trainer::run`] reporting to `progress`.
    pub fn run_reporting(&mut self, max_iterations: Option<u32>, progress: &Progress) -> Result<TrainOutcome> {
        let start = Instant::now();
        let total = self.total_iterations();
        let shape = self.shape();
        let every = u64::from(self.policy.cfg.checkpoint.every);
        progress.start(&shape, self.policy.trained.iteration, self.policy.trained.env_steps);
        let mut ran = 0u64;
        let mut stopped_by = None;
        while self.policy.trained.iteration < total && max_iterations.is_none_or(|m| ran < u64::from(m)) {
            if let Some(signal) = super::stop::requested() {
                stopped_by = Some(signal);
                break;
            }
            let row = self.iteration();
            self.log.append(&row)?;
            ran += 1;
            progress.iteration(&shape, &row, start, ran);
            if let Some(what) = diverged(&row.loss, &self.policy.ac, &self.adam) {
                return Err(Error::Diverged {
                    run: self.policy.cfg.name.clone(),
                    iteration: self.policy.trained.iteration,
                    what,
                    kept: checkpoint::latest_name(&self.run_dir).unwrap_or_else(|| "none yet".into()),
                });
            }
            if self.curriculum.due(self.policy.trained.env_steps) {
                self.curriculum_check()?;
            }
            let done = self.policy.trained.iteration;
            if done.is_multiple_of(every) || done == total {
                self.checkpoint()?;
            }
        }
        let done = self.policy.trained.iteration;
        if ran > 0 && !done.is_multiple_of(every) && done != total {
            self.checkpoint()?;
        }
        Ok(TrainOutcome {
            iterations_run: ran,
            finished: done >= total,
            wall_s: start.elapsed().as_secs_f64(),
            stopped_by,
        })
    }

    fn checkpoint(&self) -> Result<PathBuf> {
        let (env, obs) = self.env.snapshot();
        let p = &self.policy;
        checkpoint::save(
            &self.run_dir,
            p.cfg.checkpoint.keep,
            &p.ac,
            &self.adam,
            p.obs_norm.as_ref(),
            &env,
            &obs,
            self.env.extra_state(),
            &self.state(),
            &crate::run::fingerprint::TrainedWith::of(p),
        )
    }

    /// One iteration: rollout, returns, update.
    fn iteration(&mut self) -> IterationLog {
        let t0 = Instant::now();
        let c = self.rollout.collect(self.env.as_mut(), &mut self.policy, &self.rng, &mut self.clock, &self.pool);
        let last_values = c.last_values.unwrap_or_else(|| last_values(self.env.as_ref(), &self.policy));
        let t1 = Instant::now();
        let policy = &mut self.policy;
        let p = &policy.cfg.ppo;
        self.rollout.buf.compute_returns(&last_values, p.gamma, p.gae_lambda);
        let loss = update(
            &mut self.updater,
            &mut policy.ac,
            &mut self.adam,
            &self.rollout.buf,
            &self.rng,
            // The minibatch draw is keyed on the iteration's low 32 bits, wrapping like the
            // clock does.
            policy.trained.iteration as u32,
            &self.pool,
        );
        let t2 = Instant::now();
        let trained = &mut policy.trained;
        trained.iteration += 1;
        let steps = policy.cfg.rollout_len() as u64;
        trained.env_steps += steps;
        let s = RolloutStats::of(&c.ends, policy.params.episode_len);
        IterationLog {
            iteration: trained.iteration,
            env_steps: trained.env_steps,
            sps: steps as f64 / (t2 - t0).as_secs_f64(),
            region: self.curriculum.region,
            episodes: c.ends.len(),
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

    /// Collects one rollout with the current policy, without updating it (inspection and
    /// backend parity tests); the environments and counters advance as in training.
    pub fn sample_rollout(&mut self) -> &RolloutBuffer {
        self.rollout.collect(self.env.as_mut(), &mut self.policy, &self.rng, &mut self.clock, &self.pool);
        &self.rollout.buf
    }

    /// The curriculum's evaluation of the current region, moving the reset points on where it
    /// advances.
    fn curriculum_check(&mut self) -> Result<()> {
        let (p, ws, cur) = (&self.policy, &self.world.workspace, &mut self.curriculum);
        let c = &p.cfg.curriculum;
        let region = ws.region_indices(cur.region);
        let key = Stream::CurriculumEval as u32 + cur.history.len() as u32;
        let len = region.len() as u32;
        let (starts, targets): (Vec<u32>, Vec<u32>) = (0..c.eval_episodes as u32)
            .map(|i| {
                let w = self.rng.words(i, 0, key);
                (region[index(w[0], len) as usize], region[index(w[1], len) as usize])
            })
            .unzip();
        let m = p.evaluate_on(&self.world, &starts, &targets, None)?;
        let moved = cur.check(p.trained.env_steps, &p.cfg.curriculum, p.cfg.collisions, m.mae_cm, m.mjv);
        if moved {
            let next = ws.checked_region(&p.robot.chain.name, cur.region, MIN_REGION_POINTS)?;
            self.env.set_reset_points(&next);
        }
        eprintln!(
            "curriculum at {} steps: region {} MAE {:.2} cm MJV {:.3} → {}",
            p.trained.env_steps,
            cur.region - moved as usize,
            m.mae_cm,
            m.mjv,
            if moved { format!("region {}", cur.region) } else { "stay".into() }
        );
        Ok(())
    }

    /// The counters as a checkpoint records them.
    pub fn state(&self) -> TrainerState {
        let t = self.policy.trained;
        TrainerState {
            iteration: t.iteration,
            env_steps: t.env_steps,
            clock: self.clock,
            curriculum: self.curriculum.clone(),
        }
    }

    /// The final evaluation: the fixed test episodes, without and (hybrid agents) with switching.
    pub fn final_eval(&self) -> Result<FinalEval> {
        self.policy.final_eval(&self.world)
    }

    /// The metrics log file.
    pub fn metrics_path(&self) -> &Path {
        self.log.path()
    }
}
