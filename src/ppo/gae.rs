//! Generalised advantage estimation (Schulman et al. 2016).
//!
//! Termination and truncation are different things here: both end the episode (`done` = 1, no
//! bootstrap across the boundary), but a truncated step's reward already carries `γ·V(s_final)`,
//! the value of the state the time limit cut off — Stable-Baselines3's treatment of time limits.

use super::buffer::RolloutBuffer;

impl RolloutBuffer {
    /// Fills the advantages and returns from the recorded rewards, values and dones, with
    /// discount `gamma` and GAE's `lambda`; `last_values` `(N,)` are the values of the
    /// observations after the last step.
    pub fn compute_returns(&mut self, last_values: &[f32], gamma: f32, lambda: f32) {
        let (n_envs, t_len) = (self.n_envs, self.n_steps);
        assert_eq!(last_values.len(), n_envs, "one last value per environment");
        for e in 0..n_envs {
            let mut next_adv = 0.0f32;
            let mut next_value = last_values[e];
            for t in (0..t_len).rev() {
                let i = t * n_envs + e;
                let keep = 1.0 - self.dones[i];
                let delta = self.rewards[i] + gamma * next_value * keep - self.values[i];
                next_adv = delta + gamma * lambda * keep * next_adv;
                self.advantages[i] = next_adv;
                self.returns[i] = next_adv + self.values[i];
                next_value = self.values[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One env, 4 steps: step 1 is truncated (its reward already holds γ·V_final = 0.5·2 = 1),
    /// step 3 terminates. γ = 0.5, λ = 0.5.
    #[test]
    fn hand_computed_gae_with_truncation_and_termination() {
        let values = [0.5, 1.0, 2.0, 1.0];
        let mut buf = RolloutBuffer::new(4, 1, 1, 1);
        buf.rewards = vec![1.0, 1.0 + 1.0, 0.0, 3.0];
        buf.values = values.to_vec();
        buf.dones = vec![0.0, 1.0, 0.0, 1.0];
        buf.compute_returns(&[10.0], 0.5, 0.5);
        let (adv, ret) = (&buf.advantages, &buf.returns);
        // t=3 (done): δ = 3 − 1 = 2; A = 2.
        // t=2: δ = 0 + 0.5·1 − 2 = −1.5; A = −1.5 + 0.25·2 = −1.
        // t=1 (done, truncated): δ = 2 − 1 = 1; A = 1.
        // t=0: δ = 1 + 0.5·1 − 0.5 = 1; A = 1 + 0.25·1 = 1.25.
        let want = [1.25, 1.0, -1.0, 2.0];
        for i in 0..4 {
            assert!((adv[i] - want[i]).abs() < 1e-6, "A[{i}] = {} want {}", adv[i], want[i]);
            assert!((ret[i] - (want[i] + values[i])).abs() < 1e-6);
        }
        // Without any done, the last value bootstraps the tail: t=3: δ = 3 + 0.5·10 − 1 = 7.
        buf.dones = vec![0.0; 4];
        buf.compute_returns(&[10.0], 0.5, 0.5);
        assert!((buf.advantages[3] - 7.0).abs() < 1e-6);
    }
}
