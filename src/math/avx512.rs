//! `F32x16`: 16 environments per AVX-512 register (AVX-512F), and [`Avx512`], the token that
//! proves the instructions and runs work on these lanes (see [`super::simd`]).

use std::arch::x86_64::*;
use std::ops::Neg;

use super::lane::{Lane, OnLanes};
use super::lane_geometry::{Frame, Q4, V3};
use super::simd::{lane_token, simd_lane};
use super::Real;

simd_lane! {
    /// 16 `f32` lanes in a `__m512`; masks are one bit per lane.
    pub(super) F32x16(__m512), 16 lanes, mask u16;
    add _mm512_add_ps, sub _mm512_sub_ps, mul _mm512_mul_ps, div _mm512_div_ps, set1 _mm512_set1_ps,
    loadu _mm512_loadu_ps, storeu _mm512_storeu_ps, fmadd _mm512_fmadd_ps, fnmadd _mm512_fnmadd_ps,
    sqrt _mm512_sqrt_ps, min _mm512_min_ps, max _mm512_max_ps;

    #[inline(always)]
    fn mask_from(lanes: &[bool]) -> u16 {
        let mut m = 0;
        for (i, &b) in lanes[..16].iter().enumerate() {
            m |= (b as u16) << i;
        }
        m
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x16(unsafe { _mm512_abs_ps(self.0) })
    }
    #[inline(always)]
    fn floor(self) -> Self {
        F32x16(unsafe { _mm512_roundscale_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0) })
    }
    #[inline(always)]
    fn round(self) -> Self {
        F32x16(unsafe { _mm512_roundscale_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> u16 {
        unsafe { _mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn le(self, o: Self) -> u16 {
        unsafe { _mm512_cmp_ps_mask::<_CMP_LE_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn select(m: u16, a: Self, b: Self) -> Self {
        F32x16(unsafe { _mm512_mask_blend_ps(m, b.0, a.0) })
    }
    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        let e = unsafe { _mm512_add_epi32(_mm512_cvtps_epi32(n.0), _mm512_set1_epi32(127)) };
        F32x16(unsafe { _mm512_castsi512_ps(_mm512_slli_epi32::<23>(e)) })
    }
}

impl Neg for F32x16 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let sign = unsafe { _mm512_set1_epi32(i32::MIN) };
        F32x16(unsafe { _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(self.0), sign)) })
    }
}

lane_token! {
    /// Proof that this processor has AVX-512F: only [`Avx512::detect`] makes one.
    Avx512 runs F32x16 with "avx512f" where avx512f
}
