// The sphere self-collision test shared by env_step.wgsl and collision.wgsl, the twin of
// src/collision/spheres.rs: link frames at the joint values `sq`, then the smallest signed
// sphere-pair distance over the tested link pairs, skipping a pair, a chunk or a sphere whose
// bounding sphere shows it cannot go below the best so far, in the CPU scan's order, and per
// tested pair its closest sphere pair (src/collision/distance.rs). The collision table follows
// the chain table in `chain`: per link LINK_FLOATS floats (the joint it follows, −1 for the base,
// then its offset), per sphere SPHERE_FLOATS (centre, radius), per chunk CHUNK_FLOATS (first
// sphere, count, 0, 0, bounding centre, radius), per group GROUP_FLOATS (link, first chunk,
// chunk count, 0, bounding centre, radius), per tested pair PAIR_FLOATS group indices
// (src/backend/gpu/collision.rs `chain_with_spheres`). Compiled after frames.wgsl.

// Offsets into `chain` and counts; the kernel's parameters carry them.
struct SphereTable { links: u32, spheres: u32, chunks: u32, groups: u32, pairs: u32, n_links: u32, n_pairs: u32 };

var<private> sq: array<f32, MAX_DOF>;
var<private> moving: array<Iso, MAX_DOF>;
var<private> poses: array<Iso, MAX_LINKS>;

// Frames of every link at `sq` (as src/kinematics/fk.rs `link_frames`).
fn link_frames(dof: u32, st: SphereTable) {
    var t = iso_identity();
    for (var i = 0u; i < dof; i++) {
        t = iso_mul(t, chain_iso(i * JOINT_FLOATS));
        t = move_along_z(t, joint_kind(i), sq[i]);
        moving[i] = t;
    }
    for (var l = 0u; l < st.n_links; l++) {
        let after = chain[st.links + l * LINK_FLOATS];
        let offset = chain_iso(st.links + l * LINK_FLOATS + 1u);
        if (after < 0.0) {
            poses[l] = offset;
        } else {
            poses[l] = iso_mul(moving[u32(after)], offset);
        }
    }
}

fn to_world(link: u32, c: vec3<f32>) -> vec3<f32> {
    return poses[link].r * c + poses[link].t;
}

fn sphere_centre(st: SphereTable, s: u32) -> vec3<f32> {
    let o = st.spheres + s * SPHERE_FLOATS;
    return vec3<f32>(chain[o], chain[o + 1u], chain[o + 2u]);
}

// Whether spheres `d2` apart squared with radii summing to `r` are closer than `best` (as
// src/collision/spheres.rs `closer_than`).
fn closer_than(d2: f32, r: f32, best: f32) -> bool {
    let lim = r + best;
    return lim > 0.0 && d2 < lim * lim;
}

fn dist2(a: vec3<f32>, b: vec3<f32>) -> f32 {
    let d = a - b;
    return dot(d, d);
}

// The closest sphere pair the last pair_scan found below its `below`: centres (world frame,
// closest_a on the pair's first link) and radii (as src/collision/spheres.rs `ClosestSpheres`).
var<private> closest_a: vec3<f32>;
var<private> closest_b: vec3<f32>;
var<private> closest_r: vec2<f32>;
// Whether the last pair_scan met an overlapping sphere pair, decided by the comparison the
// test (`first_only` below 0) decides it by: a scan below any `below` ≥ 0 meets every sphere
// pair that comparison passes, until an overlap makes its best negative.
var<private> scan_overlap: bool;

// Chunk k's bounding centre (link frame) and radius.
fn chunk_centre(st: SphereTable, k: u32) -> vec3<f32> {
    let o = st.chunks + k * CHUNK_FLOATS;
    return vec3<f32>(chain[o + 4u], chain[o + 5u], chain[o + 6u]);
}

fn chunk_radius(st: SphereTable, k: u32) -> f32 {
    return chain[st.chunks + k * CHUNK_FLOATS + 7u];
}

