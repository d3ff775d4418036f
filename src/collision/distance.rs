//! Self-collision distances: for each tested link pair of a sphere model, the signed distance of
//! its closest sphere pair, the two witness points and the distance's gradient in joint space
//! from the link Jacobians — what a distance-aware controller (Agent 7's damper,
//! [`crate::env::damper`]) and `reachrl collision check` read. The WGSL twin is
//! `shaders/spheres.wgsl` `pair_closest` (`src/backend/gpu/collision.rs` `pair_distances`).

use rayon::prelude::*;

use super::spheres::{ClosestSpheres, SphereModel, MAX_LINKS};
use crate::kinematics::{forward, link_frames, JointFrames};
use crate::math::{Iso, Real, Vec3, MAX_DOF};
use crate::robot::{Chain, JointKind};

/// Floats per pair in a flat distance record: distance, witness on the first link, witness on
/// the second (the layout of [`PairDistance::to_floats`] and of the WGSL kernel's output).
pub const PAIR_DISTANCE_FLOATS: usize = 7;

/// One tested link pair's distance at a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistance {
    /// Index of the pair in `model.pairs`.
    pub pair: u32,
    /// The two links (indices into `chain.links`).
    pub links: [u32; 2],
    /// Signed distance (m) of the closest sphere pair's surfaces (negative: overlap).
    pub distance: Real,
    /// The closest points of the two surfaces, on the first and the second link.
    pub witnesses: [Vec3; 2],
    /// Unit vector from the first link's sphere centre toward the second's.
    pub normal: Vec3,
}

impl PairDistance {
    fn new(pair: usize, c: &ClosestSpheres) -> Self {
        PairDistance {
            pair: pair as u32,
            links: c.links,
            distance: c.distance,
            witnesses: c.witnesses(),
            normal: c.normal(),
        }
    }

    /// Distance, first witness, second witness.
    pub fn to_floats(&self) -> [Real; PAIR_DISTANCE_FLOATS] {
        let [a, b] = self.witnesses;
        [self.distance, a.x, a.y, a.z, b.x, b.y, b.z]
    }

    /// `∂distance/∂q` (first `chain.dof()` entries) with `joints` the joint frames at the same
    /// configuration: `n · (J_b(w_b) − J_a(w_a))`, each link's point Jacobian holding the
    /// columns of the joints that move that link. Joints moving both links cancel, as they move
    /// the pair rigidly.
    pub fn gradient(&self, chain: &Chain, joints: &JointFrames) -> [Real; MAX_DOF] {
        let mut g = [0.0; MAX_DOF];
        let moved_by = |link: u32, j: usize| chain.links[link as usize].after_joint.is_some_and(|k| j <= k);
        for (j, (joint, out)) in chain.joints.iter().zip(&mut g).enumerate() {
            let (axis, origin) = (joints.axis[j], joints.pos[j]);
            let velocity = |p: Vec3| if joint.kind == JointKind::Prismatic { axis } else { axis.cross(p - origin) };
            let [a, b] = self.links;
            if moved_by(b, j) {
                *out += self.normal.dot(velocity(self.witnesses[1]));
            }
            if moved_by(a, j) {
                *out -= self.normal.dot(velocity(self.witnesses[0]));
            }
        }
        g
    }
}

/// Tested pair `p`'s distance at the link frames `frames` if its closest sphere pair is nearer
/// than `below`.
pub fn closest_pair_distance(model: &SphereModel, p: usize, frames: &[Iso], below: Real) -> Option<PairDistance> {
    model.closest_spheres_at(p, frames, below).map(|c| PairDistance::new(p, &c))
}

/// The distances of every tested pair at the link frames `frames` whose closest sphere pair is
/// nearer than `below` (+∞: every pair), in pair order, into `out`; returns how many were written
/// (at most `out.len()`: the first ones in pair order).
pub fn pair_distances_at(model: &SphereModel, frames: &[Iso], below: Real, out: &mut [PairDistance]) -> usize {
    let mut n = 0;
    for p in 0..model.pairs.len() {
        if n == out.len() {
            break;
        }
        if let Some(d) = closest_pair_distance(model, p, frames, below) {
            out[n] = d;
            n += 1;
        }
    }
    n
}

/// The link frames and joint frames at `q`.
pub fn frames_at(chain: &Chain, q: &[Real]) -> ([Iso; MAX_LINKS], JointFrames) {
    let mut frames = [Iso::IDENTITY; MAX_LINKS];
    link_frames(chain, q, &mut frames[..chain.links.len()]);
    let mut joints = JointFrames::default();
    forward(chain, q, &mut joints);
    (frames, joints)
}

/// Every tested pair's distance at joint values `q`, in pair order.
pub fn pair_distances(chain: &Chain, model: &SphereModel, q: &[Real]) -> Vec<PairDistance> {
    let (frames, _) = frames_at(chain, q);
    let empty = PairDistance { pair: 0, links: [0; 2], distance: 0.0, witnesses: [Vec3::ZERO; 2], normal: Vec3::ZERO };
    let mut out = vec![empty; model.pairs.len()];
    let n = pair_distances_at(model, &frames[..chain.links.len()], Real::INFINITY, &mut out);
    out.truncate(n);
    out
}

