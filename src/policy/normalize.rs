//! Running observation normalisation, as Stable-Baselines3's `VecNormalize`: per-dimension mean
//! and variance merged batch by batch (Chan et al.'s parallel algorithm), observations mapped to
//! `clip((x − mean) / sqrt(var + 1e-8), ±clip)`.

/// The clip applied to normalised observations.
pub const CLIP: f32 = 10.0;

/// Running statistics of the observations.
#[derive(Clone, Debug, PartialEq)]
pub struct ObsNorm {
    /// Observations seen (starts at 1e-4, as SB3).
    pub count: f64,
    /// Per-dimension mean.
    pub mean: Vec<f64>,
    /// Per-dimension variance.
    pub var: Vec<f64>,
    /// Output clip.
    pub clip: f32,
}

impl ObsNorm {
    /// Fresh statistics for `dim`-long observations.
    pub fn new(dim: usize, clip: f32) -> Self {
        ObsNorm { count: 1e-4, mean: vec![0.0; dim], var: vec![1.0; dim], clip }
    }

    /// Merges a batch of `n` observations `(n, dim)`.
    pub fn update(&mut self, obs: &[f32], n: usize) {
        let dim = self.mean.len();
        let nb = n as f64;
        for k in 0..dim {
            let m = (0..n).map(|e| obs[e * dim + k] as f64).sum::<f64>() / nb;
            let v = (0..n).map(|e| (obs[e * dim + k] as f64 - m).powi(2)).sum::<f64>() / nb;
            let delta = m - self.mean[k];
            let total = self.count + nb;
            let m2 = self.var[k] * self.count + v * nb + delta * delta * self.count * nb / total;
            self.mean[k] += delta * nb / total;
            self.var[k] = m2 / total;
        }
        self.count += nb;
    }

    /// Normalises `obs` `(n, dim)` into `out`.
    pub fn apply(&self, obs: &[f32], out: &mut Vec<f32>) {
        let dim = self.mean.len();
        out.clear();
        out.extend(obs.iter().enumerate().map(|(i, &x)| {
            let k = i % dim;
            (((x as f64 - self.mean[k]) / (self.var[k] + 1e-8).sqrt()) as f32).clamp(-self.clip, self.clip)
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_batches_match_the_whole_sample() {
        let data: Vec<f32> = (0..40).map(|i| ((i * 7) % 11) as f32 * 0.5 - 1.0).collect(); // 20 × 2
        let mut a = ObsNorm::new(2, 10.0);
        a.update(&data[..16], 8);
        a.update(&data[16..], 12);
        for k in 0..2 {
            let xs: Vec<f64> = (0..20).map(|e| data[e * 2 + k] as f64).collect();
            let m = xs.iter().sum::<f64>() / 20.0;
            let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 20.0;
            assert!(
                (a.mean[k] - m).abs() < 1e-4 && (a.var[k] - v).abs() < 1e-3,
                "{k}: {} {} vs {m} {v}",
                a.mean[k],
                a.var[k]
            );
        }
        let mut out = Vec::new();
        a.apply(&[a.mean[0] as f32, 1e9], &mut out);
        assert!(out[0].abs() < 1e-5 && out[1] == 10.0);
    }
}
