//! Self-collision distances as a learned agent reads them and as its reward is shaped by them
//! (`[env] proximity`). The sphere model's tested link pairs each have a signed distance
//! ([`crate::collision::distance`]); within a range `R` the policy may observe the smallest few,
//! each as `min(d, R)/R` (1: at least `R` apart, ≤ 0: touching), and the joint-space gradient of
//! the smallest, and the reward may lose `λ_prox·(1 − clamp(d_min/R, 0, 1))`, which grows from 0
//! at `R` to `λ_prox` at contact, ahead of the binary `λ_coll` that arrives only at contact.
//!
//! Exact distances are needed only below `R`: the environment step measures every pair whose
//! carried clearance ([`crate::collision::clearance`]) does not already place it beyond `R`, so
//! what the policy reads is what a fresh test of every pair gives. The deployed controller
//! ([`crate::eval::controller`]) computes the same from the configuration alone. The WGSL
//! environment step (`shaders/env_step.wgsl` `sphere_pass`) measures every pair below `R`.

use serde::{Deserialize, Serialize};

use crate::collision::distance::{closest_pair_distance, frames_at};
use crate::collision::SphereModel;
use crate::kinematics::JointFrames;
use crate::math::{Iso, Lane, Real, MAX_DOF};
use crate::robot::Chain;

/// Smallest distances a policy may observe at most.
pub const MAX_NEAREST: usize = 8;

/// `[env] proximity`: what a learned agent observes of its self-collision distances and how
/// its reward is shaped by them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ProximityParams {
    /// Observe this many of the smallest tested-pair distances (0: none; at most
    /// [`MAX_NEAREST`]).
    pub observe: u32,
    /// Also observe the smallest distance's joint-space gradient (m/rad; zero beyond `range`).
    pub gradient: bool,
    /// λ_prox: the reward's penalty at contact, falling to 0 at `range` (0: none).
    pub penalty: Real,
    /// `R` (m): distances at or beyond it read as `R`.
    pub range: Real,
}

impl Default for ProximityParams {
    fn default() -> Self {
        ProximityParams::OFF
    }
}

impl ProximityParams {
    /// Nothing observed, no penalty.
    pub const OFF: ProximityParams = ProximityParams { observe: 0, gradient: false, penalty: 0.0, range: 0.1 };

    /// Whether the step measures distances at all.
    pub fn on(&self) -> bool {
        self.observe > 0 || self.gradient || self.penalty > 0.0
    }

    /// The first invalid parameter as (its key, its value, what would be valid), `key` naming
    /// each field as the caller spells it; `None` when valid.
    pub fn invalid(&self, key: impl Fn(&str) -> String) -> Option<(String, String, String)> {
        if self.observe as usize > MAX_NEAREST {
            return Some((key("observe"), self.observe.to_string(), format!("0 to {MAX_NEAREST} distances")));
        }
        if !(self.range.is_finite() && self.range > 0.0) {
            return Some((key("range"), self.range.to_string(), "a finite distance above 0 (m)".into()));
        }
        if !(self.penalty.is_finite() && self.penalty >= 0.0) {
            return Some((key("penalty"), self.penalty.to_string(), "a finite number ≥ 0".into()));
        }
        None
    }
}

/// What one step measured of its self-collision distances, per lane of `L`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proximity<L> {
    /// The smallest tested-pair distances, ascending, each `min(d, R)/R`; entries past the
    /// model's pairs are 1.
    pub nearest: [L; MAX_NEAREST],
    /// `∂d/∂q` of the smallest distance while it is below `R`, else 0.
    pub gradient: [L; MAX_DOF],
}

impl<L: Lane> Proximity<L> {
    /// Every pair at least `R` apart.
    pub fn far() -> Self {
        Proximity { nearest: [L::splat(1.0); MAX_NEAREST], gradient: [L::splat(0.0); MAX_DOF] }
    }

    /// The reward term `−λ_prox·(1 − clamp(d_min/R, 0, 1))`.
    #[inline(always)]
    pub fn penalty(&self, p: &ProximityParams) -> L {
        let near = L::splat(1.0) - self.nearest[0].max(L::splat(0.0)).min(L::splat(1.0));
        L::splat(-p.penalty) * near
    }
}