/// [`PairDistance::to_floats`] of every tested pair for each configuration of `qs` (`n × dof`,
/// row-major): `n × pairs × PAIR_DISTANCE_FLOATS` floats, configuration after configuration, in
/// pair order; computed on the threads of the current rayon pool.
pub fn batch_pair_distances(chain: &Chain, model: &SphereModel, qs: &[Real]) -> Vec<Real> {
    let per = model.pairs.len() * PAIR_DISTANCE_FLOATS;
    let mut out = vec![0.0; qs.len() / chain.dof() * per];
    if per == 0 {
        return out;
    }
    out.par_chunks_mut(per).zip(qs.par_chunks(chain.dof())).for_each(|(dst, q)| {
        for (d, row) in pair_distances(chain, model, q).iter().zip(dst.chunks_mut(PAIR_DISTANCE_FLOATS)) {
            row.copy_from_slice(&d.to_floats());
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::spheres::planar_pair;
    use crate::robot::load_robot;

    /// The planar arm folded: one sphere on the tool, one on link 1; distances, witnesses and
    /// the gradient by hand.
    #[test]
    fn planar_pair_distance_by_hand() {
        let (r, model, [l1, tool]) = planar_pair();
        let c = &r.chain;
        let q = [0.0, 2.6];
        let d = pair_distances(c, &model, &q);
        assert_eq!(d.len(), 1);
        let d = d[0];
        assert_eq!(d.links, [l1, tool]);
        // link1's sphere sits at its frame's x = 0.05; link1's frame is the first joint's.
        let frames = link_poses_map(c, &q);
        let ca = frames[l1 as usize].transform_point3a(Vec3::new(0.05, 0.0, 0.0));
        let cb = frames[tool as usize].translation;
        let n = (cb - ca).normalize();
        assert!((d.distance - (cb.distance(ca) - 0.1)).abs() < 1e-6);
        assert!(d.witnesses[0].distance(ca + n * 0.05) < 1e-6);
        assert!(d.witnesses[1].distance(cb - n * 0.05) < 1e-6);
        // Joint 1 turns both links together: no change of distance. Joint 2 turns the tool
        // about its own axis (z) through the elbow p2: ∂d/∂q2 = n · (z × (c_b − p2)).
        let (_, joints) = frames_at(c, &q);
        let g = d.gradient(c, &joints);
        assert!(g[0].abs() < 1e-6, "{g:?}");
        let want = n.dot(joints.axis[1].cross(cb - joints.pos[1]));
        assert!((g[1] - want).abs() < 1e-6, "{} vs {want}", g[1]);
    }

    /// A shipped arm and its stored sphere model.
    fn shipped(arm: &str) -> (crate::robot::Robot, SphereModel) {
        let robot = load_robot(arm).unwrap();
        let model = crate::collision::CollisionModel::for_robot(&robot, std::path::Path::new("/nonexistent")).unwrap();
        (robot, model.spheres)
    }

    fn link_poses_map(c: &Chain, q: &[Real]) -> Vec<Iso> {
        let mut f = vec![Iso::IDENTITY; c.links.len()];
        link_frames(c, q, &mut f);
        f
    }

    /// The analytic gradient against central differences of the distance, on every pair of the
    /// Panda's shipped sphere model at random configurations (pairs whose closest sphere pair
    /// switches within the step are skipped: the distance is only piecewise smooth).
    #[test]
    fn gradient_matches_finite_differences_on_the_panda() {
        use crate::rng::{pcg4d, unit_f32};
        let (robot, model) = shipped("panda");
        let c = &robot.chain;
        let (h, mut checked) = (1e-3 as Real, 0);
        for trial in 0..30u32 {
            let q: Vec<Real> = (0..c.dof())
                .map(|i| {
                    let (lo, hi) = c.sample_range(i);
                    lo + (hi - lo) * unit_f32(pcg4d(trial, i as u32, 0xd1, 0)[0])
                })
                .collect();
            let (_, joints) = frames_at(c, &q);
            for d in pair_distances(c, &model, &q).iter().filter(|d| d.distance < 0.3) {
                let g = d.gradient(c, &joints);
                for j in 0..c.dof() {
                    let at = |delta: Real| {
                        let mut q2 = q.clone();
                        q2[j] += delta;
                        pair_distances(c, &model, &q2).into_iter().find(|e| e.pair == d.pair).unwrap()
                    };
                    let (plus, minus) = (at(h), at(-h));
                    // Same sphere pair on both sides: the centres' distance is smooth there.
                    let same = |e: &PairDistance| e.normal.dot(d.normal) > 0.999;
                    if !same(&plus) || !same(&minus) {
                        continue;
                    }
                    let fd = (plus.distance - minus.distance) / (2.0 * h);
                    assert!((fd - g[j]).abs() < 2e-3, "trial {trial} pair {} joint {j}: fd {fd} vs {}", d.pair, g[j]);
                    checked += 1;
                }
            }
        }
        assert!(checked > 200, "only {checked} partial derivatives compared");
    }

    #[test]
    fn the_batch_holds_each_configurations_pairs_in_order() {
        let (robot, model) = shipped("ur5");
        let c = &robot.chain;
        let qs: Vec<Real> = [[0.0, -1.0, 1.5, 0.0, 0.5, 0.0], [0.3, -2.5, 2.8, -1.0, 1.0, 0.2]].concat();
        let flat = batch_pair_distances(c, &model, &qs);
        let per = model.pairs.len() * PAIR_DISTANCE_FLOATS;
        assert_eq!(flat.len(), 2 * per);
        for (k, q) in qs.chunks(c.dof()).enumerate() {
            let want: Vec<Real> = pair_distances(c, &model, q).iter().flat_map(|d| d.to_floats()).collect();
            assert_eq!(&flat[k * per..(k + 1) * per], &want[..]);
            let min = want.chunks(PAIR_DISTANCE_FLOATS).map(|r| r[0]).fold(Real::INFINITY, Real::min);
            assert_eq!(min, crate::collision::spheres::min_distance(c, &model, q));
        }
    }
}
