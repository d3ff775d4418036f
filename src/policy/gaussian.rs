//! The diagonal Gaussian action distribution with a state-independent log standard deviation.

/// ln(2π)/2 (also the policy kernel's, through the WGSL prelude).
pub const HALF_LN_2PI: f32 = 0.918_938_5;

/// Log-density of `a` under N(mean, exp(log_std)²), summed over dimensions.
#[inline]
pub fn log_prob(a: &[f32], mean: &[f32], log_std: &[f32]) -> f32 {
    a.iter()
        .zip(mean)
        .zip(log_std)
        .map(|((a, m), ls)| {
            let z = (a - m) * (-ls).exp();
            -0.5 * z * z - ls - HALF_LN_2PI
        })
        .sum()
}

/// Entropy of N(·, exp(log_std)²), summed over dimensions.
#[inline]
pub fn entropy(log_std: &[f32]) -> f32 {
    log_std.iter().map(|ls| ls + 0.5 + HALF_LN_2PI).sum()
}

/// Adds `g · ∂log_prob/∂mean` into `d_mean` and `g · ∂log_prob/∂log_std` into `d_log_std`.
#[inline]
pub fn log_prob_backward(a: &[f32], mean: &[f32], log_std: &[f32], g: f32, d_mean: &mut [f32], d_log_std: &mut [f32]) {
    for i in 0..a.len() {
        let inv_var = (-2.0 * log_std[i]).exp();
        let diff = a[i] - mean[i];
        d_mean[i] += g * diff * inv_var;
        d_log_std[i] += g * (diff * diff * inv_var - 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_density_and_entropy() {
        // N(0, 1) at 0: −ln(2π)/2; N(1, e²) at 1: −1 − ln(2π)/2.
        assert!((log_prob(&[0.0], &[0.0], &[0.0]) + 0.9189385).abs() < 1e-6);
        assert!((log_prob(&[1.0, 0.0], &[1.0, 0.0], &[1.0, 0.0]) - (-1.0 - 2.0 * 0.9189385)).abs() < 1e-5);
        assert!((entropy(&[0.0]) - 1.4189385).abs() < 1e-6);
    }

    #[test]
    fn backward_matches_finite_differences() {
        let (a, m, s) = ([0.3f32, -1.2], [0.1f32, 0.4], [-0.5f32, 0.2]);
        let (mut dm, mut ds) = ([0.0; 2], [0.0; 2]);
        log_prob_backward(&a, &m, &s, 1.0, &mut dm, &mut ds);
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
