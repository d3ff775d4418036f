//! Agent 7's self-collision velocity damper (Faverjon & Tournassoud 1987; Kanehiro et al. 2008):
//! every tested link pair nearer than the influence distance `d_i` may close no faster than
//! `ḋ ≥ −ξ·(d − d_s)/(d_i − d_s)`, so it slows to a stop at the safety distance `d_s` and is
//! pushed apart below it. With `ḋ = g·q̇` (`g` the pair's distance gradient,
//! [`crate::collision::distance`]), the base controller's velocity is corrected by the
//! least-norm change that meets each violated bound, cycling over the nearest pairs
//! ([`SWEEPS`] times; a single pair is met exactly). It runs in the CPU environment step and in
//! the WGSL one (`shaders/env_step.wgsl` `damp`, the same steps in the same order).

use serde::{Deserialize, Serialize};

use crate::collision::distance::{frames_at, pair_distances_at, PairDistance};
use crate::collision::SphereModel;
use crate::kinematics::JointFrames;
use crate::math::{Iso, Real, Vec3, MAX_DOF};
use crate::robot::Chain;

/// Passes over the constrained pairs.
pub const SWEEPS: usize = 3;

/// Pairs constrained at once at most: the first, in pair order, within the influence distance.
pub const MAX_CONSTRAINED: usize = 16;

/// A gradient shorter than this (m/rad, squared) leaves its pair unconstrained: no joint moves
/// the pair's distance.
pub const MIN_GRADIENT2: Real = 1e-8;

/// The damper's parameters (`[env] damper`; `reachrl eval --agent damper`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DamperParams {
    /// Influence distance `d_i` (m): pairs nearer are constrained; 0: off.
    pub influence: Real,
    /// Safety distance `d_s` (m): where the damper stops an approach.
    pub safety: Real,
    /// `ξ` (m/s): the approach speed allowed at the influence distance.
    pub gain: Real,
}

impl DamperParams {
    /// No damper.
    pub const OFF: DamperParams = DamperParams { influence: 0.0, safety: 0.0, gain: 0.0 };

    /// Agent 7's defaults (`docs/agent7.md`).
    pub const AGENT7: DamperParams = DamperParams { influence: 0.03, safety: 0.01, gain: 1.0 };

    /// Whether the damper acts.
    pub fn on(&self) -> bool {
        self.influence > 0.0
    }

    /// The first invalid parameter as (its key, its value, what would be valid), `key` naming
    /// each field (`influence`, `safety`, `gain`) as the caller spells it; `None` when valid.
    pub fn invalid(&self, key: impl Fn(&str) -> String) -> Option<(String, String, String)> {
        if !(self.safety.is_finite() && self.safety >= 0.0) {
            return Some((key("safety"), self.safety.to_string(), "a finite distance ≥ 0 (m)".into()));
        }
        if !(self.influence.is_finite() && self.influence > self.safety) {
            let valid = format!("a distance (m) above {} = {}", key("safety"), self.safety);
            return Some((key("influence"), self.influence.to_string(), valid));
        }
        if !(self.gain.is_finite() && self.gain > 0.0) {
            return Some((key("gain"), self.gain.to_string(), "a finite speed > 0 (m/s)".into()));
        }
        None
    }

    /// `ξ/(d_i − d_s)`, the bound's slope (1/s).
    pub fn slope(&self) -> Real {
        self.gain / (self.influence - self.safety).max(1e-6)
    }
}

impl Default for DamperParams {
    fn default() -> Self {
        DamperParams::OFF
    }
}

/// Corrects `qd` (first `chain.dof()` entries) at configuration `q` so that no pair within
/// the influence distance closes faster than the damper allows.
pub fn damp(chain: &Chain, model: &SphereModel, p: &DamperParams, q: &[Real], qd: &mut [Real]) {
    if p.on() {
        let (frames, joints) = frames_at(chain, q);
        damp_at(chain, model, p, &frames[..chain.links.len()], &joints, qd);
    }
}

