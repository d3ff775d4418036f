//! [`F32x16`]: 16 environments per AVX-512 register.
//!
//! Every method wraps one or two `std::arch` intrinsics. They are only sound where the processor
//! has AVX-512F, and only fast where they are inlined into a function compiled with it: the CPU
//! backend constructs these values nowhere but inside `#[target_feature(enable = "avx512f")]`
//! functions that it calls after `is_x86_feature_detected!("avx512f")`.

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::lane::Lane;
use super::lane_geometry::{Frame, Q4, V3};
use super::{approx, Real};

/// 16 `f32` lanes in a `__m512`.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct F32x16(__m512);

/// Wraps an AVX-512F expression; see the module docs for why it is sound.
macro_rules! avx512 {
    ($e:expr) => {
        // SAFETY: only reached where AVX-512F is present (module docs).
        unsafe { $e }
    };
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:ident) => {
        impl $tr for F32x16 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                F32x16(avx512!($op(self.0, o.0)))
            }
        }
    };
}

binary!(Add, add, _mm512_add_ps);
binary!(Sub, sub, _mm512_sub_ps);
binary!(Mul, mul, _mm512_mul_ps);
binary!(Div, div, _mm512_div_ps);

impl Neg for F32x16 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F32x16(avx512!(_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(self.0), _mm512_set1_epi32(i32::MIN)))))
    }
}

impl Lane for F32x16 {
    const WIDTH: usize = 16;
    /// One bit per lane.
    type Mask = u16;
    type Vec3 = V3<Self>;
    type Quat = Q4<Self>;
    type Iso = Frame<Self>;

    #[inline(always)]
    fn splat(x: Real) -> Self {
        F32x16(avx512!(_mm512_set1_ps(x)))
    }
    #[inline(always)]
    fn load(src: &[Real]) -> Self {
        assert!(src.len() >= 16);
        F32x16(avx512!(_mm512_loadu_ps(src.as_ptr())))
    }
    #[inline(always)]
    fn store(self, dst: &mut [Real]) {
        assert!(dst.len() >= 16);
        avx512!(_mm512_storeu_ps(dst.as_mut_ptr(), self.0))
    }
    #[inline(always)]
    fn mask_from(lanes: &[bool]) -> u16 {
        let mut m = 0;
        for (i, &b) in lanes[..16].iter().enumerate() {
            m |= (b as u16) << i;
        }
        m
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        F32x16(avx512!(_mm512_fmadd_ps(self.0, a.0, b.0)))
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        F32x16(avx512!(_mm512_fnmadd_ps(self.0, a.0, b.0)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F32x16(avx512!(_mm512_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x16(avx512!(_mm512_abs_ps(self.0)))
    }
    #[inline(always)]
    fn floor(self) -> Self {
        F32x16(avx512!(_mm512_roundscale_ps::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0)))
    }
    #[inline(always)]
    fn round(self) -> Self {
        F32x16(avx512!(_mm512_roundscale_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0)))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        F32x16(avx512!(_mm512_min_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F32x16(avx512!(_mm512_max_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> u16 {
        avx512!(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, o.0))
    }
    #[inline(always)]
    fn le(self, o: Self) -> u16 {
        avx512!(_mm512_cmp_ps_mask::<_CMP_LE_OQ>(self.0, o.0))
    }
    #[inline(always)]
    fn select(m: u16, a: Self, b: Self) -> Self {
        F32x16(avx512!(_mm512_mask_blend_ps(m, b.0, a.0)))
    }
    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        let e = avx512!(_mm512_add_epi32(_mm512_cvtps_epi32(n.0), _mm512_set1_epi32(127)));
        F32x16(avx512!(_mm512_castsi512_ps(_mm512_slli_epi32::<23>(e))))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        approx::sin_cos(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        approx::exp(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        approx::atan2(self, x)
    }
}
