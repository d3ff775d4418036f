// Counter-based random numbers, the twin of src/rng.rs: pcg4d (Jarzynski & Olano 2020) with
// 32-bit integer arithmetic only. Prepended to every kernel that draws random numbers. The unit
// tests of src/rng.rs pin pcg4d's words and Box–Muller's values for fixed keys: these functions
// must give the same.

fn pcg_mix(v: vec4<u32>) -> vec4<u32> {
    var r = v;
    r.x = r.x + r.y * r.w;
    r.y = r.y + r.z * r.x;
    r.z = r.z + r.x * r.y;
    r.w = r.w + r.y * r.z;
    return r;
}

fn pcg4d(a: u32, b: u32, c: u32, d: u32) -> vec4<u32> {
    var v = vec4<u32>(a, b, c, d) * 1664525u + vec4<u32>(1013904223u);
    v = pcg_mix(v);
    v = v ^ (v >> vec4<u32>(16u));
    return pcg_mix(v);
}

// High 32 bits of a 32×32-bit product (WGSL has no 64-bit integers).
fn mul_hi(a: u32, b: u32) -> u32 {
    let a_lo = a & 0xffffu; let a_hi = a >> 16u;
    let b_lo = b & 0xffffu; let b_hi = b >> 16u;
    let lo_lo = a_lo * b_lo;
    let hi_lo = a_hi * b_lo;
    let lo_hi = a_lo * b_hi;
    let hi_hi = a_hi * b_hi;
    let cross = (lo_lo >> 16u) + (hi_lo & 0xffffu) + (lo_hi & 0xffffu);
    return hi_hi + (hi_lo >> 16u) + (lo_hi >> 16u) + (cross >> 16u);
}

// A uniform index in 0..len (multiply-shift), as rng::index.
fn rng_index(word: u32, len: u32) -> u32 { return mul_hi(word, len); }

// A uniform float in [0, 1) from the top 24 bits, as rng::unit_f32.
fn unit_f32(w: u32) -> f32 { return f32(w >> 8u) * (1.0 / 16777216.0); }

// Two standard normals from two words, as rng::box_muller.
fn box_muller(w0: u32, w1: u32) -> vec2<f32> {
    let u1 = 1.0 - unit_f32(w0);
    let u2 = unit_f32(w1);
    let r = sqrt(-2.0 * log(u1));
    let a = 2.0 * PI * u2;
    return vec2<f32>(r * cos(a), r * sin(a));
}
