//! The PPO loss on a chunk of a minibatch, forward and backward:
//! `L = −mean(min(r·A, clip(r, 1−ε, 1+ε)·A)) + c_v·mean((V − R)²) − c_e·entropy`.
//! Chunks of one minibatch are processed in parallel; each writes its share (already divided by
//! the minibatch size) into its own gradient vector.

use super::buffer::RolloutBuffer;
use super::update::UpdateSettings;
use crate::policy::actor_critic::{output, Caches};
use crate::policy::gaussian::Gaussian;
use crate::policy::{mlp, ActorCritic};

/// The clipped surrogate `min(r·A, clip(r)·A)` and its derivative with respect to log r
/// (the derivative of r·A is r·A; the clipped branch, when it is the minimum, has none).
#[inline]
pub fn surrogate(ratio: f32, adv: f32, clip: f32) -> (f32, f32) {
    let unclipped = ratio * adv;
    let clipped = ratio.clamp(1.0 - clip, 1.0 + clip) * adv;
    if unclipped <= clipped {
        (unclipped, unclipped)
    } else {
        (clipped, 0.0)
    }
}

/// Sums a chunk contributes to the minibatch statistics.
#[derive(Clone, Copy, Debug, Default)]
pub struct ChunkSums {
    /// Σ −surrogate.
    pub policy: f64,
    /// Σ (V − R)².
    pub value: f64,
    /// Σ ((r − 1) − log r), the approximate KL of Schulman's blog.
    pub approx_kl: f64,
    /// Samples with |r − 1| > ε.
    pub clipped: f64,
}

/// Scratch of one chunk, reused across minibatches.
#[derive(Clone, Debug, Default)]
pub struct ChunkWork {
    obs: Vec<f32>,
    d_mean: Vec<f32>,
    d_value: Vec<f32>,
    caches: Caches,
    /// This chunk's gradient `(n_params,)`.
    pub grads: Vec<f32>,
    /// This chunk's statistics.
    pub sums: ChunkSums,
}

/// Gradient of the loss over samples `idx` of `buf`, normalising advantages with
/// (`adv_mean`, `adv_std`) and dividing by the minibatch size `mb_len`.
#[allow(clippy::too_many_arguments)]
pub fn chunk_gradient(
    ac: &ActorCritic,
    buf: &RolloutBuffer,
    idx: &[u32],
    adv_mean: f32,
    adv_std: f32,
    mb_len: usize,
    settings: &UpdateSettings,
    w: &mut ChunkWork,
) {
    let (b, od, ad) = (idx.len(), buf.obs_dim, buf.act_dim);
    w.obs.resize(b * od, 0.0);
    for (row, &i) in w.obs.chunks_exact_mut(od).zip(idx) {
        let i = i as usize;
        row.copy_from_slice(&buf.obs[i * od..(i + 1) * od]);
    }
    ac.forward(&w.obs, b, &mut w.caches);
    let mean = output(&w.caches.actor);
    let value = output(&w.caches.critic);
    let dist = Gaussian::new(ac.log_std());
    // The networks' backward passes write every gradient but the log-std's, which the loss
    // below adds into.
    w.grads.resize(ac.params.len(), 0.0);
    w.grads[ac.log_std_range()].fill(0.0);
    w.d_mean.clear();
    w.d_mean.resize(b * ad, 0.0);
    w.d_value.resize(b, 0.0);
    let ls_range = ac.log_std_range();
    let mut sums = ChunkSums::default();
    let inv_mb = 1.0 / mb_len as f32;
    for (r, &i) in idx.iter().enumerate() {
        let i = i as usize;
        let a = &buf.actions[i * ad..(i + 1) * ad];
        let m = &mean[r * ad..(r + 1) * ad];
        let log_ratio = dist.log_prob(a, m) - buf.log_probs[i];
        let ratio = log_ratio.exp();
        let adv = (buf.advantages[i] - adv_mean) / (adv_std + 1e-8);
        let (s, ds) = surrogate(ratio, adv, settings.clip_range);
        sums.policy -= s as f64;
        sums.approx_kl += ((ratio - 1.0) - log_ratio) as f64;
        sums.clipped += ((ratio - 1.0).abs() > settings.clip_range) as u8 as f64;
        // ∂L/∂log π = −ds / mb.
        let (d_mean, d_log_std) = (&mut w.d_mean[r * ad..(r + 1) * ad], &mut w.grads[ls_range.clone()]);
        dist.log_prob_backward(a, m, -ds * inv_mb, d_mean, d_log_std);
        let err = value[r] - buf.returns[i];
        sums.value += (err * err) as f64;
        w.d_value[r] = settings.vf_coef * 2.0 * err * inv_mb;
    }
    let (actor_g, rest) = w.grads.split_at_mut(ls_range.start);
    let critic_g = &mut rest[ls_range.len()..];
    mlp::backward(ac.kernel, &ac.actor, &ac.params[ac.actor_range()], &w.obs, &mut w.caches.actor, &w.d_mean, actor_g);
    mlp::backward(
        ac.kernel,
        &ac.critic,
        &ac.params[ac.critic_range()],
        &w.obs,
        &mut w.caches.critic,
        &w.d_value,
        critic_g,
    );
    w.sums = sums;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surrogate_branches() {
        let eps = 0.2;
        // A > 0, r inside: unclipped, gradient r·A.
        assert_eq!(surrogate(1.1, 2.0, eps), (2.2, 2.2));
        // A > 0, r above 1+ε: clipped at 1.2·A, no gradient.
        assert_eq!(surrogate(1.5, 2.0, eps), (2.4, 0.0));
        // A > 0, r below 1−ε: the unclipped term is the minimum, gradient flows.
        assert_eq!(surrogate(0.5, 2.0, eps), (1.0, 1.0));
        // A < 0, r below 1−ε: clipped at 0.8·A, no gradient.
        let (v, g) = surrogate(0.5, -2.0, eps);
        assert!((v + 1.6).abs() < 1e-6 && g == 0.0);
        // A < 0, r above 1+ε: unclipped is the minimum, gradient flows.
        assert_eq!(surrogate(1.5, -2.0, eps), (-3.0, -3.0));
    }
}
