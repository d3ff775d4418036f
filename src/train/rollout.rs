//! One rollout: T steps × N environments of the current stochastic policy into the rollout
//! buffer, with the truncation bootstrap, the ended episodes and the last values for GAE. Where
//! the environments run on a GPU and observations are not normalised, the lockstep rollout
//! (policy and environment kernels in one submission, `backend::gpu::rollout`) fills the buffer
//! from its one readback; otherwise the policy acts on the CPU step by step.

use crate::backend::gpu::rollout::GpuRollout;
use crate::backend::{EndedEpisode, EnvBackend};
use crate::policy::actor_critic::clip_actions;
use crate::policy::actor_critic::output;
use crate::policy::MlpCache;
use crate::ppo::act::{act, ActScratch};
use crate::ppo::RolloutBuffer;
use crate::rng::KeyedRng;
use crate::run::TrainedPolicy;

/// The rollout buffer, and the GPU rollout's kernels once the first lockstep rollout built them.
pub struct Rollout {
    /// The last rollout's experience.
    pub buf: RolloutBuffer,
    gpu: Option<GpuRollout>,
}

/// What a rollout produced besides the buffer.
pub struct Collected {
    /// Every episode that ended.
    pub ends: Vec<EndedEpisode>,
    /// The critic's values of the observations after the last step `(N,)`, where the lockstep
    /// rollout computed them ([`last_values`] computes them otherwise).
    pub last_values: Option<Vec<f32>>,
}

/// Means over the episodes that ended in a rollout (NaN when none did).
pub struct RolloutStats {
    /// Return.
    pub ret: f64,
    /// Length (steps).
    pub len: f64,
    /// Share ending within 1 cm.
    pub sr1: f64,
    /// Share ending within 5 cm.
    pub sr5: f64,
    /// Final distance (cm).
    pub dist_cm: f64,
    /// Share that ended before `episode_len` steps: terminations, i.e. self-collisions.
    pub collision_rate: f64,
}

impl RolloutStats {
    /// The means over `ends` of episodes at most `episode_len` steps long.
    pub fn of(ends: &[EndedEpisode], episode_len: u32) -> Self {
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
}

impl Rollout {
    /// An empty buffer for `policy`'s run.
    pub fn new(policy: &TrainedPolicy) -> Self {
        let p = &policy.cfg.ppo;
        Rollout { buf: RolloutBuffer::new(p.n_steps, p.n_envs, policy.ac.obs_dim, policy.ac.act_dim), gpu: None }
    }

    /// Collects one rollout of `policy` on `env`, advancing the environments, the noise `clock`
    /// and (where the run normalises) the observation statistics; on the CPU the policy's
    /// forward pass runs on `pool`.
    pub fn collect(
        &mut self,
        env: &mut dyn EnvBackend,
        policy: &mut TrainedPolicy,
        rng: &KeyedRng,
        clock: &mut u32,
        pool: &rayon::ThreadPool,
    ) -> Collected {
        if let Some(c) = self.collect_on_gpu(env, policy, clock) {
            return c;
        }
        Collected { ends: self.collect_on_cpu(env, policy, rng, clock, pool), last_values: None }
    }

    /// The lockstep rollout, where the environments run on a GPU and observations are not
    /// normalised: T steps of policy and environment kernels in one submission, one readback.
    /// `None` for the per-step path.
    fn collect_on_gpu(
        &mut self,
        env: &mut dyn EnvBackend,
        policy: &TrainedPolicy,
        clock: &mut u32,
    ) -> Option<Collected> {
        if policy.obs_norm.is_some() {
            return None;
        }
        let gpu = env.lockstep()?;
        let (p, ac) = (&policy.cfg.ppo, &policy.ac);
        let r = self
            .gpu
            .get_or_insert_with(|| GpuRollout::new(gpu, ac, p.n_steps, p.gamma, policy.cfg.seed, &policy.limits))
            .collect(gpu, &ac.params, *clock);
        *clock = clock.wrapping_add(p.n_steps as u32);
        let b = &mut self.buf;
        b.obs.copy_from_slice(r.obs());
        b.actions.copy_from_slice(r.actions());
        b.log_probs.copy_from_slice(r.log_probs());
        b.values.copy_from_slice(r.values());
        b.rewards.copy_from_slice(r.rewards());
        b.dones.copy_from_slice(r.dones());
        b.len = p.n_steps;
        Some(Collected { ends: r.ends(), last_values: Some(r.last_values().to_vec()) })
    }

    /// Fills the rollout buffer step by step; returns each episode that ended.
    fn collect_on_cpu(
        &mut self,
        env: &mut dyn EnvBackend,
        policy: &mut TrainedPolicy,
        rng: &KeyedRng,
        clock: &mut u32,
        pool: &rayon::ThreadPool,
    ) -> Vec<EndedEpisode> {
        let n = policy.cfg.ppo.n_envs;
        let dim = policy.ac.obs_dim;
        let gamma = policy.cfg.ppo.gamma;
        let (mut obs, mut actions, mut log_probs, mut values) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let (mut clipped, mut rewards, mut dones, mut final_obs, mut trunc) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut scratch = ActScratch::default();
        let mut critic = MlpCache::default();
        let mut ends = Vec::new();
        self.buf.clear();
        let mut final_input = Vec::new();
        for _ in 0..policy.cfg.ppo.n_steps {
            if let Some(norm) = &mut policy.obs_norm {
                norm.update(&env.outputs().obs, n);
            }
            policy.network_input(&env.outputs().obs, &mut obs);
            act(&policy.ac, &obs, n, rng, *clock, pool, &mut scratch, &mut actions, &mut log_probs, &mut values);
            clipped.clone_from(&actions);
            clip_actions(&mut clipped, &policy.limits);
            env.step(&clipped);
            let o = env.outputs();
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
                policy.network_input(&final_obs, &mut final_input);
                policy.ac.forward_critic(&final_input, trunc.len(), &mut critic);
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
            *clock = clock.wrapping_add(1);
        }
        ends
    }
}

/// The critic's values of `env`'s current observations.
pub fn last_values(env: &dyn EnvBackend, policy: &TrainedPolicy) -> Vec<f32> {
    let mut cache = MlpCache::default();
    let mut input = Vec::new();
    policy.network_input(&env.outputs().obs, &mut input);
    policy.ac.forward_critic(&input, policy.cfg.ppo.n_envs, &mut cache);
    output(&cache).to_vec()
}
