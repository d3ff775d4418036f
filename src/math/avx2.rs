//! `F32x8`: 8 environments per AVX2 register, for processors without AVX-512 (AVX2 + FMA), and
//! [`Avx2`], the token that proves the instructions and runs work on these lanes (see
//! [`super::simd`]).

use std::arch::x86_64::*;
use std::ops::{BitAnd, Neg, Not};

use super::lane::{Lane, OnLanes};
use super::lane_geometry::{Frame, Q4, V3};
use super::simd::{lane_token, simd_lane};
use super::Real;

simd_lane! {
    /// 8 `f32` lanes in a `__m256`.
    pub(super) F32x8(__m256), 8 lanes, mask M8;
    add _mm256_add_ps, sub _mm256_sub_ps, mul _mm256_mul_ps, div _mm256_div_ps, set1 _mm256_set1_ps,
    loadu _mm256_loadu_ps, storeu _mm256_storeu_ps, fmadd _mm256_fmadd_ps, fnmadd _mm256_fnmadd_ps,
    sqrt _mm256_sqrt_ps, min _mm256_min_ps, max _mm256_max_ps;

    #[inline(always)]
    fn mask_from(lanes: &[bool]) -> M8 {
        let mut words = [0i32; 8];
        for (w, &b) in words.iter_mut().zip(&lanes[..8]) {
            *w = -(b as i32);
        }
        M8(unsafe { _mm256_castsi256_ps(_mm256_loadu_si256(words.as_ptr().cast())) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x8(unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0) })
    }
    #[inline(always)]
    fn floor(self) -> Self {
        F32x8(unsafe { _mm256_floor_ps(self.0) })
    }
    #[inline(always)]
    fn round(self) -> Self {
        F32x8(unsafe { _mm256_round_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        M8(unsafe { _mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn le(self, o: Self) -> M8 {
        M8(unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        F32x8(unsafe { _mm256_blendv_ps(b.0, a.0, m.0) })
    }
    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        let e = unsafe { _mm256_add_epi32(_mm256_cvtps_epi32(n.0), _mm256_set1_epi32(127)) };
        F32x8(unsafe { _mm256_castsi256_ps(_mm256_slli_epi32::<23>(e)) })
    }
}

/// 8 lane booleans: all-ones or all-zeros words.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct M8(__m256);

impl BitAnd for M8 {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        M8(unsafe { _mm256_and_ps(self.0, o.0) })
    }
}

impl Not for M8 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        M8(unsafe { _mm256_xor_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(-1))) })
    }
}

impl Neg for F32x8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F32x8(unsafe { _mm256_xor_ps(self.0, _mm256_set1_ps(-0.0)) })
    }
}

lane_token! {
    /// Proof that this processor has AVX2 and FMA: only [`Avx2::detect`] makes one.
    Avx2 runs F32x8 with "avx2,fma" where avx2_fma
}