// Tested pair `pair`'s smallest signed distance below `below` (or `below`), its sphere pair in
// closest_* (and in scan_overlap whether one overlaps); with `first_only`, -3e38 as soon as one
// sphere pair is below `below`. Chunk pairs, then sphere pairs, each pruned by bounding spheres
// (as src/collision/spheres.rs `scan_into`): a scan's loops stay short, which llvmpipe needs
// (it ends every loop of an invocation after 65,535 iterations in all).
fn pair_scan(st: SphereTable, pair: u32, below: f32, first_only: bool) -> f32 {
    var best = below;
    scan_overlap = false;
    let ga = st.groups + u32(chain[st.pairs + PAIR_FLOATS * pair]) * GROUP_FLOATS;
    let gb = st.groups + u32(chain[st.pairs + PAIR_FLOATS * pair + 1u]) * GROUP_FLOATS;
    let la = u32(chain[ga]);
    let lb = u32(chain[gb]);
    let ba = to_world(la, vec3<f32>(chain[ga + 4u], chain[ga + 5u], chain[ga + 6u]));
    let bb = to_world(lb, vec3<f32>(chain[gb + 4u], chain[gb + 5u], chain[gb + 6u]));
    let rga = chain[ga + 7u];
    let rgb = chain[gb + 7u];
    if (!closer_than(dist2(ba, bb), rga + rgb, best)) { return best; }
    let ka0 = u32(chain[ga + 1u]);
    let kb0 = u32(chain[gb + 1u]);
    for (var ka = ka0; ka < ka0 + u32(chain[ga + 2u]); ka++) {
        let pa = to_world(la, chunk_centre(st, ka));
        let rka = chunk_radius(st, ka);
        if (!closer_than(dist2(pa, bb), rka + rgb, best)) { continue; }
        for (var kb = kb0; kb < kb0 + u32(chain[gb + 2u]); kb++) {
            let pb = to_world(lb, chunk_centre(st, kb));
            let rkb = chunk_radius(st, kb);
            if (!closer_than(dist2(pb, ba), rkb + rga, best) || !closer_than(dist2(pa, pb), rka + rkb, best)) {
                continue;
            }
            let fa = u32(chain[st.chunks + ka * CHUNK_FLOATS]);
            let fb = u32(chain[st.chunks + kb * CHUNK_FLOATS]);
            for (var i = fa; i < fa + u32(chain[st.chunks + ka * CHUNK_FLOATS + 1u]); i++) {
                let ca = to_world(la, sphere_centre(st, i));
                let ra = chain[st.spheres + i * SPHERE_FLOATS + 3u];
                if (!closer_than(dist2(ca, pb), ra + rkb, best)) { continue; }
                for (var j = fb; j < fb + u32(chain[st.chunks + kb * CHUNK_FLOATS + 1u]); j++) {
                    let cb = to_world(lb, sphere_centre(st, j));
                    let d2 = dist2(ca, cb);
                    let rj = chain[st.spheres + j * SPHERE_FLOATS + 3u];
                    if (closer_than(d2, ra + rj, best)) {
                        // The overlap is decided; its size may round to 0 in sqrt(d2) - r.
                        scan_overlap = scan_overlap || closer_than(d2, ra + rj, 0.0);
                        if (first_only) { return -3.0e38; }
                        best = sqrt(d2) - (ra + rj);
                        closest_a = ca;
                        closest_b = cb;
                        closest_r = vec2<f32>(ra, rj);
                    }
                }
            }
        }
    }
    return best;
}

// The smallest signed distance over the tested pairs below `below` (or `below`); with
// `first_only`, -3e38 as soon as one pair is below `below`.
fn sphere_scan(st: SphereTable, below: f32, first_only: bool) -> f32 {
    var best = below;
    for (var k = 0u; k < st.n_pairs; k++) {
        best = pair_scan(st, k, best, first_only);
        if (first_only && best < below) { return best; }
    }
    return best;
}

// The unit vector from the closest pair's first centre toward its second (zero where they
// coincide), and the two surfaces' closest points (ClosestSpheres normal and witnesses).
fn closest_normal() -> vec3<f32> {
    let d = closest_b - closest_a;
    let len = length(d);
    if (len > 0.0) { return d / len; }
    return vec3<f32>(0.0);
}

fn closest_witness(k: u32) -> vec3<f32> {
    let n = closest_normal();
    if (k == 0u) { return closest_a + n * closest_r.x; }
    return closest_b - n * closest_r.y;
}
