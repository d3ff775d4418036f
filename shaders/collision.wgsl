// The self-collision test on the GPU: for each configuration, the link frames (as
// src/kinematics/fk.rs `link_poses`), the sphere centres, and the smallest signed distance over
// the model's sphere pairs (as src/collision/spheres.rs `min_distance`); negative = collision.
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
// Per sphere 5 floats: link, centre x, y, z (link frame), radius.
@group(0) @binding(3) var<storage, read> spheres: array<f32>;
@group(0) @binding(4) var<storage, read> pairs: array<u32>;
// Configurations (n × dof, row-major) and the result per configuration.
@group(0) @binding(5) var<storage, read> qs: array<f32>;
@group(0) @binding(6) var<storage, read_write> out: array<f32>;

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

fn sphere_center(s: u32) -> vec3<f32> {
    let link = u32(spheres[s * 5u]);
    let c = vec3<f32>(spheres[s * 5u + 1u], spheres[s * 5u + 2u], spheres[s * 5u + 3u]);
    return poses[link].r * c + poses[link].t;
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
        let a = pairs[2u * p];
        let b = pairs[2u * p + 1u];
        let d = distance(sphere_center(a), sphere_center(b)) - spheres[a * 5u + 4u] - spheres[b * 5u + 4u];
        best = min(best, d);
    }
    out[e] = best;
}
