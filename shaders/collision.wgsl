// The self-collision test on the GPU for a batch of configurations: the smallest signed
// sphere-pair distance of each (negative = collision), as src/collision/spheres.rs
// `min_distance`. Rust twin: src/backend/gpu/collision.rs. Compiled after frames.wgsl and
// spheres.wgsl.

struct CollisionParams {
    n: u32, dof: u32, links: u32, spheres: u32,
    groups: u32, pairs: u32, n_links: u32, n_pairs: u32,
};

@group(0) @binding(0) var<uniform> cp: CollisionParams;
// The chain table of env_step.wgsl followed by the collision table of spheres.wgsl.
@group(0) @binding(1) var<storage, read> chain: array<f32>;
// Configurations (n × dof, row-major) and the result per configuration.
@group(0) @binding(2) var<storage, read> qs: array<f32>;
@group(0) @binding(3) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(WORKGROUP)
fn check(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if (e >= cp.n) { return; }
    for (var i = 0u; i < cp.dof; i++) { sq[i] = qs[e * cp.dof + i]; }
    let st = SphereTable(cp.links, cp.spheres, cp.groups, cp.pairs, cp.n_links, cp.n_pairs);
    link_frames(cp.dof, st);
    out[e] = sphere_scan(st, 3.0e38, false);
}
