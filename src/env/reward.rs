//! The reward `exp(−λ_pos‖dx‖²) − λ_vel‖qd‖/(1+‖dx‖) − λ_coll·c + exp(−λ_ori·β²)`, with the
//! optional distance-shaped `−λ_prox·(1 − clamp(d_min/R, 0, 1))` ([`crate::env::proximity`]),
//! term by term, so each term can be logged on its own.

use super::params::{EnvParams, Task};
use super::proximity::Proximity;
use crate::math::{Lane, Real};

/// The reward terms of one step (per lane of `L`); their sum is the reward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RewardTerms<L = Real> {
    /// `exp(−λ_pos‖dx‖²)`.
    pub position: L,
    /// `−λ_vel‖qd‖/(1+‖dx‖)`.
    pub velocity: L,
    /// `−λ_coll·c` (0 when collisions are ignored).
    pub collision: L,
    /// `exp(−λ_ori·β²)` (0 for the reach task).
    pub orientation: L,
    /// `−λ_prox·(1 − clamp(d_min/R, 0, 1))` (0 without `[env] proximity`).
    pub proximity: L,
}

impl<L: Lane> RewardTerms<L> {
    /// The step's reward.
    #[inline(always)]
    pub fn total(&self) -> L {
        self.position + self.velocity + self.collision + self.orientation + self.proximity
    }
}

/// Reward terms for distance `dist` = ‖dx‖, joint speed `qd_norm` = ‖qd‖, orientation angle
/// `beta`, whether the new configuration collides and its self-collision distances `near`.
#[inline(always)]
pub fn reward<L: Lane>(
    p: &EnvParams,
    dist: L,
    qd_norm: L,
    beta: L,
    collided: L::Mask,
    near: &Proximity<L>,
) -> RewardTerms<L> {
    let w = &p.reward;
    let (c, zero) = (L::splat, L::splat(0.0));
    RewardTerms {
        position: (c(-w.position) * dist * dist).exp(),
        velocity: c(-w.velocity) * qd_norm / (c(1.0) + dist),
        collision: if p.collisions { L::select(collided, c(-w.collision), zero) } else { zero },
        orientation: if p.task == Task::Pose { (c(-w.orientation) * beta * beta).exp() } else { zero },
        proximity: if p.proximity.penalty > 0.0 { near.penalty(&p.proximity) } else { zero },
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
        let r = reward::<Real>(&p, 0.1, 2.0, 0.2, true, &Proximity::far());
        let want = (-1.0f32).exp() - 0.2 / 1.1 - 10.0 + (-2.0f32).exp();
        assert!((r.total() - want).abs() < 1e-5, "{r:?}");
        let reach = EnvParams::new(Task::Reach, Control::Hybrid);
        let r = reward::<Real>(&reach, 0.0, 0.0, 3.0, true, &Proximity::far());
        assert_eq!(r, RewardTerms { position: 1.0, velocity: 0.0, collision: 0.0, orientation: 0.0, proximity: 0.0 });
        // A pair 2.5 cm apart within a 10 cm range: −λ_prox·0.75.
        let shaped = EnvParams {
            proximity: crate::env::ProximityParams { penalty: 4.0, ..crate::env::ProximityParams::OFF },
            ..reach
        };
        let mut near = Proximity::far();
        near.nearest[0] = 0.25;
        assert_eq!(reward::<Real>(&shaped, 0.0, 0.0, 0.0, false, &near).proximity, -3.0);
        assert_eq!(reward::<Real>(&reach, 0.0, 0.0, 0.0, false, &near).proximity, 0.0, "no penalty unless asked");
    }
}
