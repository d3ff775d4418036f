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
//! from the joint's origin to the sphere's centre. The rate is the same measured from the other
//! sphere (turning both spheres about the axis leaves their distance alone, so turning one by
//! q̇_k is turning the other by −q̇_k), and the lever is the shorter of the two chains: a link
//! turned about its own axis, such as a base under its first joint, has the short one.

use super::spheres::SphereModel;
use crate::math::{Iso, Lane, Real, Vec3, MAX_DOF};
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
        let joint_length = |i: usize| chain.origins[i].translation.length() + travel(i);
        // The farthest of group g's sphere centres, placed by `place` from their link frame into
        // some joint's frame, by the measure `far`.
        let farthest = |g: u32, place: Iso, far: &dyn Fn(Vec3) -> Real| {
            let (group, link) = (&model.groups[g as usize], link_of(g));
            let spheres = &model.spheres[group.first as usize..(group.first + group.count) as usize];
            let to_joint = place * link.offset;
            spheres.iter().map(|s| far(to_joint.transform_point3a(Vec3::from_array(s.center)))).fold(0.0, Real::max)
        };
        // How far group g's centres can be from joint k's axis, its link's joint frame
        // `chain_length` from joint k's origin; exact where no joint lies between (`direct`: the
        // fixed transform from the link's joint frame to joint k's).
        let reach = |g: u32, chain_length: Real, direct: Option<Iso>| match direct {
            Some(place) => farthest(g, place, &|c| c.x.hypot(c.y)),
            None => chain_length + farthest(g, Iso::IDENTITY, &|c| c.length()),
        };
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
                    let still = if moving == a { b } else { a };
                    // The chains from joint k to the two groups' joint frames: joints k + 1 to the
                    // moving link's, and from the still link's joint (or the base) to joint k.
                    let below_k = link_of(moving).after_joint.expect("a link below joint k follows a joint");
                    let moving_chain: Real = (k + 1..=below_k).map(joint_length).sum();
                    let moving_direct = (below_k == k).then_some(Iso::IDENTITY);
                    let above_k = link_of(still).after_joint.map_or(0, |j| j + 1);
                    let still_chain: Real = (above_k..=k).map(joint_length).sum();
                    let still_direct = (above_k == k).then(|| chain.origins[k].inverse());
                    *lever_k = reach(moving, moving_chain, moving_direct).min(reach(still, still_chain, still_direct));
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
    fn a_base_turned_about_its_own_axis_has_the_short_lever() {
        // The UR5's base and upper arm: the first joint turns the arm above the base, whose
        // spheres lie within 11 cm of that joint's axis; the arm's reach from it is over 0.5 m.
        let r = crate::robot::load_robot("ur5").unwrap();
        let model = crate::collision::CollisionModel::for_robot(&r, std::path::Path::new("/nonexistent")).unwrap();
        let name = |g: u32| r.chain.links[model.spheres.groups[g as usize].link as usize].name.as_str();
        let pair = model
            .spheres
            .pairs
            .iter()
            .position(|&[a, b]| [name(a), name(b)] == ["base_link_inertia", "upper_arm_link"]);
        let levers = PairLevers::new(&r.chain, &model.spheres);
        let lever = levers.of(pair.expect("the UR5 tests its base against its upper arm"), 0);
        assert!(lever > 0.05 && lever < 0.12, "{lever}");
    }

    /// Every tested pair of every shipped arm, at random configurations moved by small and
    /// large random joint steps: the pair's distance never changes by more than the bound.
    #[test]
    fn the_bound_holds_for_every_pair_of_the_shipped_arms() {
        use crate::kinematics::link_frames;
        use crate::rng::{pcg4d, unit_f32};
        for name in ["panda", "jaco7", "jaco6", "ur5"] {
            let r = crate::robot::load_robot(name).unwrap();
            let model = crate::collision::CollisionModel::for_robot(&r, std::path::Path::new("/nonexistent")).unwrap();
            let (spheres, chain) = (&model.spheres, &r.chain);
            let levers = PairLevers::new(chain, spheres);
            let dof = chain.dof();
            let mut frames = [vec![Iso::IDENTITY; chain.links.len()], vec![Iso::IDENTITY; chain.links.len()]];
            let mut tight: Real = 0.0;
            for trial in 0..300u32 {
                let u = |k: usize, s: u32| unit_f32(pcg4d(trial, k as u32, s, 7)[0]);
                let step = if trial % 2 == 0 { 0.05 } else { 0.8 };
                let from: Vec<Real> = (0..dof)
                    .map(|k| {
                        let j = &chain.joints[k];
                        let (lo, hi) = (j.lower.max(-3.0), j.upper.min(3.0));
                        lo + (hi - lo) * u(k, 0)
                    })
                    .collect();
                let to: Vec<Real> = (0..dof).map(|k| from[k] + step * (2.0 * u(k, 1) - 1.0)).collect();
                let dq: Vec<Real> = (0..dof).map(|k| (to[k] - from[k]).abs()).collect();
                link_frames(chain, &from, &mut frames[0]);
                link_frames(chain, &to, &mut frames[1]);
                for p in 0..spheres.pairs.len() {
                    let change =
                        (spheres.pair_distance_at(p, &frames[1]) - spheres.pair_distance_at(p, &frames[0])).abs();
                    let bound = levers.motion::<Real>(p, &dq);
                    assert!(change <= bound + 1e-5, "{name} pair {p}, trial {trial}: changed {change} > bound {bound}");
                    tight = tight.max(change / bound.max(1e-9));
                }
            }
            // A bound far above every change would skip fewer tests than it could.
            assert!(tight > 0.3, "{name}: the largest change is {tight} of its bound");
        }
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
