//! `update`: epochs × minibatches of the PPO loss with per-minibatch advantage normalisation,
//! global gradient-norm clipping and Adam. Minibatch chunks run in parallel and their gradients
//! are summed in a fixed order (in parallel over fixed parameter blocks), so the result does not
//! depend on the thread count.

use rayon::prelude::*;
use serde::Serialize;

use super::buffer::RolloutBuffer;
use super::loss::{chunk_gradient, ChunkWork};
use crate::policy::gaussian::entropy;
use crate::policy::{ActorCritic, Adam};
use crate::rng::{index, KeyedRng, Stream};

/// Rows per parallel chunk of a minibatch.
pub const CHUNK: usize = 256;

/// Parameters per parallel block of the gradient reduction and the optimiser step.
const PARAM_BLOCK: usize = 16_384;

/// Statistics of one update (means over its minibatches), logged under fixed names.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct LossStats {
    /// Clipped-surrogate policy loss.
    pub policy_loss: f64,
    /// Value loss (mean squared error).
    pub value_loss: f64,
    /// Policy entropy.
    pub entropy: f64,
    /// Approximate KL divergence between the rollout policy and the updated one.
    pub approx_kl: f64,
    /// Share of samples whose ratio left [1−ε, 1+ε].
    pub clip_fraction: f64,
    /// 1 − Var(returns − values) / Var(returns) of the rollout.
    pub explained_variance: f64,
    /// Gradient norm before clipping, averaged.
    pub grad_norm: f64,
    /// Samples × epochs processed.
    pub samples: u64,
}

/// What the update does: the `[ppo]` table's update settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateSettings {
    /// Passes over the buffer.
    pub epochs: usize,
    /// Minibatch size.
    pub batch_size: usize,
    /// ε of the clipped surrogate.
    pub clip_range: f32,
    /// Value-loss coefficient.
    pub vf_coef: f32,
    /// Entropy coefficient.
    pub ent_coef: f32,
    /// Global gradient-norm limit.
    pub max_grad_norm: f32,
}

impl From<&crate::config::train::PpoSection> for UpdateSettings {
    fn from(p: &crate::config::train::PpoSection) -> Self {
        UpdateSettings {
            epochs: p.epochs,
            batch_size: p.batch_size,
            clip_range: p.clip_range,
            vf_coef: p.vf_coef,
            ent_coef: p.ent_coef,
            max_grad_norm: p.max_grad_norm,
        }
    }
}

/// The update's settings and its scratch, reused from update to update.
pub struct Updater {
    /// The settings.
    pub settings: UpdateSettings,
    works: Vec<ChunkWork>,
    grads: Vec<f32>,
    perm: Vec<u32>,
}

impl Updater {
    /// An updater with these settings.
    pub fn new(settings: UpdateSettings) -> Self {
        Updater { settings, works: Vec::new(), grads: Vec::new(), perm: Vec::new() }
    }
}

fn explained_variance(values: &[f32], returns: &[f32]) -> f64 {
    let n = returns.len() as f64;
    let mean = |f: &dyn Fn(usize) -> f64| (0..returns.len()).map(f).sum::<f64>() / n;
    let mr = mean(&|i| returns[i] as f64);
    let var_r = mean(&|i| (returns[i] as f64 - mr).powi(2));
    let md = mean(&|i| (returns[i] - values[i]) as f64);
    let var_d = mean(&|i| ((returns[i] - values[i]) as f64 - md).powi(2));
    if var_r == 0.0 {
        f64::NAN
    } else {
        1.0 - var_d / var_r
    }
}

/// A random permutation of `0..n` (Fisher–Yates, keyed on iteration and epoch).
fn permutation(perm: &mut Vec<u32>, n: usize, rng: &KeyedRng, iteration: u32, epoch: u32) {
    perm.clear();
    perm.extend(0..n as u32);
    for i in (1..n).rev() {
        let w = rng.words(i as u32, iteration, Stream::Minibatch as u32 + epoch)[0];
        let j = index(w, i as u32 + 1) as usize;
        perm.swap(i, j);
    }
}

/// `grads` = the sum of the chunks' gradients, in parallel over fixed parameter blocks; each
/// element is summed in chunk order, so the result does not depend on the thread count.
fn sum_gradients(works: &[ChunkWork], grads: &mut [f32], pool: &rayon::ThreadPool) {
    pool.install(|| {
        grads.par_chunks_mut(PARAM_BLOCK).enumerate().for_each(|(b, g)| {
            let (off, n) = (b * PARAM_BLOCK, g.len());
            g.copy_from_slice(&works[0].grads[off..off + n]);
            for w in &works[1..] {
                for (x, c) in g.iter_mut().zip(&w.grads[off..off + n]) {
                    *x += c;
                }
            }
        })
    });
}

