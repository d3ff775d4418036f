//! The bf16 product on AVX-512 BF16 (`vdpbf16ps`: 16 fp32 lanes, each adding the dot product of
//! one pair of bf16 values): the kernel for processors without AMX tiles. Eight rows × 32
//! columns of the output stay in sixteen registers while the inner dimension streams.

use std::arch::x86_64::*;

/// Rows of the output per register block.
const ROWS: usize = 8;

/// `c = a · b` (or `c += a · b` with `accumulate`) for `c` `(mp × np, fp32)` with row stride
/// `ldc`, `a` `(mp × kp bf16, row-major)`, `b` `(kp/2 × 2·np bf16, pair-interleaved)`.
///
/// # Safety
/// The processor must support AVX-512 F and BF16; `mp` and `np` must be multiples of 32, `kp` of
/// 2, `ldc ≥ np`, the slices at least `mp·kp` and `kp·np` long and `c` valid for `mp` rows of
/// stride `ldc`.
#[target_feature(enable = "avx512f,avx512bf16")]
#[allow(clippy::too_many_arguments)]
pub unsafe fn multiply(
    a: &[u16],
    b: &[u16],
    c: *mut f32,
    ldc: usize,
    accumulate: bool,
    mp: usize,
    np: usize,
    kp: usize,
) {
    assert!(mp.is_multiple_of(32) && np.is_multiple_of(32) && kp.is_multiple_of(2) && ldc >= np);
    assert!(a.len() >= mp * kp && b.len() >= kp * np);
    let row_b = 2 * np;
    for m0 in (0..mp).step_by(ROWS) {
        for n0 in (0..np).step_by(32) {
            let mut acc = [[_mm512_setzero_ps(); 2]; ROWS];
            if accumulate {
                for (r, acc) in acc.iter_mut().enumerate() {
                    let out = c.add((m0 + r) * ldc + n0);
                    *acc = [_mm512_loadu_ps(out), _mm512_loadu_ps(out.add(16))];
                }
            }
            for j in 0..kp / 2 {
                let bp = b.as_ptr().add(j * row_b + 2 * n0);
                let b0 = std::mem::transmute::<__m512i, __m512bh>(_mm512_loadu_si512(bp.cast()));
                let b1 = std::mem::transmute::<__m512i, __m512bh>(_mm512_loadu_si512(bp.add(32).cast()));
                for (r, acc) in acc.iter_mut().enumerate() {
                    let pair = a.as_ptr().add((m0 + r) * kp + 2 * j).cast::<i32>().read_unaligned();
                    let av = std::mem::transmute::<__m512i, __m512bh>(_mm512_set1_epi32(pair));
                    acc[0] = _mm512_dpbf16_ps(acc[0], av, b0);
                    acc[1] = _mm512_dpbf16_ps(acc[1], av, b1);
                }
            }
            for (r, acc) in acc.iter().enumerate() {
                let out = c.add((m0 + r) * ldc + n0);
                _mm512_storeu_ps(out, acc[0]);
                _mm512_storeu_ps(out.add(16), acc[1]);
            }
        }
    }
}
