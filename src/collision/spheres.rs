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

/// Whether two spheres whose centres are `d2` apart squared and whose radii sum to `r` have a
/// signed surface distance `√d2 − r` below `best`, without a square root.
#[inline]
fn closer_than(d2: Real, r: Real, best: Real) -> bool {
    let lim = r + best;
    lim > 0.0 && d2 < lim * lim
}

/// A sphere around `spheres`, centred on their centres' bounding box (not the minimal one, but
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
    /// without spheres and pairs naming them are dropped. At most [`MAX_LINKS`] links and
    /// [`MAX_SPHERES`] spheres (callers check; see [`crate::collision::CollisionModel`]).
    pub fn new(mut links: Vec<(u32, Vec<Sphere>)>, link_pairs: &[[u32; 2]]) -> Self {
        links.retain(|(_, s)| !s.is_empty());
        assert!(links.len() <= MAX_LINKS, "at most {MAX_LINKS} links with spheres");
        assert!(links.iter().map(|(_, s)| s.len()).sum::<usize>() <= MAX_SPHERES, "at most {MAX_SPHERES} spheres");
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

    /// Smallest signed surface distance (m) over the sphere pairs of the link pairs `pairs`,
    /// with the link frames `frames`, skipping what the bounding spheres show cannot go below
    /// the best so far (which starts at `below`); returns `below` when nothing is below it. With
    /// `first_only`, returns −∞ as soon as one pair is below `below`.
    fn scan(&self, pairs: &[[u32; 2]], frames: &[Iso], below: Real, first_only: bool) -> Real {
        // World-frame sphere centres, transformed once per group when a pair first needs them.
        let mut centres = [std::mem::MaybeUninit::<Vec3>::uninit(); MAX_SPHERES];
        let mut bounds = [std::mem::MaybeUninit::<Vec3>::uninit(); MAX_LINKS];
        let (mut have_bound, mut have_centres) = (0u64, 0u64);
        let mut best = below;
        for &[a, b] in pairs {
            let (ga, gb) = (&self.groups[a as usize], &self.groups[b as usize]);
            for (g, i) in [(ga, a), (gb, b)] {
                if have_bound & (1 << i) == 0 {
                    have_bound |= 1 << i;
                    bounds[i as usize]
                        .write(frames[g.link as usize].transform_point3a(Vec3::from_array(g.bound.center)));
                }
            }
            // SAFETY: both bounds were written above.
            let (ba, bb) = unsafe { (bounds[a as usize].assume_init(), bounds[b as usize].assume_init()) };
            if !closer_than(ba.distance_squared(bb), ga.bound.radius + gb.bound.radius, best) {
                continue;
            }
            for (g, i) in [(ga, a), (gb, b)] {
                if have_centres & (1 << i) == 0 {
                    have_centres |= 1 << i;
                    let f = &frames[g.link as usize];
                    for k in g.first..g.first + g.count {
                        let c = Vec3::from_array(self.spheres[k as usize].center);
                        centres[k as usize].write(f.transform_point3a(c));
                    }
                }
            }
            for ka in ga.first..ga.first + ga.count {
                let ra = self.spheres[ka as usize].radius;
                // SAFETY: the centres of both groups were written above.
                let ca = unsafe { centres[ka as usize].assume_init() };
                if !closer_than(ca.distance_squared(bb), ra + gb.bound.radius, best) {
                    continue;
                }
                for kb in gb.first..gb.first + gb.count {
                    let cb = unsafe { centres[kb as usize].assume_init() };
                    let (d2, r) = (ca.distance_squared(cb), ra + self.spheres[kb as usize].radius);
                    if closer_than(d2, r, best) {
                        if first_only {
                            // The overlap is decided; its size may round to 0 in √d2 − r.
                            return Real::NEG_INFINITY;
                        }
                        best = d2.sqrt() - r;
                    }
                }
            }
        }
        best
    }

    /// A hash of every sphere, group and pair: keys caches of data filtered with the model.
    pub fn fingerprint(&self) -> u64 {
        let mut b = Vec::new();
        for s in &self.spheres {
            s.center.iter().chain([&s.radius]).for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
        }
        for g in &self.groups {
            [g.link, g.first, g.count].iter().for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
        }
        self.pairs.iter().flatten().for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
        crate::rng::fnv1a64(&b)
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

/// Link frames (and so sphere groups) the fixed-size buffers of the batched tests hold (CPU
/// and GPU).
pub const MAX_LINKS: usize = 32;

/// Spheres a model may hold.
pub const MAX_SPHERES: usize = 1024;

/// Whether `model` reports a collision at joint values `q`, without allocating.
#[inline]
pub fn collides(chain: &Chain, model: &SphereModel, q: &[Real]) -> bool {
    let mut frames = [Iso::IDENTITY; MAX_LINKS];
    link_frames(chain, q, &mut frames[..chain.links.len()]);
    model.collides_at(&frames[..chain.links.len()])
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
