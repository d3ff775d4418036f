//! `f32` views packed as the bf16 operands of the matrix units, zero-padded to whole blocks:
//! A row-major `(mp, kp)`; B pair-interleaved ("VNNI") `(kp/2, 2·np)`, element (k, n) at
//! `[k / 2][2n + k % 2]`, so that one 32-bit word holds the two values of k a dot-product
//! instruction multiplies together. Conversion rounds to nearest even (`vcvtne2ps2bf16`), the
//! same instruction on every path, so the packed operands never depend on which kernel runs.
//!
//! Views with unit column stride (row-major) and unit row stride (a transpose) take
//! 16×16 block paths; any other stride is gathered element by element.

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

use super::view::View;

/// Rows and columns of the output are padded to this (a 2 × 2 block of 16 × 16 tiles).
pub const BLOCK_MN: usize = 32;
/// The inner dimension is padded to this (one tile row of 32 bf16).
pub const BLOCK_K: usize = 32;

/// `x` rounded up to a multiple of `m`.
pub fn round_up(x: usize, m: usize) -> usize {
    x.div_ceil(m) * m
}

/// Sizes `out` to `len`; zeroes it where some of it is padding (the packers write every other
/// element).
fn resize_padded(out: &mut Vec<u16>, len: usize, padded: bool) {
    out.resize(len, 0);
    if padded {
        out.fill(0);
    }
}

/// Mask of the first `n` of 16 lanes.
#[inline(always)]
fn lanes(n: usize) -> u16 {
    if n >= 16 {
        u16::MAX
    } else {
        (1u16 << n) - 1
    }
}

/// Loads up to 16 contiguous floats of `v.data` from `start` (the rest zero).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn load16(data: &[f32], start: usize, n: usize) -> __m512 {
    let n = n.min(16);
    debug_assert!(n == 0 || start + n <= data.len());
    if n == 0 {
        return _mm512_setzero_ps();
    }
    _mm512_maskz_loadu_ps(lanes(n), data.as_ptr().add(start))
}

/// 16 strided elements of `v` from (r, c) stepping (dr, dc), `n` of them valid (the rest zero).
#[inline(always)]
fn gather16(v: &View, r: usize, c: usize, dr: usize, dc: usize, n: usize) -> [f32; 16] {
    let mut t = [0.0f32; 16];
    for (i, x) in t.iter_mut().enumerate().take(n) {
        *x = v.at(r + i * dr, c + i * dc);
    }
    t
}

/// Whether this processor has every instruction set the bf16 packers use: AVX-512 F, BW, VL
/// and BF16 (the conversion writes a 256-bit register, an AVX-512 VL form).
#[cfg(target_arch = "x86_64")]
pub fn bf16_packers_available() -> bool {
    let f = crate::host::Features::here();
    f.avx512f && f.avx512bw && f.avx512vl && f.avx512bf16
}

/// Converts 16 floats to bf16 and stores them at `dst`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bf16,avx512vl")]
#[inline]
unsafe fn store16(dst: *mut u16, x: __m512) {
    _mm256_storeu_si256(dst.cast(), std::mem::transmute::<__m256bh, __m256i>(_mm512_cvtneps_pbh(x)));
}

/// Transposes a 16 × 16 matrix of 32-bit lanes held as 16 rows, by exchanging bit `b` of the
/// row and lane index for b = 8, 4, 2, 1 (each exchange is one two-source permute per row).
/// Every loop has a constant trip count, so the rows stay in registers.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn transpose16(r: &mut [__m512i; 16]) {
    #[inline(always)]
    unsafe fn exchange<const B: usize>(r: &mut [__m512i; 16]) {
        let mut lo = [0i32; 16];
        let mut hi = [0i32; 16];
        for l in 0..16 {
            (lo[l], hi[l]) =
                if l & B == 0 { (l as i32, (l + B) as i32) } else { ((16 + l - B) as i32, (16 + l) as i32) };
        }
        let (lo, hi) = (_mm512_loadu_si512(lo.as_ptr().cast()), _mm512_loadu_si512(hi.as_ptr().cast()));
        for i in 0..16 {
            if i & B == 0 {
                let (x, y) = (r[i], r[i + B]);
                r[i] = _mm512_permutex2var_epi32(x, lo, y);
                r[i + B] = _mm512_permutex2var_epi32(x, hi, y);
            }
        }
    }
    exchange::<8>(r);
    exchange::<4>(r);
    exchange::<2>(r);
    exchange::<1>(r);
}

