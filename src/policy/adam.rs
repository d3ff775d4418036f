//! Adam (Kingma & Ba 2015) with PyTorch's bias correction, over one flat parameter vector.

use serde::{Deserialize, Serialize};

/// Adam's moments and step count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Adam {
    /// Learning rate.
    pub lr: f32,
    /// First-moment decay β1.
    pub beta1: f32,
    /// Second-moment decay β2.
    pub beta2: f32,
    /// Denominator epsilon.
    pub eps: f32,
    /// Steps taken.
    pub t: u64,
    /// First moments.
    pub m: Vec<f32>,
    /// Second moments.
    pub v: Vec<f32>,
}

impl Adam {
    /// Adam for `n` parameters with PyTorch's defaults for the betas.
    pub fn new(n: usize, lr: f32, eps: f32) -> Self {
        Adam { lr, beta1: 0.9, beta2: 0.999, eps, t: 0, m: vec![0.0; n], v: vec![0.0; n] }
    }

    /// One update of `params` with gradient `g`.
    pub fn step(&mut self, params: &mut [f32], g: &[f32]) {
        self.step_scaled(params, g, 1.0);
    }

    /// One update with gradient `scale · g` (gradient clipping folds in here), in parallel over
    /// fixed blocks of parameters on the current rayon pool; every element is independent, so
    /// the result does not depend on the thread count.
    pub fn step_scaled(&mut self, params: &mut [f32], g: &[f32], scale: f32) {
        use rayon::prelude::*;
        self.t += 1;
        let bc1 = 1.0 - (self.beta1 as f64).powi(self.t as i32);
        let bc2 = 1.0 - (self.beta2 as f64).powi(self.t as i32);
        let step = (self.lr as f64 / bc1) as f32;
        let sqrt_bc2 = bc2.sqrt() as f32;
        let (b1, b2, eps) = (self.beta1, self.beta2, self.eps);
        const BLOCK: usize = 16_384;
        params
            .par_chunks_mut(BLOCK)
            .zip(self.m.par_chunks_mut(BLOCK))
            .zip(self.v.par_chunks_mut(BLOCK))
            .zip(g.par_chunks(BLOCK))
            .for_each(|(((p, m), v), g)| {
                for i in 0..p.len() {
                    let gi = g[i] * scale;
                    m[i] = b1 * m[i] + (1.0 - b1) * gi;
                    v[i] = b2 * v[i] + (1.0 - b2) * gi * gi;
                    let denom = v[i].sqrt() / sqrt_bc2 + eps;
                    p[i] -= step * m[i] / denom;
                }
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_step_moves_by_lr_times_sign() {
        // After one step m̂ = g and v̂ = g², so Δ = −lr·g/(|g| + eps) ≈ −lr·sign(g).
        let mut adam = Adam::new(2, 0.1, 1e-8);
        let mut p = [1.0, -1.0];
        adam.step(&mut p, &[0.5, -2.0]);
        assert!((p[0] - 0.9).abs() < 1e-6 && (p[1] + 0.9).abs() < 1e-6, "{p:?}");
        // Second step with the same gradient: hand-computed m, v.
        adam.step(&mut p, &[0.5, -2.0]);
        let m = 0.9 * 0.05 + 0.1 * 0.5; // 0.095
        let v: f64 = 0.999 * 0.00025 + 0.001 * 0.25; // 0.00049975
        let want = 0.9 - 0.1 / (1.0 - 0.81) * m / (v.sqrt() / (1.0 - 0.998001f64).sqrt() + 1e-8);
        assert!((p[0] as f64 - want).abs() < 1e-5, "{} vs {want}", p[0]);
    }
}
