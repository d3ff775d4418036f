//! Agent 6's joint-limit handling on top of damped least squares, per lane:
//!
//! - **weighted least norm** (Chan & Dubey 1995): a joint that the plain DLS velocity drives
//!   toward its nearer limit gets the weight `w = 1 + weighting · |∂H/∂s|`, with the
//!   normalised position `s = (q − mid) / half-range` ∈ [−1, 1] and the limit cost
//!   `H = −log(1 − s²)`, so `|∂H/∂s| = 2|s| / (1 − s²)`: unweighted at mid-range, unbounded
//!   at the limit; a joint moving away from its limit keeps weight 1;
//! - **gradient projection** (Liégeois 1977): the secondary velocity `z = −gain · s` pulls
//!   every limited joint toward mid-range inside the Jacobian's null space, which leaves the
//!   end-effector motion alone where the task leaves redundancy (reach on every arm, pose on
//!   the 7-DoF arms) and all but vanishes where it leaves none (pose on the 6-DoF arms);
//!
//! `qd = W⁻¹Jᵀ(J W⁻¹ Jᵀ + k²I)⁻¹ (v − J z) + z` ([`super::dls::dls_weighted`]). Continuous
//! joints have neither term.

use serde::{Deserialize, Serialize};

use crate::math::{Lane, Real, MAX_DOF};
use crate::robot::Chain;

/// The parameters of Agent 6's joint-limit handling (the terms above).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointLimitParams {
    /// Null-space pull toward mid-range (rad/s at a joint limit; 0: off).
    pub gain: Real,
    /// Weighted-least-norm strength: how much a joint moving toward its limit is held back
    /// (0: off).
    pub weighting: Real,
    /// Within this distance to the target (m) plain DLS takes over.
    pub handover: Real,
}

impl Default for JointLimitParams {
    fn default() -> Self {
        JointLimitParams { gain: 0.25, weighting: 0.5, handover: 0.05 }
    }
}

/// Per joint: the inverse weight and the null-space velocity.
pub struct LimitTerms<L: Lane> {
    /// `1 / w` (1 for free joints).
    pub inv_weight: [L; MAX_DOF],
    /// `z` (rad/s or m/s).
    pub z: [L; MAX_DOF],
}

/// The terms at `q`, given the plain DLS velocity `plain` (which says which way each joint is
/// driven).
#[inline(always)]
pub fn limit_terms<L: Lane>(chain: &Chain, p: &JointLimitParams, q: &[L], plain: &[L]) -> LimitTerms<L> {
    let one = L::splat(1.0);
    let mut t = LimitTerms { inv_weight: [one; MAX_DOF], z: [L::splat(0.0); MAX_DOF] };
    for (i, j) in chain.joints.iter().enumerate() {
        if !j.is_limited() {
            continue;
        }
        let (mid, half) = (0.5 * (j.lower + j.upper), 0.5 * (j.upper - j.lower));
        let s = ((q[i] - L::splat(mid)) / L::splat(half)).clamp(L::splat(-1.0), one);
        // Toward the nearer limit: the velocity has the sign of s (their product is positive).
        let toward = L::splat(0.0).lt(plain[i] * s);
        let slope = L::splat(2.0) * s.abs() / (s.neg_mul_add(s, one).max(L::splat(1e-3)));
        let w = slope.mul_add(L::splat(p.weighting), one);
        t.inv_weight[i] = L::select(toward, one / w, one);
        t.z[i] = -(L::splat(p.gain) * s);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load_robot;

    #[test]
    fn weights_hold_back_joints_driven_toward_their_limits_and_z_points_to_mid_range() {
        let r = load_robot("panda").unwrap();
        let c = &r.chain;
        let p = JointLimitParams { gain: 0.5, weighting: 2.0, handover: 0.05 };
        let j = &c.joints[0];
        let (mid, half) = (0.5 * (j.lower + j.upper), 0.5 * (j.upper - j.lower));
        let mut q = vec![0.0f32; c.dof()];
        for k in 0..c.dof() {
            q[k] = 0.5 * (c.joints[k].lower + c.joints[k].upper);
        }
        // Joint 0 at s = 0.5: slope 2·0.5 / 0.75 = 4/3, w = 1 + 2·4/3.
        q[0] = mid + 0.5 * half;
        let toward = limit_terms(c, &p, &q, &[1.0; MAX_DOF][..c.dof()]);
        assert!((toward.inv_weight[0] - 1.0 / (1.0 + 8.0 / 3.0)).abs() < 1e-5);
        assert!((toward.z[0] + 0.25).abs() < 1e-6, "z = −gain · s");
        let away = limit_terms(c, &p, &q, &[-1.0; MAX_DOF][..c.dof()]);
        assert_eq!(away.inv_weight[0], 1.0, "moving away from the limit is not held back");
        // At mid-range nothing happens.
        assert_eq!((toward.inv_weight[1], toward.z[1]), (1.0, 0.0));
    }
}
