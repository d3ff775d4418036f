//! The sphere model and its test: spheres fixed to link frames, grouped by link, each group
//! bounded by one sphere and split into chunks of at most [`CHUNK`] neighbouring spheres, each
//! bounded too; the model lists the link pairs to test. A test first compares the bounding
//! spheres of a pair, then the chunks' bounds, and expands to sphere pairs only where two
//! chunks are close, so a stretched arm costs one comparison per pair and a near one a few
//! chunk pairs. A configuration collides when any sphere pair of a tested link pair overlaps.
//! (The WGSL twin walks groups and spheres only; the chunks skip work, never change a result.)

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

/// Neighbouring spheres of one group, laid out by coordinate so that one sphere is tested
/// against all of them in a vectorisable loop, and the sphere bounding them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereChunk {
    /// Centre coordinates x, y, z and radii (link frame); entries past `count` have a NaN
    /// radius, which no test passes.
    pub lanes: [[Real; CHUNK]; 4],
    /// Number of spheres (at most [`CHUNK`]).
    pub count: u32,
    /// The bounding sphere (link frame).
    pub bound: Sphere,
}

impl SphereChunk {
    fn new(spheres: &[Sphere]) -> Self {
        let mut lanes = [[0.0; CHUNK]; 4];
        lanes[3] = [Real::NAN; CHUNK];
        for (i, s) in spheres.iter().enumerate() {
            for k in 0..3 {
                lanes[k][i] = s.center[k];
            }
            lanes[3][i] = s.radius;
        }
        SphereChunk { lanes, count: spheres.len() as u32, bound: bounding_sphere(spheres) }
    }

    /// The chunk's centres in the frame `f` (radii kept).
    #[inline(always)]
    fn placed(&self, f: &Iso) -> [[Real; CHUNK]; 4] {
        let (m, t) = (f.matrix3, f.translation);
        let [x, y, z, r] = &self.lanes;
        let mut out = [[0.0; CHUNK]; 4];
        for i in 0..CHUNK {
            out[0][i] = m.x_axis.x * x[i] + m.y_axis.x * y[i] + m.z_axis.x * z[i] + t.x;
            out[1][i] = m.x_axis.y * x[i] + m.y_axis.y * y[i] + m.z_axis.y * z[i] + t.y;
            out[2][i] = m.x_axis.z * x[i] + m.y_axis.z * y[i] + m.z_axis.z * z[i] + t.z;
        }
        out[3] = *r;
        out
    }
}

/// The closest sphere pair of a tested link pair, in the world (base) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestSpheres {
    /// The two links (indices into `chain.links`), the pair's first group's link first.
    pub links: [u32; 2],
    /// The spheres' centres.
    pub centres: [Vec3; 2],
    /// Their radii.
    pub radii: [Real; 2],
    /// Signed distance between the two surfaces (negative: overlap), as the scan computed it.
    pub distance: Real,
}

impl ClosestSpheres {
    /// The unit vector from the first centre toward the second (zero where they coincide).
    pub fn normal(&self) -> Vec3 {
        (self.centres[1] - self.centres[0]).normalize_or_zero()
    }

    /// The closest points of the two surfaces: each centre moved by its radius toward the other.
    pub fn witnesses(&self) -> [Vec3; 2] {
        let n = self.normal();
        [self.centres[0] + n * self.radii[0], self.centres[1] - n * self.radii[1]]
    }
}

/// Spheres per chunk at most.
pub const CHUNK: usize = 8;

/// Chunks a model may hold (median cuts leave at most a few partly filled chunks per group).
pub const MAX_CHUNKS: usize = 512;

/// A scan's working memory, valid where the scan's bit sets say so: chunk bounds and chunks
/// placed in the world frame, and the chunks of a pair's second group near the first group's
/// bound. Kept per thread, off the stack: a scan runs once per environment step, and a frame
/// this size would cost more to set up than the scan of a stretched arm.
struct ScanBuffers {
    chunk_bounds: [Vec3; MAX_CHUNKS],
    placed: [[[Real; CHUNK]; 4]; MAX_CHUNKS],
    near_b: [u32; MAX_CHUNKS],
}

