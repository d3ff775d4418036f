// The self-collision test on the GPU: for each configuration, the link frames (as
// src/kinematics/fk.rs `link_frames`), then the smallest signed sphere-pair distance over the
// model's link pairs, skipping a pair whose bounding spheres are farther apart than the best so
// far (as src/collision/spheres.rs `min_distance_at`); negative = collision.
// Rust twin: src/backend/gpu/collision.rs. Compiled after frames.wgsl.

const MAX_DOF: u32 = 12u;
const MAX_LINKS: u32 = 48u;

struct CollisionParams { n: u32, dof: u32, n_links: u32, n_pairs: u32 };

@group(0) @binding(0) var<uniform> cp: CollisionParams;
// The chain table of env_step.wgsl (16 floats per joint, end-effector offset after MAX_DOF joints).
@group(0) @binding(1) var<storage, read> chain: array<f32>;
// Per link 13 floats: the joint it follows (−1: the base), then its offset (rotation columns,
// translation).
@group(0) @binding(2) var<storage, read> links: array<f32>;
// Per sphere 4 floats: centre x, y, z (link frame), radius.
@group(0) @binding(3) var<storage, read> spheres: array<f32>;
// Per link group 8 floats: link, first sphere, sphere count, 0, bounding centre x, y, z, radius.
@group(0) @binding(4) var<storage, read> groups: array<f32>;
// Pairs of group indices.
@group(0) @binding(5) var<storage, read> pairs: array<u32>;
// Configurations (n × dof, row-major) and the result per configuration.
@group(0) @binding(6) var<storage, read> qs: array<f32>;
@group(0) @binding(7) var<storage, read_write> out: array<f32>;

fn read_iso(buf_chain: bool, c: u32) -> Iso {
    var v: array<f32, 12>;
    for (var i = 0u; i < 12u; i++) {
        if (buf_chain) { v[i] = chain[c + i]; } else { v[i] = links[c + i]; }
    }
    return Iso(mat3x3<f32>(vec3<f32>(v[0], v[1], v[2]), vec3<f32>(v[3], v[4], v[5]), vec3<f32>(v[6], v[7], v[8])),
               vec3<f32>(v[9], v[10], v[11]));
}

var<private> moving: array<Iso, MAX_DOF>;
var<private> poses: array<Iso, MAX_LINKS>;

fn world(link: u32, c: vec3<f32>) -> vec3<f32> {
    return poses[link].r * c + poses[link].t;
}

fn sphere_center(s: u32) -> vec3<f32> {
    return vec3<f32>(spheres[s * 4u], spheres[s * 4u + 1u], spheres[s * 4u + 2u]);
}

@compute @workgroup_size(64)
fn check(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= cp.n) { return; }
    var t = iso_identity();
    for (var i = 0u; i < cp.dof; i++) {
        t = iso_mul(t, read_iso(true, i * 16u));
        t = move_along_z(t, u32(chain[i * 16u + 12u]), qs[e * cp.dof + i]);
        moving[i] = t;
    }
    for (var l = 0u; l < cp.n_links; l++) {
        let after = links[l * 13u];
        let offset = read_iso(false, l * 13u + 1u);
        if (after < 0.0) {
            poses[l] = offset;
        } else {
            poses[l] = iso_mul(moving[u32(after)], offset);
        }
    }
    var best = 3.0e38;
    for (var p = 0u; p < cp.n_pairs; p++) {
        let ga = pairs[2u * p] * 8u;
        let gb = pairs[2u * p + 1u] * 8u;
        let la = u32(groups[ga]);
        let lb = u32(groups[gb]);
        let ba = world(la, vec3<f32>(groups[ga + 4u], groups[ga + 5u], groups[ga + 6u]));
        let bb = world(lb, vec3<f32>(groups[gb + 4u], groups[gb + 5u], groups[gb + 6u]));
        if (distance(ba, bb) - groups[ga + 7u] - groups[gb + 7u] >= best) { continue; }
        let fa = u32(groups[ga + 1u]);
        let fb = u32(groups[gb + 1u]);
        for (var i = fa; i < fa + u32(groups[ga + 2u]); i++) {
            let ca = world(la, sphere_center(i));
            for (var j = fb; j < fb + u32(groups[gb + 2u]); j++) {
                let d = distance(ca, world(lb, sphere_center(j))) - spheres[i * 4u + 3u] - spheres[j * 4u + 3u];
                best = min(best, d);
            }
        }
    }
    out[e] = best;
}
