//! The diagonal Gaussian action distribution with a state-independent log standard deviation.

/// ln(2π)/2 (also the policy kernel's, through the WGSL prelude).
pub const HALF_LN_2PI: f32 = 0.918_938_5;

/// N(mean, exp(log_std)²) for every row of a batch: the per-dimension factors all rows share,
/// `exp(−log_std)` and `exp(−2·log_std)`, computed once instead of once per row.
pub struct Gaussian<'a> {
    log_std: &'a [f32],
    inv_std: Vec<f32>,
    inv_var: Vec<f32>,
}

impl<'a> Gaussian<'a> {
    /// The distribution with these log standard deviations.
    pub fn new(log_std: &'a [f32]) -> Self {
        Gaussian {
            log_std,
            inv_std: log_std.iter().map(|ls| (-ls).exp()).collect(),
            inv_var: log_std.iter().map(|ls| (-2.0 * ls).exp()).collect(),
        }
    }

    /// Log-density of `a` around `mean`, summed over dimensions.
    #[inline]
    pub fn log_prob(&self, a: &[f32], mean: &[f32]) -> f32 {
        a.iter()
            .zip(mean)
            .zip(self.log_std.iter().zip(&self.inv_std))
            .map(|((a, m), (ls, inv_std))| {
                let z = (a - m) * inv_std;
                -0.5 * z * z - ls - HALF_LN_2PI
            })
            .sum()
    }

    /// Adds `g · ∂log_prob/∂mean` into `d_mean` and `g · ∂log_prob/∂log_std` into `d_log_std`.
    #[inline]
    pub fn log_prob_backward(&self, a: &[f32], mean: &[f32], g: f32, d_mean: &mut [f32], d_log_std: &mut [f32]) {
        for i in 0..a.len() {
            let diff = a[i] - mean[i];
            d_mean[i] += g * diff * self.inv_var[i];
            d_log_std[i] += g * (diff * diff * self.inv_var[i] - 1.0);
        }
    }
}

/// Entropy of N(·, exp(log_std)²), summed over dimensions.
#[inline]
pub fn entropy(log_std: &[f32]) -> f32 {
    log_std.iter().map(|ls| ls + 0.5 + HALF_LN_2PI).sum()
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_density_and_entropy() {
        // N(0, 1) at 0: −ln(2π)/2; N(1, e²) at 1: −1 − ln(2π)/2.
        assert!((Gaussian::new(&[0.0]).log_prob(&[0.0], &[0.0]) + 0.9189385).abs() < 1e-6);
        let wide = Gaussian::new(&[1.0, 0.0]);
        assert!((wide.log_prob(&[1.0, 0.0], &[1.0, 0.0]) - (-1.0 - 2.0 * 0.9189385)).abs() < 1e-5);
        // N(0, e²) at e: z = 1, so −1/2 − 1 − ln(2π)/2.
        let e = std::f32::consts::E;
        assert!((Gaussian::new(&[1.0]).log_prob(&[e], &[0.0]) - (-1.5 - 0.9189385)).abs() < 1e-5);
        assert!((entropy(&[0.0]) - 1.4189385).abs() < 1e-6);
    }

    #[test]
    fn backward_matches_finite_differences() {
        let (a, m, s) = ([0.3f32, -1.2], [0.1f32, 0.4], [-0.5f32, 0.2]);
        let (mut dm, mut ds) = ([0.0; 2], [0.0; 2]);
        Gaussian::new(&s).log_prob_backward(&a, &m, 1.0, &mut dm, &mut ds);
        let log_prob = |a: &[f32], m: &[f32], s: &[f32]| Gaussian::new(s).log_prob(a, m);
        let h = 1e-3;
        for i in 0..2 {
            let (mut mp, mut mm) = (m, m);
            mp[i] += h;
            mm[i] -= h;
            let fd = (log_prob(&a, &mp, &s) - log_prob(&a, &mm, &s)) / (2.0 * h);
            assert!((fd - dm[i]).abs() < 1e-2, "mean {i}: {fd} vs {}", dm[i]);
            let (mut sp, mut sm) = (s, s);
            sp[i] += h;
            sm[i] -= h;
            let fd = (log_prob(&a, &m, &sp) - log_prob(&a, &m, &sm)) / (2.0 * h);
            assert!((fd - ds[i]).abs() < 1e-2, "log_std {i}: {fd} vs {}", ds[i]);
        }
    }
}