thread_local! {
    static SCAN_BUFFERS: std::cell::RefCell<Box<ScanBuffers>> = std::cell::RefCell::new(Box::new(ScanBuffers {
        chunk_bounds: [Vec3::ZERO; MAX_CHUNKS],
        placed: [[[0.0; CHUNK]; 4]; MAX_CHUNKS],
        near_b: [0; MAX_CHUNKS],
    }));
}

/// Spheres by link and the link pairs to test.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphereModel {
    /// All spheres, group after group, each group chunk after chunk.
    pub spheres: Vec<Sphere>,
    /// One group per link that has spheres, in `chain.links` order.
    pub groups: Vec<SphereGroup>,
    /// All chunks, group after group.
    pub chunks: Vec<SphereChunk>,
    /// Group g's chunks are `chunks[group_chunks[g][0]..group_chunks[g][1]]`.
    pub group_chunks: Vec<[u32; 2]>,
    /// Pairs of group indices to test.
    pub pairs: Vec<[u32; 2]>,
}

/// Orders `spheres` so that each run of at most [`CHUNK`] is compact: halves them at the median
/// of their centres along the axis of widest spread, recursively. Returns the run lengths.
fn chunk_order(spheres: &mut [Sphere]) -> Vec<u32> {
    if spheres.len() <= CHUNK {
        return vec![spheres.len() as u32];
    }
    let (lo, hi) = spheres.iter().fold((Vec3::splat(Real::MAX), Vec3::splat(Real::MIN)), |(lo, hi), s| {
        (lo.min(Vec3::from_array(s.center)), hi.max(Vec3::from_array(s.center)))
    });
    let axis = (hi - lo).max_position();
    spheres.sort_by(|a, b| a.center[axis].total_cmp(&b.center[axis]));
    // Halves of whole chunks where possible, so few chunks are partly filled.
    let half = spheres.len().div_ceil(2).div_ceil(CHUNK) * CHUNK;
    let (left, right) = spheres.split_at_mut(half.min(spheres.len() - 1));
    let mut runs = chunk_order(left);
    runs.extend(chunk_order(right));
    runs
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
        for (link, mut s) in links {
            let first = m.spheres.len() as u32;
            m.groups.push(SphereGroup { link, first, count: s.len() as u32, bound: bounding_sphere(&s) });
            let c0 = m.chunks.len() as u32;
            let mut at = 0;
            for n in chunk_order(&mut s) {
                m.chunks.push(SphereChunk::new(&s[at..at + n as usize]));
                at += n as usize;
            }
            m.group_chunks.push([c0, m.chunks.len() as u32]);
            m.spheres.extend(s);
        }
        assert!(m.chunks.len() <= MAX_CHUNKS, "at most {MAX_CHUNKS} chunks");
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
    /// the best so far (which starts at `below`), and the sphere pair that has it; returns
    /// `below` and no pair when nothing is below it. With `first_only`, returns −∞ (and no
    /// pair) as soon as one pair is below `below`.
    fn scan(
        &self,
        pairs: &[[u32; 2]],
        frames: &[Iso],
        below: Real,
        first_only: bool,
    ) -> (Real, Option<ClosestSpheres>) {
        SCAN_BUFFERS.with_borrow_mut(|buffers| self.scan_into(buffers, pairs, frames, below, first_only))
    }

    /// [`SphereModel::scan`] with the thread's buffers.
    fn scan_into(
        &self,
        buffers: &mut ScanBuffers,
        pairs: &[[u32; 2]],
        frames: &[Iso],
        below: Real,
        first_only: bool,
    ) -> (Real, Option<ClosestSpheres>) {
        let ScanBuffers { chunk_bounds, placed, near_b } = buffers;
        // World-frame bounds and chunks, placed when a test first needs them.
        let mut bounds = [Vec3::ZERO; MAX_LINKS];
        let mut have_bound = 0u64;
        let mut have_chunk_bound = [0u64; MAX_CHUNKS / 64];
        let mut have_placed = [0u64; MAX_CHUNKS / 64];
        let fresh = |bits: &mut [u64], i: u32| {
            let (w, b) = (i as usize / 64, 1u64 << (i % 64));
            let new = bits[w] & b == 0;
            bits[w] |= b;
            new
        };
        let mut best = below;
        let mut closest = None;
        for &[a, b] in pairs {
            let (ga, gb) = (&self.groups[a as usize], &self.groups[b as usize]);
            for (g, i) in [(ga, a), (gb, b)] {
                if have_bound & (1 << i) == 0 {
                    have_bound |= 1 << i;
                    bounds[i as usize] = frames[g.link as usize].transform_point3a(Vec3::from_array(g.bound.center));
                }
            }
            let (ba, bb) = (bounds[a as usize], bounds[b as usize]);
            if !closer_than(ba.distance_squared(bb), ga.bound.radius + gb.bound.radius, best) {
                continue;
            }
            let (fa, fb) = (&frames[ga.link as usize], &frames[gb.link as usize]);
            let (ca, cb) = (self.group_chunks[a as usize], self.group_chunks[b as usize]);
            for (range, f) in [(ca, fa), (cb, fb)] {
                for k in range[0]..range[1] {
                    if fresh(&mut have_chunk_bound, k) {
                        let c = Vec3::from_array(self.chunks[k as usize].bound.center);
                        chunk_bounds[k as usize] = f.transform_point3a(c);
                    }
                }
            }
            // The chunks of b within reach of a's bound.
            let mut n_near = 0;
            for kb in cb[0]..cb[1] {
                let pb = chunk_bounds[kb as usize];
                if closer_than(pb.distance_squared(ba), self.chunks[kb as usize].bound.radius + ga.bound.radius, best) {
                    near_b[n_near] = kb;
                    n_near += 1;
                }
            }
            for ka in ca[0]..ca[1] {
                let chunk_a = &self.chunks[ka as usize];
                let pa = chunk_bounds[ka as usize];
                if !closer_than(pa.distance_squared(bb), chunk_a.bound.radius + gb.bound.radius, best) {
                    continue;
                }
                for &kb in &near_b[..n_near] {
                    let chunk_b = &self.chunks[kb as usize];
                    let pb = chunk_bounds[kb as usize];
                    if !closer_than(pa.distance_squared(pb), chunk_a.bound.radius + chunk_b.bound.radius, best) {
                        continue;
                    }
                    for (k, chunk, f) in [(ka, chunk_a, fa), (kb, chunk_b, fb)] {
                        if fresh(&mut have_placed, k) {
                            placed[k as usize] = chunk.placed(f);
                        }
                    }
                    let (wa, wb) = (&placed[ka as usize], &placed[kb as usize]);
                    for i in 0..chunk_a.count as usize {
                        let (x, y, z, ra) = (wa[0][i], wa[1][i], wa[2][i], wa[3][i]);
                        if !closer_than(Vec3::new(x, y, z).distance_squared(pb), ra + chunk_b.bound.radius, best) {
                            continue;
                        }
                        // All of chunk b at once (padding's NaN radius never passes).
                        let mut near = [false; CHUNK];
                        for j in 0..CHUNK {
                            let (dx, dy, dz) = (x - wb[0][j], y - wb[1][j], z - wb[2][j]);
                            near[j] = closer_than(dx * dx + dy * dy + dz * dz, ra + wb[3][j], best);
                        }
                        if !near.contains(&true) {
                            continue;
                        }
                        if first_only {
                            // The overlap is decided; its size may round to 0 in √d2 − r.
                            return (Real::NEG_INFINITY, None);
                        }
                        for j in (0..CHUNK).filter(|&j| near[j]) {
                            let (dx, dy, dz) = (x - wb[0][j], y - wb[1][j], z - wb[2][j]);
                            let (d2, r) = (dx * dx + dy * dy + dz * dz, ra + wb[3][j]);
                            if closer_than(d2, r, best) {
                                best = d2.sqrt() - r;
                                closest = Some(ClosestSpheres {
                                    links: [ga.link, gb.link],
                                    centres: [Vec3::new(x, y, z), Vec3::new(wb[0][j], wb[1][j], wb[2][j])],
                                    radii: [ra, wb[3][j]],
                                    distance: best,
                                });
                            }
                        }
                    }
                }
            }
        }
        (best, closest)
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
        self.scan(&self.pairs, frames, 0.0, true).0 < 0.0
    }

    /// Smallest signed distance (m) between the surfaces of the tested sphere pairs at `frames`
    /// (negative: overlap), or +∞ for a model with no pairs.
    pub fn min_distance_at(&self, frames: &[Iso]) -> Real {
        self.scan(&self.pairs, frames, Real::INFINITY, false).0
    }

    /// A lower bound of tested link pair `p`'s smallest signed sphere distance (m) at `frames`:
    /// the distance itself where it is below `cap`, else at least `cap` (the distance of the
    /// pair's bounding spheres where they are that far apart, which a far pair then carries for
    /// many steps).
    pub fn pair_clearance_at(&self, p: usize, frames: &[Iso], cap: Real) -> Real {
        let [a, b] = self.pairs[p].map(|g| &self.groups[g as usize]);
        let centre = |g: &SphereGroup| frames[g.link as usize].transform_point3a(Vec3::from_array(g.bound.center));
        let bounds = centre(a).distance(centre(b)) - a.bound.radius - b.bound.radius;
        if bounds >= cap {
            return bounds;
        }
        self.scan(&self.pairs[p..p + 1], frames, cap, false).0
    }

    /// Whether tested link pair `p`'s spheres overlap at `frames`.
    pub fn pair_collides_at(&self, p: usize, frames: &[Iso]) -> bool {
        self.scan(&self.pairs[p..p + 1], frames, 0.0, true).0 < 0.0
    }

    /// Smallest signed distance of tested link pair `p` (an index into `pairs`) at `frames`.
    pub fn pair_distance_at(&self, p: usize, frames: &[Iso]) -> Real {
        self.scan(&self.pairs[p..p + 1], frames, Real::INFINITY, false).0
    }

    /// The loop iterations of one scan of every tested pair when no bound culls anything: per
    /// pair, its first group's chunks, their chunk pairs, each chunk pair's spheres of the first
    /// chunk and its sphere pairs. A kernel whose loops are capped must allow for this.
    pub fn scan_iterations_bound(&self) -> usize {
        let chunks = |g: u32| {
            let [k0, k1] = self.group_chunks[g as usize];
            &self.chunks[k0 as usize..k1 as usize]
        };
        let pair = |&[a, b]: &[u32; 2]| {
            let (ca, cb) = (chunks(a), chunks(b));
            let per_chunk_pair: usize =
                ca.iter().flat_map(|x| cb.iter().map(move |y| (x.count * (1 + y.count)) as usize)).sum();
            ca.len() * (1 + cb.len()) + per_chunk_pair
        };
        self.pairs.iter().map(pair).sum()
    }

    /// The closest sphere pair of tested link pair `p` at `frames` if its signed distance is
    /// below `below` (+∞: always, for a pair with spheres on both links).
    pub fn closest_spheres_at(&self, p: usize, frames: &[Iso], below: Real) -> Option<ClosestSpheres> {
        self.scan(&self.pairs[p..p + 1], frames, below, false).1
    }
}

