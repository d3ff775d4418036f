//! Temporal coherence for the self-collision test. A configuration's *clearance* is the smallest
//! signed distance of one tested link pair's spheres, capped a little above what a step needs to
//! know ([`CLEARANCE_CAP`]). A joint motion Δq changes the pair's distance by at most
//! Σ_k |Δq_k| · lever_k ([`PairLevers`]), so the clearance of the previous step minus that bound
//! is a lower bound of the current one. While it stays above what the step needs (no overlap;
//! for the damper, no pair within its influence distance), the pair's test provably finds nothing
//! and is skipped: the answer is the one the test would give, only cheaper. Stepping environments
//! carry one clearance per tested pair, so the pairs that sit close (a wrist beside its forearm)
//! are tested again while the far ones wait.
//!
//! Why the bound holds: along the straight joint-space path from the previous configuration to
//! the current one, moving joint k at rate q̇_k moves everything below it rigidly. A tested pair
//! changes its centre distance through joint k only when one sphere lies below the joint and the
//! other does not, and then at a rate of at most |q̇_k| times the lower sphere's distance from the
//! joint's axis (revolute) or |q̇_k| (prismatic). That distance is at most the length of the chain
//! from the joint's origin to the sphere's centre: the lever.

use super::spheres::SphereModel;
use crate::math::{Lane, Real, MAX_DOF};
use crate::robot::{Chain, JointKind};

/// How far above what a step needs a pair's test measures its clearance (m): a larger cap lets
/// more steps skip the test, at the cost of a test that prunes less.
pub const CLEARANCE_CAP: Real = 0.02;

/// The clearance (m) below which the test runs again: far above the rounding of the sphere
/// positions (~1e-6 m), so a skipped step is one the test would have answered "free".
pub const CLEARANCE_MARGIN: Real = 1e-4;

/// Per tested pair and movable joint, how far the joint's motion of one radian (one metre for a
/// prismatic joint) can move one sphere of the pair relative to the other: zero for a joint both
/// links are above or both below.
#[derive(Clone, Debug, PartialEq)]
pub struct PairLevers {
    levers: Vec<[Real; MAX_DOF]>,
    dof: usize,
}

impl PairLevers {
    /// The levers of `chain`'s joints for each pair `model` tests (in `model.pairs` order).
    pub fn new(chain: &Chain, model: &SphereModel) -> Self {
        let dof = chain.dof();
        // Travel of a prismatic joint's frame: its largest position.
        let travel = |i: usize| {
            let j = &chain.joints[i];
            match j.kind {
                JointKind::Prismatic => j.lower.abs().max(j.upper.abs()),
                _ => 0.0,
            }
        };
        let link_of = |g: u32| &chain.links[model.groups[g as usize].link as usize];
        let levers = model
            .pairs
            .iter()
            .map(|&[a, b]| {
                let mut lever = [0.0; MAX_DOF];
                for (k, lever_k) in lever.iter_mut().enumerate().take(dof) {
                    let below = |g: u32| link_of(g).after_joint.is_some_and(|j| j >= k);
                    let moving = match (below(a), below(b)) {
                        (true, false) => a,
                        (false, true) => b,
                        _ => continue,
                    };
                    if chain.joints[k].kind == JointKind::Prismatic {
                        *lever_k = 1.0;
                        continue;
                    }
                    let (group, link) = (&model.groups[moving as usize], link_of(moving));
                    let j = link.after_joint.expect("a link below joint k follows a joint");
                    let chain_length: Real =
                        (k + 1..=j).map(|i| chain.origins[i].translation.length() + travel(i)).sum();
                    let spheres = &model.spheres[group.first as usize..(group.first + group.count) as usize];
                    for s in spheres {
                        let centre = link.offset.transform_point3(glam::Vec3::from_array(s.center)).length();
                        *lever_k = lever_k.max(chain_length + centre);
                    }
                }
                lever
            })
            .collect();
        PairLevers { levers, dof }
    }

    /// The lever of joint `k` for tested pair `p`.
    pub fn of(&self, p: usize, k: usize) -> Real {
        self.levers[p][k]
    }

    /// An upper bound of how much tested pair `p`'s distance changes under the joint motion whose
    /// absolute values are `dq_abs`: Σ_k |Δq_k| · lever_k.
    #[inline(always)]
    pub fn motion<L: Lane>(&self, p: usize, dq_abs: &[L]) -> L {
        let lever = &self.levers[p];
        let mut m = L::splat(0.0);
        for k in 0..self.dof {
            m = dq_abs[k].mul_add(L::splat(lever[k]), m);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::spheres::{min_distance, planar_pair};

    #[test]
    fn planar_levers_are_the_chain_lengths_to_the_moving_sphere() {
        // planar2: joint 0 at the base, joint 1 at x = 0.4, the tool sphere 0.3 m past joint 1;
        // the pair is (link 1, tool): only joint 1 moves one relative to the other.
        let (r, model, _) = planar_pair();
        let levers = PairLevers::new(&r.chain, &model);
        assert_eq!(levers.of(0, 0), 0.0, "joint 0 turns both spheres together");
        assert!((levers.of(0, 1) - 0.3).abs() < 1e-6, "{}", levers.of(0, 1));
    }

    #[test]
    fn the_bound_is_never_below_the_change_of_distance() {
        let (r, model, _) = planar_pair();
        let levers = PairLevers::new(&r.chain, &model);
        for i in 0..200 {
            let t = i as Real * 0.037;
            let from = [0.3 * t.sin(), 3.0 * (0.7 * t).cos()];
            let to = [from[0] + 0.2 * (1.3 * t).sin(), from[1] + 0.25 * (0.9 * t).cos()];
            let change = (min_distance(&r.chain, &model, &to) - min_distance(&r.chain, &model, &from)).abs();
            let bound = levers.motion::<Real>(0, &[(to[0] - from[0]).abs(), (to[1] - from[1]).abs()]);
            assert!(change <= bound + 1e-6, "step {i}: distance changed {change} > bound {bound}");
        }
    }
}
