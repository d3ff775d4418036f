// The self-collision test on the GPU for a batch of configurations: the smallest signed
// sphere-pair distance of each (negative = collision), as src/collision/spheres.rs
// `min_distance` (`check`), or every tested pair's distance and witness points, as
// src/collision/distance.rs `batch_pair_distances` (`distances`). Rust twin: src/backend/gpu/collision.rs. Compiled after frames.wgsl and
// spheres.wgsl.

struct CollisionParams {
    n: u32, dof: u32, links: u32, spheres: u32,
    chunks: u32, groups: u32, pairs: u32, n_links: u32,
    n_pairs: u32, _pad0: u32, _pad1: u32, _pad2: u32,
};

@group(0) @binding(0) var<uniform> cp: CollisionParams;
// The chain table of env_step.wgsl followed by the collision table of spheres.wgsl.
@group(0) @binding(1) var<storage, read> chain: array<f32>;
// Configurations (n × dof, row-major) and the result per configuration (`check`: one float;
// `distances`: PAIR_DISTANCE_FLOATS per tested pair, one invocation per pair).
@group(0) @binding(2) var<storage, read> qs: array<f32>;
@group(0) @binding(3) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(WORKGROUP)
fn check(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= cp.n) { return; }
    for (var i = 0u; i < cp.dof; i++) { sq[i] = qs[e * cp.dof + i]; }
    let st = SphereTable(cp.links, cp.spheres, cp.chunks, cp.groups, cp.pairs, cp.n_links, cp.n_pairs);
    link_frames(cp.dof, st);
    out[e] = sphere_scan(st, 3.0e38, false);
}

// One invocation per (configuration, tested pair).
@compute @workgroup_size(WORKGROUP)
fn distances(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x >= cp.n * cp.n_pairs) { return; }
    let e = gid.x / cp.n_pairs;
    let p = gid.x % cp.n_pairs;
    for (var i = 0u; i < cp.dof; i++) { sq[i] = qs[e * cp.dof + i]; }
    let st = SphereTable(cp.links, cp.spheres, cp.chunks, cp.groups, cp.pairs, cp.n_links, cp.n_pairs);
    link_frames(cp.dof, st);
    let o = gid.x * PAIR_DISTANCE_FLOATS;
    out[o] = pair_scan(st, p, 3.0e38, false);
    let wa = closest_witness(0u);
    let wb = closest_witness(1u);
    out[o + 1u] = wa.x; out[o + 2u] = wa.y; out[o + 3u] = wa.z;
    out[o + 4u] = wb.x; out[o + 5u] = wb.y; out[o + 6u] = wb.z;
}