/// Link frames (and so sphere groups) the fixed-size buffers of the batched tests hold (CPU
/// and GPU).
pub const MAX_LINKS: usize = 32;

/// Link pairs a model may test (every pair of [`MAX_LINKS`] groups).
pub const MAX_PAIRS: usize = MAX_LINKS * (MAX_LINKS - 1) / 2;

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

/// planar2 (link1 0.4 m, then link2 0.3 m) with a 5 cm sphere at the tool end and one on link 1
/// at x = 0.05, and the pair tested: the robot, the model and the two links (link 1, tool).
#[cfg(test)]
pub(crate) fn planar_pair() -> (crate::robot::Robot, SphereModel, [u32; 2]) {
    let r = crate::robot::load_robot(&format!("{}/robots/planar2", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let idx = |name: &str| r.chain.links.iter().position(|l| l.name == name).unwrap() as u32;
    let (l1, tool) = (idx("link1"), idx("tool"));
    let ball = |x: f32| vec![Sphere { center: [x, 0.0, 0.0], radius: 0.05 }];
    let model = SphereModel::new(vec![(tool, ball(0.0)), (l1, ball(0.05))], &[[tool, l1]]);
    (r, model, [l1, tool])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folded_planar_arm_collides_and_stretched_does_not() {
        // planar2: link1 (0.4 m) then link2 (0.3 m); a sphere at the tool end and one at the base.
        let (r, model, [l1, tool]) = planar_pair();
        let c = &r.chain;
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
        let ball = |x: f32| vec![Sphere { center: [x, 0.0, 0.0], radius: 0.05 }];
        let none = SphereModel::new(vec![(tool, ball(0.0)), (l1, ball(0.05))], &[]);
        assert!(none.pairs.is_empty() && min_distance(c, &none, &[0.0, 3.1]).is_infinite());
    }

    /// One pair of one-sphere links: one chunk of the first group, one chunk pair, one sphere
    /// of its first chunk, one sphere pair.
    #[test]
    fn the_scan_bound_of_the_planar_pair_by_hand() {
        let (_, model, _) = planar_pair();
        assert_eq!(model.scan_iterations_bound(), 4);
    }

    /// The pruned scan against every sphere pair of every tested pair, on random models and
    /// frames: the chunks change the work, not the result.
    #[test]
    fn the_pruned_scan_finds_the_brute_force_minimum() {
        use crate::rng::{pcg4d, unit_f32};
        let u = |i: u32, k: u32| unit_f32(pcg4d(i, k, 0xc0, 0)[0]);
        for trial in 0..20u32 {
            let links: Vec<(u32, Vec<Sphere>)> = (0..3u32)
                .map(|l| {
                    let n = 1 + (u(trial * 7 + l, 1) * 40.0) as u32;
                    let spheres = (0..n)
                        .map(|k| {
                            let r = |c: u32| u(trial * 1000 + l * 100 + k, c);
                            Sphere { center: [0.3 * r(2), 0.1 * r(3), 0.1 * r(4)], radius: 0.005 + 0.03 * r(5) }
                        })
                        .collect();
                    (l, spheres)
                })
                .collect();
            let model = SphereModel::new(links, &[[0, 1], [0, 2], [1, 2]]);
            assert!(model.chunks.iter().all(|c| (1..=CHUNK as u32).contains(&c.count)));
            assert_eq!(model.chunks.iter().map(|c| c.count as usize).sum::<usize>(), model.spheres.len());
            for f in 0..10u32 {
                let frames: Vec<Iso> = (0..3u32)
                    .map(|l| {
                        let r = |c: u32| u(trial * 50 + f * 5 + l, 10 + c);
                        let rot = glam::Quat::from_euler(glam::EulerRot::XYZ, 6.0 * r(0), 6.0 * r(1), 6.0 * r(2));
                        Iso::from_rotation_translation(rot, Vec3::new(0.4 * r(3), 0.2 * r(4), 0.2 * r(5)).into())
                    })
                    .collect();
                let mut brute = Real::INFINITY;
                for &[a, b] in &model.pairs {
                    let (ga, gb) = (&model.groups[a as usize], &model.groups[b as usize]);
                    for x in &model.spheres[ga.first as usize..(ga.first + ga.count) as usize] {
                        for y in &model.spheres[gb.first as usize..(gb.first + gb.count) as usize] {
                            let cx = frames[ga.link as usize].transform_point3a(Vec3::from_array(x.center));
                            let cy = frames[gb.link as usize].transform_point3a(Vec3::from_array(y.center));
                            brute = brute.min(cx.distance(cy) - x.radius - y.radius);
                        }
                    }
                }
                let got = model.min_distance_at(&frames);
                assert!((got - brute).abs() < 1e-6, "trial {trial} frame {f}: {got} vs {brute}");
                assert_eq!(model.collides_at(&frames), brute < 0.0, "trial {trial} frame {f}");
            }
        }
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
