//! `act`: the policy's stochastic actions for a batch of observations.

use crate::policy::actor_critic::{output, Caches};
use crate::policy::gaussian::Gaussian;
use crate::policy::ActorCritic;
use crate::rng::{KeyedRng, Stream};

/// Samples `a = mean + σ·ε` for each of `n` observations (ε keyed on (seed, env, `step`)),
/// writing actions `(n, act_dim)`, their log-probabilities and the critic's values `(n,)`.
#[allow(clippy::too_many_arguments)]
pub fn act(
    ac: &ActorCritic,
    obs: &[f32],
    n: usize,
    rng: &KeyedRng,
    step: u32,
    caches: &mut Caches,
    actions: &mut Vec<f32>,
    log_probs: &mut Vec<f32>,
    values: &mut Vec<f32>,
) {
    ac.forward(obs, n, caches);
    let d = ac.act_dim;
    let mean = output(&caches.actor);
    let log_std = ac.log_std();
    let dist = Gaussian::new(log_std);
    actions.resize(n * d, 0.0);
    log_probs.resize(n, 0.0);
    for e in 0..n {
        let a = &mut actions[e * d..(e + 1) * d];
        for k in 0..d {
            let eps = rng.normals(e as u32, step, Stream::Action as u32 + (k / 4) as u32)[k % 4];
            a[k] = mean[e * d + k] + log_std[k].exp() * eps;
        }
        log_probs[e] = dist.log_prob(a, &mean[e * d..(e + 1) * d]);
    }
    values.clear();
    values.extend_from_slice(output(&caches.critic));
}
