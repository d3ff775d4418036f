//! Divergence: a loss, gradient or weight that is no longer a finite number. Training on NaN
//! would go on writing NaN checkpoints; the runner checks every update with [`diverged`] and
//! stops before the next checkpoint, so `latest` keeps the newest finite weights.

use crate::policy::{ActorCritic, Adam};
use crate::ppo::LossStats;

/// The first non-finite value of `values`: (index, value).
pub fn first_non_finite(values: &[f32]) -> Option<(usize, f32)> {
    values.iter().position(|v| !v.is_finite()).map(|i| (i, values[i]))
}

/// What is non-finite after an update, if anything: a loss statistic (the explained variance
/// is left out, as it is NaN by definition when the returns do not vary), the parameters or
/// Adam's moments.
pub fn diverged(loss: &LossStats, ac: &ActorCritic, adam: &Adam) -> Option<String> {
    let stats = [
        ("policy_loss", loss.policy_loss),
        ("value_loss", loss.value_loss),
        ("entropy", loss.entropy),
        ("approx_kl", loss.approx_kl),
        ("grad_norm", loss.grad_norm),
    ];
    if let Some((name, v)) = stats.iter().find(|(_, v)| !v.is_finite()) {
        return Some(format!("{name} = {v}"));
    }
    [("parameter", &ac.params), ("Adam first moment", &adam.m), ("Adam second moment", &adam.v)]
        .into_iter()
        .find_map(|(what, values)| first_non_finite(values).map(|(i, v)| format!("{what} {i} = {v}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_first_non_finite_quantity() {
        let ac = ActorCritic::new(4, 2, &[8], 0.0, 1);
        let adam = Adam::new(ac.params.len(), 3e-4, 1e-5);
        let fine = LossStats { explained_variance: f64::NAN, ..Default::default() };
        assert_eq!(diverged(&fine, &ac, &adam), None);
        let nan_loss = LossStats { value_loss: f64::NAN, ..Default::default() };
        assert_eq!(diverged(&nan_loss, &ac, &adam).unwrap(), "value_loss = NaN");
        let mut bad = ac.clone();
        bad.params[3] = f32::INFINITY;
        assert_eq!(diverged(&fine, &bad, &adam).unwrap(), "parameter 3 = inf");
    }
}