impl Proximity<Real> {
    /// From each tested pair's distance `distance(p)` (exact below `R`, any value at or above
    /// it): the smallest, ascending; and where the smallest is below `R` and `p.gradient`
    /// asks, its gradient, from the link frames `frames` and the joint frames `joints()` at the
    /// same configuration. Ties go to the first pair in the model's order.
    pub fn from_distances(
        chain: &Chain,
        model: &SphereModel,
        p: &ProximityParams,
        frames: &[Iso],
        joints: impl FnOnce() -> JointFrames,
        distance: impl Fn(usize) -> Real,
    ) -> Self {
        let mut out = Proximity::<Real>::far();
        let mut nearest_pair = None;
        for pair in 0..model.pairs.len() {
            let mut x = distance(pair).min(p.range) / p.range;
            if x < out.nearest[0] {
                nearest_pair = Some(pair);
            }
            for slot in out.nearest.iter_mut() {
                if x < *slot {
                    std::mem::swap(&mut x, slot);
                }
            }
        }
        if let Some(pair) = nearest_pair.filter(|_| p.gradient) {
            if let Some(d) = closest_pair_distance(model, pair, frames, p.range) {
                out.gradient = d.gradient(chain, &joints());
            }
        }
        out
    }

    /// Measured from scratch at joint values `q`, as a deployment computes it.
    pub fn at(chain: &Chain, model: &SphereModel, p: &ProximityParams, q: &[Real]) -> Self {
        let (frames, joints) = frames_at(chain, q);
        let frames = &frames[..chain.links.len()];
        Proximity::from_distances(chain, model, p, frames, || joints, |pair| model.pair_distance_at(pair, frames))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::spheres::planar_pair;

    #[test]
    fn the_planar_pair_reads_its_distance_gradient_and_penalty() {
        // planar2 folded by θ: the tool sphere (r 0.05, at the tool) and link 1's (r 0.05, at
        // x = 0.05) are |(0.35 + 0.3 cos θ, 0.3 sin θ)| − 0.1 apart.
        let (r, model, _) = planar_pair();
        let p = ProximityParams { observe: 2, gradient: true, penalty: 2.0, range: 0.2 };
        let theta: Real = 2.5;
        let (x, y) = (0.35 + 0.3 * theta.cos(), 0.3 * theta.sin());
        let d = (x * x + y * y).sqrt() - 0.1;
        assert!(d > 0.0 && d < 0.2, "{d}");
        let got = Proximity::at(&r.chain, &model, &p, &[0.0, theta]);
        assert!((got.nearest[0] - d / 0.2).abs() < 1e-5, "{:?}", got.nearest);
        assert_eq!(got.nearest[1], 1.0, "one pair: the rest read as far");
        // ∂d/∂θ = (x·∂x + y·∂y)/|·| with ∂x = −0.3 sin θ, ∂y = 0.3 cos θ; joint 0 turns both.
        let want = (x * (-0.3 * theta.sin()) + y * (0.3 * theta.cos())) / (x * x + y * y).sqrt();
        assert!(got.gradient[0].abs() < 1e-6 && (got.gradient[1] - want).abs() < 1e-4, "{:?}", got.gradient);
        assert!((got.penalty(&p) + 2.0 * (1.0 - d / 0.2)).abs() < 1e-5);
        // Stretched: beyond the range, nothing near and no penalty.
        let far = Proximity::at(&r.chain, &model, &p, &[0.0, 0.0]);
        assert_eq!(far, Proximity::far());
        assert_eq!(far.penalty(&p), 0.0);
    }

    #[test]
    fn invalid_parameters_name_their_key() {
        let key = |f: &str| format!("env.proximity.{f}");
        let bad = |p: ProximityParams| p.invalid(key).map(|(k, ..)| k);
        let on = ProximityParams { observe: 3, gradient: true, penalty: 1.0, range: 0.1 };
        assert_eq!(bad(on), None);
        assert_eq!(bad(ProximityParams { observe: 9, ..on }).as_deref(), Some("env.proximity.observe"));
        assert_eq!(bad(ProximityParams { range: 0.0, ..on }).as_deref(), Some("env.proximity.range"));
        assert_eq!(bad(ProximityParams { penalty: -1.0, ..on }).as_deref(), Some("env.proximity.penalty"));
        assert!(!ProximityParams::OFF.on() && on.on());
    }
}
