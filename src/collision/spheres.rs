//! The sphere model and its test: each sphere is fixed to one link frame of the chain; the model
//! lists the sphere pairs to test (pairs of links that may collide, expanded to their spheres).
//! A configuration collides when any listed pair overlaps.

use crate::kinematics::link_poses;
use crate::math::{Real, Vec3};
use crate::robot::Chain;

/// A sphere fixed to a link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Index into `chain.links`.
    pub link: u32,
    /// Centre in the link frame (m).
    pub center: [Real; 3],
    /// Radius (m).
    pub radius: Real,
}

/// Spheres and the sphere pairs to test.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphereModel {
    /// All spheres.
    pub spheres: Vec<Sphere>,
    /// Pairs of sphere indices to test.
    pub pairs: Vec<[u32; 2]>,
}

impl SphereModel {
    /// A model testing every sphere pair whose links are not in `allowed` (link-index pairs
    /// that may touch, e.g. adjacent links) and differ.
    pub fn with_pairs(spheres: Vec<Sphere>, allowed: &[[u32; 2]]) -> Self {
        let ok =
            |a: u32, b: u32| a == b || allowed.iter().any(|p| (p[0] == a && p[1] == b) || (p[0] == b && p[1] == a));
        let mut pairs = Vec::new();
        for i in 0..spheres.len() {
            for j in i + 1..spheres.len() {
                if !ok(spheres[i].link, spheres[j].link) {
                    pairs.push([i as u32, j as u32]);
                }
            }
        }
        SphereModel { spheres, pairs }
    }
}

/// Smallest signed distance (m) between the surfaces of the tested sphere pairs at `q`
/// (negative: overlap), or +∞ for a model with no pairs. The configuration collides when it is
/// below zero.
pub fn min_distance(chain: &Chain, model: &SphereModel, q: &[Real]) -> Real {
    let poses = link_poses(chain, q);
    let centers: Vec<Vec3> =
        model.spheres.iter().map(|s| poses[s.link as usize].1.transform_point3a(Vec3::from_array(s.center))).collect();
    model
        .pairs
        .iter()
        .map(|&[a, b]| {
            let (sa, sb) = (&model.spheres[a as usize], &model.spheres[b as usize]);
            centers[a as usize].distance(centers[b as usize]) - sa.radius - sb.radius
        })
        .fold(Real::INFINITY, Real::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::load_robot;

    #[test]
    fn folded_planar_arm_collides_and_stretched_does_not() {
        // planar2: link1 (0.4 m) then link2 (0.3 m); a sphere at the tool end and one at the base.
        let r = load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap();
        let c = &r.chain;
        let idx = |name: &str| c.links.iter().position(|l| l.name == name).unwrap() as u32;
        let spheres = vec![
            Sphere { link: idx("link1"), center: [0.05, 0.0, 0.0], radius: 0.05 },
            Sphere { link: idx("tool"), center: [0.0, 0.0, 0.0], radius: 0.05 },
        ];
        let model = SphereModel::with_pairs(spheres, &[]);
        assert_eq!(model.pairs, vec![[0, 1]]);
        // Stretched: tool at x = 0.7, sphere 0 at x = 0.05: gap 0.65 − 0.1 = 0.55.
        assert!((min_distance(c, &model, &[0.0, 0.0]) - 0.55).abs() < 1e-5);
        // Folded back by 2.6 rad: tool at 0.4 + 0.3·cos(2.6) = 0.1433, y = 0.3·sin(2.6) = 0.1547.
        let (x, y) = (0.4 + 0.3 * 2.6f32.cos(), 0.3 * 2.6f32.sin());
        let want = ((x - 0.05).powi(2) + y * y).sqrt() - 0.1;
        assert!((min_distance(c, &model, &[0.0, 2.6]) - want).abs() < 1e-5);
        // Allowing the link pair removes the test.
        let allowed = SphereModel::with_pairs(model.spheres.clone(), &[[idx("tool"), idx("link1")]]);
        assert!(allowed.pairs.is_empty() && min_distance(c, &allowed, &[0.0, 2.6]).is_infinite());
    }
}
