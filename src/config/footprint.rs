//! The memory a training run takes, estimated from its config before anything is allocated, so
//! that a billion environments or 100,000-wide layers are refused with a figure instead of
//! aborting in the allocator. The estimate is in f64 so that no product of sizes can overflow.

use super::TrainConfig;
use crate::error::Result;
use crate::math::Real;
use crate::workspace::Workspace;

/// Bytes of one stored value (the networks, buffers and environments are all f32).
const VALUE: f64 = size_of::<Real>() as f64;

/// Copies of the parameter vector alive at once: the parameters, their gradient, Adam's two
/// moments, the update's scratch and the rollout's copy (GPU weights or evaluation).
const PARAM_COPIES: f64 = 8.0;

/// Parameters of an MLP `sizes[0] → … → sizes[last]` (weights and biases).
fn mlp_params(sizes: &[f64]) -> f64 {
    sizes.windows(2).map(|w| (w[0] + 1.0) * w[1]).sum()
}

impl TrainConfig {
    /// Estimated peak bytes of a run of this config on a `dof`-joint robot with `obs_dim`
    /// observations: networks and optimiser, rollout buffer, activations, environments and the
    /// workspace sampling.
    pub fn memory_bytes(&self, obs_dim: usize, dof: usize) -> f64 {
        let p = &self.ppo;
        let (obs, act) = (obs_dim as f64, dof as f64);
        let hidden: Vec<f64> = p.hidden.iter().map(|&h| h as f64).collect();
        let sizes = |out: f64| [&[obs][..], &hidden, &[out]].concat();
        let params = mlp_params(&sizes(act)) + act + mlp_params(&sizes(1.0));
        let (envs, steps) = (p.n_envs as f64, p.n_steps as f64);
        // Rows of observations, actions, log-probabilities, values, rewards, dones, advantages
        // and returns.
        let rollout = envs * steps * (obs + 2.0 * act + 6.0);
        // Pre- and post-activation and gradient of every layer of both networks, for a minibatch
        // and for a rollout step of every environment.
        let width: f64 = hidden.iter().sum::<f64>() + obs + act;
        let activations = (p.batch_size as f64 + envs) * width * 2.0 * 3.0;
        // State, outputs and episode ends per environment, for training and for the largest
        // evaluation batch.
        let eval = self.eval.episodes.max(self.curriculum.eval_episodes) as f64;
        let per_env = 10.0 * act + 4.0 * obs + 32.0;
        let environments = (envs + eval) * per_env;
        let workspace = Workspace::sampling_bytes(self.workspace.samples, dof);
        VALUE * (PARAM_COPIES * params + rollout + activations + environments) + workspace
    }

    /// Refuses the run when [`TrainConfig::memory_bytes`] exceeds the available memory.
    pub fn check_memory(&self, obs_dim: usize, dof: usize) -> Result<()> {
        let p = &self.ppo;
        crate::memory::check(
            || {
                format!(
                    "training run '{}' ({} environments × {} steps, hidden {:?}, {} workspace samples)",
                    self.name, p.n_envs, p.n_steps, p.hidden, self.workspace.samples
                )
            },
            self.memory_bytes(obs_dim, dof),
            "lower ppo.n_envs, ppo.n_steps, ppo.batch_size, ppo.hidden or workspace.samples",
        )
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn config(extra: &str) -> TrainConfig {
        let text = format!("robot = \"planar2\"\ntask = \"reach\"\nagent = 3\n{extra}");
        TrainConfig::parse(&text, Path::new("x.toml")).unwrap()
    }

    #[test]
    fn the_thesis_setting_is_small_and_absurd_sizes_are_huge() {
        let thesis = config("").memory_bytes(25, 7);
        assert!(thesis > 1e6 && thesis < 1e9, "{thesis}");
        let envs = config("[ppo]\nn_envs = 1000000000\nn_steps = 50\nbatch_size = 64\n").memory_bytes(25, 7);
        assert!(envs > 1e12, "{envs}");
        let wide = config("[ppo]\nhidden = [100000, 100000]\n").memory_bytes(25, 7);
        assert!(wide > 1e11, "{wide}");
    }
}
