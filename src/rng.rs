//! Counter-based random numbers keyed on (seed, env, step, stream).
//!
//! Every random draw of the batched environment is a pure function of its key, so results do not
//! depend on thread count or on the order in which environments are processed, and the WGSL
//! backend can reproduce the CPU draws bit for bit. The hash is `pcg4d` (Jarzynski & Olano,
//! "Hash Functions for GPU Rendering", JCGT 2020): 32-bit integer arithmetic only, which WGSL
//! supports natively; a WGSL twin must mirror these functions line for line.

/// Four 32-bit words of hash output for the key `(a, b, c, d)`.
#[inline]
pub fn pcg4d(a: u32, b: u32, c: u32, d: u32) -> [u32; 4] {
    let mut v = [
        a.wrapping_mul(1664525).wrapping_add(1013904223),
        b.wrapping_mul(1664525).wrapping_add(1013904223),
        c.wrapping_mul(1664525).wrapping_add(1013904223),
        d.wrapping_mul(1664525).wrapping_add(1013904223),
    ];
    mix(&mut v);
    for x in v.iter_mut() {
        *x ^= *x >> 16;
    }
    mix(&mut v);
    v
}

#[inline]
fn mix(v: &mut [u32; 4]) {
    v[0] = v[0].wrapping_add(v[1].wrapping_mul(v[3]));
    v[1] = v[1].wrapping_add(v[2].wrapping_mul(v[0]));
    v[2] = v[2].wrapping_add(v[0].wrapping_mul(v[1]));
    v[3] = v[3].wrapping_add(v[1].wrapping_mul(v[2]));
}

/// A uniform float in [0, 1) from the top 24 bits of a word (exact in `f32`).
#[inline]
pub fn unit_f32(word: u32) -> f32 {
    (word >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A uniform index in `0..len` (len > 0), by the multiply-shift method (no modulo bias worth
/// noting for len ≪ 2³²).
#[inline]
pub fn index(word: u32, len: u32) -> u32 {
    ((word as u64 * len as u64) >> 32) as u32
}

/// Names the independent random streams of one (seed, env, step) key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Stream {
    /// Auto-reset: start and target indices into the region's point set.
    Reset = 0,
    /// Gaussian action noise, joints 0–3 (stream + 1 for 4–7, and so on).
    Action = 16,
    /// Workspace sampling of joint vectors.
    Workspace = 64,
    /// The fixed test episodes.
    TestEpisodes = 96,
    /// The points a region keeps under `[workspace] points_per_region`.
    FixedPoints = 97,
    /// Minibatch permutations of the PPO update (one stream per epoch from here).
    Minibatch = 128,
    /// Curriculum evaluation episodes (one stream per evaluation from here).
    CurriculumEval = 1 << 20,
}

/// A stateless generator bound to one seed: `draw(env, step, stream)` is deterministic.
#[derive(Clone, Copy, Debug)]
pub struct KeyedRng {
    /// The run's seed.
    pub seed: u32,
}

impl KeyedRng {
    /// Four uniform words for the key.
    #[inline]
    pub fn words(&self, env: u32, step: u32, stream: u32) -> [u32; 4] {
        pcg4d(self.seed, env, step, stream)
    }

    /// Four standard normal samples for the key (Box–Muller on two word pairs).
    #[inline]
    pub fn normals(&self, env: u32, step: u32, stream: u32) -> [f32; 4] {
        let w = self.words(env, step, stream);
        let (a, b) = box_muller(w[0], w[1]);
        let (c, d) = box_muller(w[2], w[3]);
        [a, b, c, d]
    }
}

/// Two independent standard normals from two uniform words.
#[inline]
pub fn box_muller(w0: u32, w1: u32) -> (f32, f32) {
    // 1 - u keeps the logarithm's argument in (0, 1].
    let u1 = 1.0 - unit_f32(w0);
    let u2 = unit_f32(w1);
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (2.0 * std::f32::consts::PI * u2).sin_cos();
    (r * c, r * s)
}

/// 64-bit FNV-1a over bytes; used to key caches on their inputs (not for security).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg4d_is_deterministic_and_key_sensitive() {
        assert_eq!(pcg4d(1, 2, 3, 4), pcg4d(1, 2, 3, 4));
        assert_ne!(pcg4d(1, 2, 3, 4), pcg4d(1, 2, 3, 5));
        assert_ne!(pcg4d(1, 2, 3, 4), pcg4d(2, 2, 3, 4));
    }

    /// Fixed outputs for fixed keys, computed from the published algorithm: `shaders/rng.wgsl`
    /// must give the same words, so a change here is a change of every draw on both backends.
    #[test]
    fn pcg4d_gives_the_pinned_words() {
        assert_eq!(pcg4d(0, 0, 0, 0), [0x0f02_f829, 0x2d56_8769, 0x32b0_c43b, 0xd325_48ea]);
        assert_eq!(pcg4d(1, 2, 3, 4), [0x3622_cd16, 0xf114_71d8, 0xe110_9b3f, 0x02b9_4c2f]);
        assert_eq!(pcg4d(7, 123, 45, 16), [0xc447_962b, 0x5f5e_4283, 0xed93_5541, 0x058e_3be2]);
        assert_eq!(pcg4d(u32::MAX, u32::MAX, u32::MAX, u32::MAX), [0x974e_d892, 0xc015_dc67, 0x9f95_5760, 0xa1bb_a208]);
    }

    /// Box–Muller of the pinned words against the same formula in f64 (the f32 logarithm,
    /// square root and sine differ from it, and from WGSL's builtins, by a few ulp).
    #[test]
    fn normals_give_the_pinned_values() {
        let cases = [
            ((1, 2, 3, 4), [0.643_618_15, -0.246_822_96, 2.051_27, 0.137_337_18]),
            ((7, 123, 45, 16), [-1.187_590_4, 1.225_005_2, 2.272_827_8, 0.311_845_7]),
        ];
        for ((seed, env, step, stream), want) in cases {
            let got = KeyedRng { seed }.normals(env, step, stream);
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 2e-6, "key ({seed}, {env}, {step}, {stream}): {got:?}, pinned {want:?}");
            }
        }
        assert_eq!(box_muller(0, 0), (0.0, 0.0), "u1 = 1: radius 0");
        let (c, s) = box_muller(0x8000_0000, 0x2000_0000);
        assert!((c - 0.832_554_6).abs() <= 1e-6 && (s - 0.832_554_6).abs() <= 1e-6, "{c} {s}");
    }

    #[test]
    fn uniform_and_normal_moments() {
        let rng = KeyedRng { seed: 7 };
        let n = 200_000u32;
        let (mut su, mut sn, mut sn2) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            let w = rng.words(i, 0, 0);
            su += unit_f32(w[0]) as f64;
            let z = rng.normals(i, 1, 0);
            sn += z[0] as f64;
            sn2 += (z[0] as f64).powi(2);
        }
        let n = n as f64;
        assert!((su / n - 0.5).abs() < 0.005, "uniform mean {}", su / n);
        assert!((sn / n).abs() < 0.01, "normal mean {}", sn / n);
        assert!((sn2 / n - 1.0).abs() < 0.02, "normal variance {}", sn2 / n);
    }

    #[test]
    fn index_stays_in_range() {
        for i in 0..10_000u32 {
            let w = pcg4d(i, 9, 9, 9)[0];
            assert!(index(w, 7) < 7);
        }
        assert_eq!(index(u32::MAX, 1), 0);
    }
}
