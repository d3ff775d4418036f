//! The reward of SPEC §2, term by term, so each term can be logged on its own.

use super::params::{EnvParams, Task};
use crate::math::Real;

/// The four reward terms of one step; their sum is the reward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms {
    /// `exp(−λ_pos‖dx‖²)`.
    pub position: Real,
    /// `−λ_vel‖qd‖/(1+‖dx‖)`.
    pub velocity: Real,
    /// `−λ_coll·c` (0 when collisions are ignored).
    pub collision: Real,
    /// `exp(−λ_ori·β²)` (0 for the reach task).
    pub orientation: Real,
}

impl RewardTerms {
    /// The step's reward.
    #[inline]
    pub fn total(&self) -> Real {
        self.position + self.velocity + self.collision + self.orientation
    }
}

/// Reward terms for distance `dist` = ‖dx‖, joint speed `qd_norm` = ‖qd‖, orientation angle
/// `beta` and whether the new configuration collides.
#[inline]
pub fn reward(p: &EnvParams, dist: Real, qd_norm: Real, beta: Real, collided: bool) -> RewardTerms {
    let w = &p.reward;
    RewardTerms {
        position: (-w.position * dist * dist).exp(),
        velocity: -w.velocity * qd_norm / (1.0 + dist),
        collision: if p.collisions && collided { -w.collision } else { 0.0 },
        orientation: if p.task == Task::Pose { (-w.orientation * beta * beta).exp() } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::params::Control;

    #[test]
    fn hand_computed_reward() {
        let mut p = EnvParams::new(Task::Pose, Control::Hybrid);
        p.collisions = true;
        // dist 0.1: exp(-100·0.01) = e^-1; velocity −0.1·2/1.1; collision −10; β 0.2: exp(−50·0.04) = e^-2
        let r = reward(&p, 0.1, 2.0, 0.2, true);
        let want = (-1.0f32).exp() - 0.2 / 1.1 - 10.0 + (-2.0f32).exp();
        assert!((r.total() - want).abs() < 1e-5, "{r:?}");
        let reach = EnvParams::new(Task::Reach, Control::Hybrid);
        let r = reward(&reach, 0.0, 0.0, 3.0, true);
        assert_eq!(r, RewardTerms { position: 1.0, velocity: 0.0, collision: 0.0, orientation: 0.0 });
    }
}