/// 16 rows of up to 16 contiguous floats, row i at `start + i·stride`; rows at or past
/// `n_rows` and lanes at or past `n_lanes` read as zero (their addresses are not touched).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn load_block(data: &[f32], start: usize, stride: usize, n_rows: usize, n_lanes: usize) -> [__m512i; 16] {
    let mut t = [_mm512_setzero_si512(); 16];
    let mask = lanes(n_lanes.min(16));
    for (i, row) in t.iter_mut().enumerate() {
        let m = if i < n_rows { mask } else { 0 };
        // A zero mask reads nothing, so the address may lie past the slice.
        *row = _mm512_castps_si512(_mm512_maskz_loadu_ps(m, data.as_ptr().wrapping_add(start + i * stride)));
    }
    t
}

/// Packs `v` `(m, k)` as A `(mp, kp)` row-major bf16 into `out`; returns `(mp, kp)`.
///
/// # Safety
/// The processor must support AVX-512 F, BW, VL and BF16 ([`bf16_packers_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512bf16,avx512vl")]
pub unsafe fn pack_a(v: &View, out: &mut Vec<u16>) -> (usize, usize) {
    let (m, k) = (v.rows, v.cols);
    let (mp, kp) = (round_up(m.max(1), BLOCK_MN), round_up(k.max(1), BLOCK_K));
    resize_padded(out, mp * kp, m != mp || k != kp);
    let dst = out.as_mut_ptr();
    let store = |at: usize, x: __m512| store16(dst.add(at), x);
    if v.cs == 1 {
        for r in 0..m {
            for c0 in (0..k).step_by(16) {
                store(r * kp + c0, load16(v.data, r * v.rs + c0, k - c0));
            }
        }
    } else if v.rs == 1 {
        // Element (r, c) at r + c·cs: 16 columns of 16 contiguous rows, transposed in registers.
        for r0 in (0..m).step_by(16) {
            for c0 in (0..k).step_by(16) {
                let mut t = load_block(v.data, r0 + c0 * v.cs, v.cs, k - c0, m - r0);
                transpose16(&mut t);
                for (i, row) in t.iter().enumerate() {
                    if r0 + i < m {
                        store((r0 + i) * kp + c0, _mm512_castsi512_ps(*row));
                    }
                }
            }
        }
    } else {
        for r in 0..m {
            for c0 in (0..k).step_by(16) {
                let g = gather16(v, r, c0, 0, 1, (k - c0).min(16));
                store(r * kp + c0, _mm512_loadu_ps(g.as_ptr()));
            }
        }
    }
    (mp, kp)
}

/// Packs `v` `(k, n)` as B in the pair-interleaved layout `(kp/2, 2·np)` into `out`; returns
/// `(kp, np)`.
///
/// # Safety
/// The processor must support AVX-512 F, BW, VL and BF16 ([`bf16_packers_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512bf16,avx512vl")]
pub unsafe fn pack_b(v: &View, out: &mut Vec<u16>) -> (usize, usize) {
    let (k, n) = (v.rows, v.cols);
    let (kp, np) = (round_up(k.max(1), BLOCK_K), round_up(n.max(1), BLOCK_MN));
    resize_padded(out, kp * np, k != kp || n != np);
    let dst = out.as_mut_ptr();
    let row_len = 2 * np;
    if v.rs == 1 && v.cs != 1 {
        // Element (k, n) at k + n·cs: each n holds its k contiguous, so 32 values of k convert
        // to 16 words of pairs in place, and a 16 × 16 word transpose makes the rows of pairs.
        for c0 in (0..n).step_by(16) {
            for r0 in (0..k).step_by(32) {
                let mut t = [_mm512_setzero_si512(); 16];
                for (i, word_row) in t.iter_mut().enumerate().take(n - c0) {
                    let at = r0 + (c0 + i) * v.cs;
                    let lo = load16(v.data, at, k - r0);
                    let hi = load16(v.data, at + 16, (k - r0).saturating_sub(16));
                    *word_row = std::mem::transmute::<__m512bh, __m512i>(_mm512_cvtne2ps_pbh(hi, lo));
                }
                transpose16(&mut t);
                for (p, row) in t.iter().enumerate().take((k - r0).div_ceil(2)) {
                    _mm512_storeu_si512(dst.add((r0 / 2 + p) * row_len + 2 * c0).cast(), *row);
                }
            }
        }
        return (kp, np);
    }
    // Rows 2j and 2j+1, 16 columns at a time, interleaved lane by lane.
    let mut idx = [0i16; 32];
    for (l, x) in idx.iter_mut().enumerate() {
        *x = (l / 2 + 16 * (l % 2)) as i16;
    }
    let interleave = _mm512_loadu_si512(idx.as_ptr().cast());
    for j in 0..k.div_ceil(2) {
        for c0 in (0..n).step_by(16) {
            let w = n - c0;
            let (even, odd) = if v.cs == 1 {
                let odd = if 2 * j + 1 < k { load16(v.data, (2 * j + 1) * v.rs + c0, w) } else { _mm512_setzero_ps() };
                (load16(v.data, 2 * j * v.rs + c0, w), odd)
            } else {
                let g = |r: usize| {
                    if r < k {
                        _mm512_loadu_ps(gather16(v, r, c0, 0, 1, w.min(16)).as_ptr())
                    } else {
                        _mm512_setzero_ps()
                    }
                };
                (g(2 * j), g(2 * j + 1))
            };
            let both = std::mem::transmute::<__m512bh, __m512i>(_mm512_cvtne2ps_pbh(odd, even));
            _mm512_storeu_si512(dst.add(j * row_len + 2 * c0).cast(), _mm512_permutexvar_epi16(interleave, both));
        }
    }
    (kp, np)
}

