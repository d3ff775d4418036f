//! The sphere model and its test: spheres fixed to link frames, grouped by link, each group
//! bounded by one sphere; the model lists the link pairs to test. A test first compares the
//! bounding spheres of a pair and expands it to its sphere pairs only when they are close, so a
//! stretched arm costs one comparison per pair. A configuration collides when any sphere pair of
//! a tested link pair overlaps.

use crate::kinematics::link_frames;
use crate::math::{Iso, Real, Vec3};
use crate::robot::Chain;

/// A sphere fixed to a link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre in the link frame (m).
    pub center: [Real; 3],
    /// Radius (m).
    pub radius: Real,
}

/// The spheres of one link and the sphere bounding them all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereGroup {
    /// Index into `chain.links`.
    pub link: u32,
    /// The group's spheres are `spheres[first..first + count]`.
    pub first: u32,
    /// Number of spheres.
    pub count: u32,
    /// The bounding sphere (link frame).
    pub bound: Sphere,
}

/// Spheres by link and the link pairs to test.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphereModel {
    /// All spheres, group after group.
    pub spheres: Vec<Sphere>,
    /// One group per link that has spheres, in `chain.links` order.
    pub groups: Vec<SphereGroup>,
    /// Pairs of group indices to test.
    pub pairs: Vec<[u32; 2]>,
}

/// The smallest sphere around `spheres` found by bounding their centres' box (not minimal, but
/// tight for the elongated links of an arm).
fn bounding_sphere(spheres: &[Sphere]) -> Sphere {
    let (lo, hi) = spheres.iter().fold((Vec3::splat(Real::MAX), Vec3::splat(Real::MIN)), |(lo, hi), s| {
        (lo.min(Vec3::from_array(s.center)), hi.max(Vec3::from_array(s.center)))
    });
    let c = (lo + hi) * 0.5;
    let radius = spheres.iter().map(|s| c.distance(Vec3::from_array(s.center)) + s.radius).fold(0.0, Real::max);
    Sphere { center: c.to_array(), radius }
}

impl SphereModel {
    /// A model from `(chain link, spheres)` per link and the chain-link pairs to test; links
    /// without spheres and pairs naming them are dropped.
    pub fn new(mut links: Vec<(u32, Vec<Sphere>)>, link_pairs: &[[u32; 2]]) -> Self {
        links.retain(|(_, s)| !s.is_empty());
        links.sort_by_key(|(l, _)| *l);
        let mut m = SphereModel::default();
        for (link, s) in links {
            m.groups.push(SphereGroup {
                link,
                first: m.spheres.len() as u32,
                count: s.len() as u32,
                bound: bounding_sphere(&s),
            });
            m.spheres.extend(s);
        }
        let group = |l: u32| m.groups.iter().position(|g| g.link == l).map(|g| g as u32);
        let mut pairs: Vec<[u32; 2]> = link_pairs
            .iter()
            .filter_map(|&[a, b]| Some([group(a)?, group(b)?]))
            .filter(|[a, b]| a != b)
            .map(|[a, b]| [a.min(b), a.max(b)])
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        m.pairs = pairs;
        m
    }

    /// Smallest signed surface distance (m) over the sphere pairs of the link pairs `pairs` whose
    /// bounding spheres are closer than `below`, with the link frames `frames`; returns `below`
    /// when none is. With `first_only`, returns as soon as one pair is below `below`.
    fn scan(&self, pairs: &[[u32; 2]], frames: &[Iso], below: Real, first_only: bool) -> Real {
        let world = |link: u32, s: &Sphere| frames[link as usize].transform_point3a(Vec3::from_array(s.center));
        let mut best = below;
        for &[a, b] in pairs {
            let (ga, gb) = (&self.groups[a as usize], &self.groups[b as usize]);
            let bound_gap =
                world(ga.link, &ga.bound).distance(world(gb.link, &gb.bound)) - ga.bound.radius - gb.bound.radius;
            if bound_gap >= best {
                continue;
            }
            for sa in &self.spheres[ga.first as usize..(ga.first + ga.count) as usize] {
                let ca = world(ga.link, sa);
                for sb in &self.spheres[gb.first as usize..(gb.first + gb.count) as usize] {
                    let d = ca.distance(world(gb.link, sb)) - sa.radius - sb.radius;
                    if d < best {
                        best = d;
                        if first_only {
                            return best;
                        }
                    }
                }
            }
        }
        best
    }