/// [`damp`] with the link frames `frames` and joint frames `joints` of the configuration
/// already computed.
pub fn damp_at(
    chain: &Chain,
    model: &SphereModel,
    p: &DamperParams,
    frames: &[Iso],
    joints: &JointFrames,
    qd: &mut [Real],
) {
    if !p.on() {
        return;
    }
    let dof = chain.dof();
    let empty = PairDistance { pair: 0, links: [0; 2], distance: 0.0, witnesses: [Vec3::ZERO; 2], normal: Vec3::ZERO };
    let mut near = [empty; MAX_CONSTRAINED];
    let n = pair_distances_at(model, frames, p.influence, &mut near);
    let mut bounds = [([0.0; MAX_DOF], 0.0, 0.0); MAX_CONSTRAINED];
    for (d, b) in near[..n].iter().zip(&mut bounds) {
        let g = d.gradient(chain, joints);
        let g2 = g[..dof].iter().map(|x| x * x).sum::<Real>();
        *b = (g, -p.slope() * (d.distance - p.safety), g2);
    }
    for _ in 0..SWEEPS {
        for (g, least, g2) in &bounds[..n] {
            let rate: Real = g[..dof].iter().zip(&qd[..dof]).map(|(a, b)| a * b).sum();
            if rate < *least && *g2 > MIN_GRADIENT2 {
                let step = (least - rate) / g2;
                for (x, gi) in qd[..dof].iter_mut().zip(g) {
                    *x += step * gi;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::distance::pair_distances;
    use crate::collision::spheres::planar_pair;

    /// The planar arm folding its tool onto link 1: a velocity folding it further is cut to the
    /// allowed approach rate, one unfolding it is left alone, and below the safety distance
    /// the corrected velocity opens the fold.
    #[test]
    fn one_pair_is_held_to_its_bound() {
        let (r, model, _) = planar_pair();
        let c = &r.chain;
        let p = DamperParams { influence: 0.2, safety: 0.02, gain: 0.3 };
        let rate_at = |q: &[Real], qd: &[Real]| {
            let d = pair_distances(c, &model, q)[0];
            let (_, joints) = frames_at(c, q);
            let g = d.gradient(c, &joints);
            (d.distance, g[0] * qd[0] + g[1] * qd[1])
        };
        let q = [0.0, 2.6];
        let (d, _) = rate_at(&q, &[0.0, 0.0]);
        assert!(d > p.safety && d < p.influence, "{d}");
        // Folding further (joint 2 up) closes the pair.
        let mut qd = [0.0, 1.0];
        assert!(rate_at(&q, &qd).1 < -p.slope() * (d - p.safety));
        damp(c, &model, &p, &q, &mut qd);
        let (_, rate) = rate_at(&q, &qd);
        assert!((rate + p.slope() * (d - p.safety)).abs() < 1e-5, "{rate}");
        // Unfolding is left alone.
        let mut away = [0.0, -1.0];
        damp(c, &model, &p, &q, &mut away);
        assert_eq!(away, [0.0, -1.0]);
        // Outside the influence distance nothing changes.
        let mut free = [0.3, 1.0];
        damp(c, &model, &p, &[0.0, 1.0], &mut free);
        assert_eq!(free, [0.3, 1.0]);
        // Below the safety distance a zero velocity becomes one that opens the pair.
        let folded = [0.0, 2.95];
        assert!(rate_at(&folded, &[0.0; 2]).0 < p.safety);
        let mut still = [0.0, 0.0];
        damp(c, &model, &p, &folded, &mut still);
        assert!(rate_at(&folded, &still).1 > 0.0 && still[1] < 0.0, "{still:?}");
        // Off: untouched.
        let mut off = [0.0, 1.0];
        damp(c, &model, &DamperParams::OFF, &q, &mut off);
        assert_eq!(off, [0.0, 1.0]);
    }
}