/// The bf16 value nearest `x` (ties to even), as its bits: the scalar statement of the
/// conversion the packers use, for tests and references.
#[cfg(test)]
pub fn bf16_bits(x: f32) -> u16 {
    let b = x.to_bits();
    if x.is_nan() {
        return ((b >> 16) | 0x40) as u16;
    }
    ((b + 0x7fff + ((b >> 16) & 1)) >> 16) as u16
}

/// The `f32` a bf16 bit pattern stands for.
#[cfg(test)]
pub fn bf16_value(bits: u16) -> f32 {
    f32::from_bits((bits as u32) << 16)
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    fn has_bf16() -> bool {
        bf16_packers_available()
    }

    fn matrix(rows: usize, cols: usize, seed: u32) -> Vec<f32> {
        (0..rows * cols)
            .map(|i| ((i as u32).wrapping_mul(2_654_435_761).wrapping_add(seed) % 2001) as f32 / 997.0 - 1.0)
            .collect()
    }

    /// Every layout and stride path against the element-by-element definition.
    #[test]
    fn packed_operands_match_their_definition() {
        if !crate::host::ran_on(has_bf16(), "bf16 operand packing (AVX-512 BF16)") {
            return;
        }
        for (rows, cols) in [(1, 1), (7, 33), (16, 16), (37, 50), (64, 128)] {
            let data = matrix(rows, cols, 5);
            let row_major = View::rows(&data, rows, cols);
            let transposed = View::rows(&data, cols, rows).t();
            // A view with neither stride 1: every other column of a wider matrix.
            let wide = matrix(rows, 2 * cols, 9);
            let strided = View { data: &wide, rows, cols, rs: 2 * cols, cs: 2 };
            for v in [row_major, transposed, strided] {
                let mut a = Vec::new();
                let (mp, kp) = unsafe { pack_a(&v, &mut a) };
                assert_eq!((mp % 32, kp % 32, a.len()), (0, 0, mp * kp));
                for r in 0..mp {
                    for c in 0..kp {
                        let want = if r < v.rows && c < v.cols { bf16_bits(v.at(r, c)) } else { 0 };
                        assert_eq!(a[r * kp + c], want, "A ({r}, {c}) of {rows}×{cols}, strides {} {}", v.rs, v.cs);
                    }
                }
                let mut b = Vec::new();
                let (kp, np) = unsafe { pack_b(&v, &mut b) };
                assert_eq!(b.len(), kp * np);
                for r in 0..kp {
                    for c in 0..np {
                        let want = if r < v.rows && c < v.cols { bf16_bits(v.at(r, c)) } else { 0 };
                        assert_eq!(b[(r / 2) * 2 * np + 2 * c + r % 2], want, "B ({r}, {c}) of {rows}×{cols}");
                    }
                }
            }
        }
    }

    #[test]
    fn scalar_rounding_is_to_nearest_even() {
        assert_eq!(bf16_bits(1.0), 0x3f80);
        // 1 + 2⁻⁸ lies halfway between 1 and 1 + 2⁻⁷: ties go to the even mantissa (1.0).
        assert_eq!(bf16_bits(1.0 + 1.0 / 256.0), 0x3f80);
        assert_eq!(bf16_bits(1.0 + 3.0 / 256.0), 0x3f82);
        assert_eq!(bf16_value(bf16_bits(-2.5)), -2.5);
    }
}