/// The Euclidean norm of `grads`, accumulated in f64 over fixed parameter blocks in parallel and
/// summed in block order (deterministic for any thread count).
fn grad_norm(grads: &[f32], pool: &rayon::ThreadPool) -> f64 {
    pool.install(|| {
        grads
            .par_chunks(PARAM_BLOCK)
            .map(|g| g.iter().map(|v| (*v as f64) * (*v as f64)).sum::<f64>())
            .collect::<Vec<f64>>()
    })
    .iter()
    .sum::<f64>()
    .sqrt()
}

/// Runs the PPO update on `buf` (advantages and returns computed) and returns its statistics.
pub fn update(
    u: &mut Updater,
    ac: &mut ActorCritic,
    adam: &mut Adam,
    buf: &RolloutBuffer,
    rng: &KeyedRng,
    iteration: u32,
    pool: &rayon::ThreadPool,
) -> LossStats {
    let n = buf.capacity();
    let mut stats =
        LossStats { explained_variance: explained_variance(&buf.values, &buf.returns), ..Default::default() };
    let mut minibatches = 0usize;
    for epoch in 0..u.settings.epochs {
        let mut perm = std::mem::take(&mut u.perm);
        permutation(&mut perm, n, rng, iteration, epoch as u32);
        for mb in perm.chunks(u.settings.batch_size) {
            let len = mb.len() as f64;
            let mean = mb.iter().map(|&i| buf.advantages[i as usize] as f64).sum::<f64>() / len;
            // Unbiased std, as torch.Tensor.std().
            let var = mb.iter().map(|&i| (buf.advantages[i as usize] as f64 - mean).powi(2)).sum::<f64>()
                / (len - 1.0).max(1.0);
            let (mean, std) = (mean as f32, var.sqrt() as f32);
            let chunks: Vec<&[u32]> = mb.chunks(CHUNK).collect();
            u.works.resize_with(chunks.len().max(u.works.len()), ChunkWork::default);
            let settings = &u.settings;
            let model: &ActorCritic = ac;
            pool.install(|| {
                u.works[..chunks.len()]
                    .par_iter_mut()
                    .zip(chunks.par_iter())
                    .for_each(|(w, idx)| chunk_gradient(model, buf, idx, mean, std, mb.len(), settings, w))
            });
            let works = &u.works[..chunks.len()];
            u.grads.resize(ac.params.len(), 0.0);
            sum_gradients(works, &mut u.grads, pool);
            for w in works {
                stats.policy_loss += w.sums.policy / len;
                stats.value_loss += w.sums.value / len;
                stats.approx_kl += w.sums.approx_kl / len;
                stats.clip_fraction += w.sums.clipped / len;
            }
            for g in &mut u.grads[ac.log_std_range()] {
                *g -= u.settings.ent_coef;
            }
            stats.entropy += entropy(ac.log_std()) as f64;
            let norm = grad_norm(&u.grads, pool);
            stats.grad_norm += norm;
            let max = u.settings.max_grad_norm as f64;
            let scale = if norm > max { (max / (norm + 1e-6)) as f32 } else { 1.0 };
            pool.install(|| adam.step_scaled(&mut ac.params, &u.grads, scale));
            minibatches += 1;
        }
        u.perm = perm;
    }
    let m = minibatches.max(1) as f64;
    for v in [
        &mut stats.policy_loss,
        &mut stats.value_loss,
        &mut stats.entropy,
        &mut stats.approx_kl,
        &mut stats.clip_fraction,
        &mut stats.grad_norm,
    ] {
        *v /= m;
    }
    stats.samples = (n * u.settings.epochs) as u64;
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_is_a_permutation() {
        let mut p = Vec::new();
        permutation(&mut p, 1000, &KeyedRng { seed: 1 }, 3, 2);
        let mut s = p.clone();
        s.sort();
        assert_eq!(s, (0..1000).collect::<Vec<u32>>());
        assert_ne!(p, s);
    }

    #[test]
    fn explained_variance_of_perfect_and_constant_predictions() {
        assert_eq!(explained_variance(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]), 1.0);
        assert!((explained_variance(&[2.0, 2.0, 2.0], &[1.0, 2.0, 3.0])).abs() < 1e-12);
    }
}
