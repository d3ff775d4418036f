//! `act`: the policy's stochastic actions for a batch of observations, its rows split into
//! blocks that run in parallel.

use rayon::prelude::*;

use crate::policy::actor_critic::{output, Caches};
use crate::policy::gaussian::Gaussian;
use crate::policy::ActorCritic;
use crate::rng::{KeyedRng, Stream};

/// The most rows a block of the batch gets. The batch is cut into `ceil(n / MAX_BLOCK_ROWS)`
/// blocks of equal share, a split set by `n` alone, so the actions do not depend on the thread
/// count (the SGEMM's blocking, and with it a row's last bits, can depend on how many rows the
/// product has).
pub const MAX_BLOCK_ROWS: usize = 64;

/// Rows per block of a batch of `n` (the last block may be shorter); at least 1.
pub fn block_rows(n: usize) -> usize {
    n.div_ceil(n.div_ceil(MAX_BLOCK_ROWS).max(1)).max(1)
}

/// Activations of each block, reused from step to step.
#[derive(Default)]
pub struct ActScratch {
    blocks: Vec<Caches>,
}

/// What sampling needs besides the means, shared by every block of a step: the distribution,
/// σ = exp(log σ) and the noise's key.
struct Sampler<'a> {
    dist: Gaussian<'a>,
    std: Vec<f32>,
    rng: &'a KeyedRng,
    step: u32,
}

impl Sampler<'_> {
    /// `a = mean + σ·ε` for environment `env` and its log-probability; ε comes four dimensions
    /// per draw of the keyed generator.
    fn sample(&self, env: u32, mean: &[f32], a: &mut [f32]) -> f32 {
        for (g, (a, (m, s))) in a.chunks_mut(4).zip(mean.chunks(4).zip(self.std.chunks(4))).enumerate() {
            let eps = self.rng.normals(env, self.step, Stream::Action as u32 + g as u32);
            for (k, a) in a.iter_mut().enumerate() {
                *a = m[k] + s[k] * eps[k];
            }
        }
        self.dist.log_prob(a, mean)
    }
}

/// Samples `a = mean + σ·ε` for each of `n` observations (ε keyed on (seed, env, `step`)),
/// writing actions `(n, act_dim)`, their log-probabilities and the critic's values `(n,)`; the
/// blocks of [`block_rows`] rows run on `pool`.
#[allow(clippy::too_many_arguments)]
pub fn act(
    ac: &ActorCritic,
    obs: &[f32],
    n: usize,
    rng: &KeyedRng,
    step: u32,
    pool: &rayon::ThreadPool,
    scratch: &mut ActScratch,
    actions: &mut Vec<f32>,
    log_probs: &mut Vec<f32>,
    values: &mut Vec<f32>,
) {
    let (d, rows) = (ac.act_dim, block_rows(n));
    let log_std = ac.log_std();
    let sampler = Sampler { dist: Gaussian::new(log_std), std: log_std.iter().map(|l| l.exp()).collect(), rng, step };
    scratch.blocks.resize_with(n.div_ceil(rows), Caches::default);
    actions.resize(n * d, 0.0);
    log_probs.resize(n, 0.0);
    values.resize(n, 0.0);
    let blocks = scratch
        .blocks
        .par_iter_mut()
        .zip(obs[..n * ac.obs_dim].par_chunks(rows * ac.obs_dim))
        .zip(actions.par_chunks_mut(rows * d))
        .zip(log_probs.par_chunks_mut(rows))
        .zip(values.par_chunks_mut(rows))
        .enumerate();
    pool.install(|| {
        blocks.for_each(|(b, ((((caches, obs), actions), log_probs), values))| {
            let m = log_probs.len();
            ac.forward(obs, m, caches);
            let mean = output(&caches.actor);
            for (r, (a, lp)) in actions.chunks_exact_mut(d).zip(log_probs.iter_mut()).enumerate() {
                *lp = sampler.sample((b * rows + r) as u32, &mean[r * d..(r + 1) * d], a);
            }
            values.copy_from_slice(output(&caches.critic));
        })
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_even_shares_set_by_the_batch() {
        assert_eq!(block_rows(0), 1);
        assert_eq!(block_rows(1), 1);
        assert_eq!(block_rows(64), 64);
        assert_eq!(block_rows(65), 33, "two blocks of 33 and 32");
        assert_eq!(block_rows(100), 50);
        assert_eq!(block_rows(1000), 63, "16 blocks, the last of 55");
    }

    /// The same actions, log-probabilities and values, bit for bit, on one thread and on three,
    /// for a batch that splits into uneven blocks; and each is the one-row sample of its mean.
    #[test]
    fn actions_do_not_depend_on_the_thread_count() {
        let ac = ActorCritic::new(25, 7, &[128, 128, 128], -0.5, 3);
        let n = 130;
        let rng = KeyedRng { seed: 9 };
        let obs: Vec<f32> = (0..n * 25).map(|i| rng.normals(i as u32, 4, 0)[0]).collect();
        let run = |threads: usize| {
            let pool = crate::backend::threads::pool(threads);
            let (mut a, mut lp, mut v) = (Vec::new(), Vec::new(), Vec::new());
            act(&ac, &obs, n, &rng, 17, &pool, &mut ActScratch::default(), &mut a, &mut lp, &mut v);
            (a, lp, v)
        };
        let bits = |x: &[f32]| x.iter().map(|f| f.to_bits()).collect::<Vec<u32>>();
        let ((a1, lp1, v1), (a3, lp3, v3)) = (run(1), run(3));
        assert_eq!((bits(&a1), bits(&lp1), bits(&v1)), (bits(&a3), bits(&lp3), bits(&v3)));
        let mut caches = Caches::default();
        ac.forward(&obs, n, &mut caches);
        let dist = Gaussian::new(ac.log_std());
        for e in 0..n {
            let (a, m) = (&a1[e * 7..(e + 1) * 7], &output(&caches.actor)[e * 7..(e + 1) * 7]);
            assert!((dist.log_prob(a, m) - lp1[e]).abs() < 1e-4, "env {e}");
            assert!((output(&caches.critic)[e] - v1[e]).abs() < 1e-5, "env {e}");
        }
    }
}