    /// Whether any tested pair overlaps with the link frames `frames` (indexed like
    /// `chain.links`).
    #[inline]
    pub fn collides_at(&self, frames: &[Iso]) -> bool {
        self.scan(&self.pairs, frames, 0.0, true) < 0.0
    }

    /// Smallest signed distance (m) between the surfaces of the tested sphere pairs at `frames`
    /// (negative: overlap), or +∞ for a model with no pairs.
    pub fn min_distance_at(&self, frames: &[Iso]) -> Real {
        self.scan(&self.pairs, frames, Real::INFINITY, false)
    }

    /// Smallest signed distance of tested link pair `p` (an index into `pairs`) at `frames`.
    pub fn pair_distance_at(&self, p: usize, frames: &[Iso]) -> Real {
        self.scan(&self.pairs[p..p + 1], frames, Real::INFINITY, false)
    }
}

/// [`SphereModel::min_distance_at`] at joint values `q`.
pub fn min_distance(chain: &Chain, model: &SphereModel, q: &[Real]) -> Real {
    let mut frames = vec![Iso::IDENTITY; chain.links.len()];
    link_frames(chain, q, &mut frames);
    model.min_distance_at(&frames)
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
        let (l1, tool) = (idx("link1"), idx("tool"));
        let ball = |x: f32| vec![Sphere { center: [x, 0.0, 0.0], radius: 0.05 }];
        let model = SphereModel::new(vec![(tool, ball(0.0)), (l1, ball(0.05))], &[[tool, l1]]);
        assert_eq!(model.pairs, vec![[0, 1]]);
        assert_eq!(model.groups[0].link, l1, "groups follow chain order");
        // Stretched: tool at x = 0.7, sphere 0 at x = 0.05: gap 0.65 − 0.1 = 0.55.
        assert!((min_distance(c, &model, &[0.0, 0.0]) - 0.55).abs() < 1e-5);
        // Folded back by 2.6 rad: tool at 0.4 + 0.3·cos(2.6) = 0.1433, y = 0.3·sin(2.6) = 0.1547.
        let (x, y) = (0.4 + 0.3 * 2.6f32.cos(), 0.3 * 2.6f32.sin());
        let want = ((x - 0.05).powi(2) + y * y).sqrt() - 0.1;
        assert!((min_distance(c, &model, &[0.0, 2.6]) - want).abs() < 1e-5);
        // Folded fully (3.1 rad): the tool sphere sits on the base sphere.
        let mut frames = vec![Iso::IDENTITY; c.links.len()];
        link_frames(c, &[0.0, 3.1], &mut frames);
        assert!(model.collides_at(&frames));
        link_frames(c, &[0.0, 2.6], &mut frames);
        assert!(!model.collides_at(&frames));
        // Without the pair there is nothing to test.
        let none = SphereModel::new(vec![(tool, ball(0.0)), (l1, ball(0.05))], &[]);
        assert!(none.pairs.is_empty() && min_distance(c, &none, &[0.0, 3.1]).is_infinite());
    }

    #[test]
    fn bounding_sphere_encloses_every_sphere() {
        let s = [
            Sphere { center: [0.0, 0.0, 0.0], radius: 0.1 },
            Sphere { center: [0.3, 0.0, 0.0], radius: 0.05 },
            Sphere { center: [0.1, 0.2, -0.1], radius: 0.02 },
        ];
        let b = bounding_sphere(&s);
        for x in &s {
            let d = Vec3::from_array(x.center).distance(Vec3::from_array(b.center)) + x.radius;
            assert!(d <= b.radius + 1e-6);
        }
    }
}
