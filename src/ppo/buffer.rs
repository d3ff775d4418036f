//! The rollout buffer: T steps × N environments, step-major (`x[t * N + env]`).

/// One iteration's experience.
#[derive(Clone, Debug)]
pub struct RolloutBuffer {
    /// Steps per environment (T).
    pub n_steps: usize,
    /// Environments (N).
    pub n_envs: usize,
    /// Observation length.
    pub obs_dim: usize,
    /// Action length.
    pub act_dim: usize,
    /// Observations `(T·N, obs_dim)`.
    pub obs: Vec<f32>,
    /// Actions as sampled, before clipping `(T·N, act_dim)`.
    pub actions: Vec<f32>,
    /// Log-probabilities of the sampled actions `(T·N,)`.
    pub log_probs: Vec<f32>,
    /// Value estimates `(T·N,)`.
    pub values: Vec<f32>,
    /// Rewards, with `γ·V(final obs)` added on truncated steps `(T·N,)`.
    pub rewards: Vec<f32>,
    /// 1 where the episode ended after this step (terminated or truncated) `(T·N,)`.
    pub dones: Vec<f32>,
    /// GAE advantages `(T·N,)`.
    pub advantages: Vec<f32>,
    /// Value targets: advantages + values `(T·N,)`.
    pub returns: Vec<f32>,
    /// Steps recorded so far.
    pub len: usize,
}

impl RolloutBuffer {
    /// An empty buffer.
    pub fn new(n_steps: usize, n_envs: usize, obs_dim: usize, act_dim: usize) -> Self {
        let n = n_steps * n_envs;
        RolloutBuffer {
            n_steps,
            n_envs,
            obs_dim,
            act_dim,
            obs: vec![0.0; n * obs_dim],
            actions: vec![0.0; n * act_dim],
            log_probs: vec![0.0; n],
            values: vec![0.0; n],
            rewards: vec![0.0; n],
            dones: vec![0.0; n],
            advantages: vec![0.0; n],
            returns: vec![0.0; n],
            len: 0,
        }
    }

    /// Samples held (T·N).
    pub fn capacity(&self) -> usize {
        self.n_steps * self.n_envs
    }

    /// Records step `self.len` for all environments; `rewards` must already hold the truncation
    /// bootstrap.
    pub fn record_step(
        &mut self,
        obs: &[f32],
        actions: &[f32],
        log_probs: &[f32],
        values: &[f32],
        rewards: &[f32],
        dones: &[f32],
    ) {
        assert!(self.len < self.n_steps, "rollout buffer full");
        let (n, t) = (self.n_envs, self.len);
        self.obs[t * n * self.obs_dim..(t + 1) * n * self.obs_dim].copy_from_slice(obs);
        self.actions[t * n * self.act_dim..(t + 1) * n * self.act_dim].copy_from_slice(actions);
        for (dst, src) in [
            (&mut self.log_probs, log_probs),
            (&mut self.values, values),
            (&mut self.rewards, rewards),
            (&mut self.dones, dones),
        ] {
            dst[t * n..(t + 1) * n].copy_from_slice(src);
        }
        self.len += 1;
    }

    /// Empties the buffer for the next rollout.
    pub fn clear(&mut self) {
        self.len = 0;
    }
}
