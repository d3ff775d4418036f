//! Separate actor and critic MLPs plus the Gaussian head's log-std, as one flat parameter vector
//! `[actor | log_std | critic]` so that Adam, gradient clipping and checkpoints see one array.

use std::ops::Range;

use super::init::orthogonal;
use super::matmul::{Kernel, Precision};
use super::mlp::{self, MlpCache, MlpShape};
use crate::rng::KeyedRng;

/// The policy and value networks.
#[derive(Clone, Debug, PartialEq)]
pub struct ActorCritic {
    /// Observation length.
    pub obs_dim: usize,
    /// Action length.
    pub act_dim: usize,
    /// Actor: observation → action mean.
    pub actor: MlpShape,
    /// Critic: observation → value.
    pub critic: MlpShape,
    /// All parameters.
    pub params: Vec<f32>,
    /// The kernel of every matrix product, forward and backward.
    pub kernel: Kernel,
}

/// Activations of one batch through both networks.
#[derive(Clone, Debug, Default)]
pub struct Caches {
    /// Actor activations.
    pub actor: MlpCache,
    /// Critic activations.
    pub critic: MlpCache,
}

impl ActorCritic {
    /// Networks with `hidden` tanh layers, orthogonally initialised (gain √2 hidden, 0.01 policy
    /// head, 1 value head), zero biases and log-std `log_std_init`, from `seed`; products in fp32
    /// until [`ActorCritic::with_precision`] says otherwise.
    pub fn new(obs_dim: usize, act_dim: usize, hidden: &[usize], log_std_init: f32, seed: u32) -> Self {
        let actor = MlpShape::new(obs_dim, hidden, act_dim);
        let critic = MlpShape::new(obs_dim, hidden, 1);
        let rng = KeyedRng { seed };
        let mut params = Vec::with_capacity(actor.n_params() + act_dim + critic.n_params());
        for (net, shape, head_gain) in [(0u32, &actor, 0.01f32), (1, &critic, 1.0)] {
            for l in 0..shape.layers() {
                let gain = if l + 1 == shape.layers() { head_gain } else { std::f32::consts::SQRT_2 };
                params.extend(orthogonal(shape.sizes[l + 1], shape.sizes[l], gain, &rng, 1000 * (net + 1) + l as u32));
                params.extend(std::iter::repeat_n(0.0, shape.sizes[l + 1]));
            }
            if net == 0 {
                params.extend(std::iter::repeat_n(log_std_init, act_dim));
            }
        }
        ActorCritic { obs_dim, act_dim, actor, critic, params, kernel: Kernel::Fp32 }
    }

    /// The same networks with their products in `precision` (on the kernel it resolves to here).
    pub fn with_precision(mut self, precision: Precision) -> Self {
        self.kernel = precision.kernel();
        self
    }

    /// Where the actor's parameters sit.
    pub fn actor_range(&self) -> Range<usize> {
        0..self.actor.n_params()
    }

    /// Where the log-std sits.
    pub fn log_std_range(&self) -> Range<usize> {
        let a = self.actor.n_params();
        a..a + self.act_dim
    }

    /// Where the critic's parameters sit.
    pub fn critic_range(&self) -> Range<usize> {
        let s = self.actor.n_params() + self.act_dim;
        s..s + self.critic.n_params()
    }

    /// The log-std.
    pub fn log_std(&self) -> &[f32] {
        &self.params[self.log_std_range()]
    }

    /// Forward pass of both networks over `batch` observations `(batch, obs_dim)`; the action
    /// means are `caches.actor.acts.last()` `(batch, act_dim)`, the values
    /// `caches.critic.acts.last()` `(batch,)`.
    pub fn forward(&self, obs: &[f32], batch: usize, caches: &mut Caches) {
        self.forward_actor(obs, batch, &mut caches.actor);
        self.forward_critic(obs, batch, &mut caches.critic);
    }

    /// Actor forward only.
    pub fn forward_actor(&self, obs: &[f32], batch: usize, cache: &mut MlpCache) {
        mlp::forward(self.kernel, &self.actor, &self.params[self.actor_range()], obs, batch, cache);
    }

    /// Critic forward only.
    pub fn forward_critic(&self, obs: &[f32], batch: usize, cache: &mut MlpCache) {
        mlp::forward(self.kernel, &self.critic, &self.params[self.critic_range()], obs, batch, cache);
    }
}

/// Clips each row of `actions` `(n, dof)` to ±`limits` `(dof,)`.
pub fn clip_actions(actions: &mut [f32], limits: &[f32]) {
    for row in actions.chunks_exact_mut(limits.len()) {
        for (a, l) in row.iter_mut().zip(limits) {
            *a = a.clamp(-l, *l);
        }
    }
}

/// The output of a forward pass (the last layer's activations).
pub fn output(cache: &MlpCache) -> &[f32] {
    cache.acts.last().map(Vec::as_slice).unwrap_or(&[])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_and_initial_outputs() {
        let ac = ActorCritic::new(25, 7, &[128, 128, 128], 0.0, 1);
        let n_actor = (25 * 128 + 128) + 2 * (128 * 128 + 128) + (128 * 7 + 7);
        let n_critic = (25 * 128 + 128) + 2 * (128 * 128 + 128) + (128 + 1);
        assert_eq!(ac.params.len(), n_actor + 7 + n_critic);
        assert!(ac.log_std().iter().all(|&v| v == 0.0));
        let obs = vec![0.5; 3 * 25];
        let mut c = Caches::default();
        ac.forward(&obs, 3, &mut c);
        // A 0.01-gain head keeps the initial means near zero.
        assert!(output(&c.actor).iter().all(|m| m.abs() < 0.2), "{:?}", output(&c.actor));
        assert_eq!(output(&c.critic).len(), 3);
    }
}
