//! [`F32x8`]: 8 environments per AVX2 register, for processors without AVX-512.
//!
//! Every method wraps one or two `std::arch` intrinsics. They are only sound where the processor
//! has AVX2 and FMA, and only fast where they are inlined into a function compiled with them: the
//! CPU backend constructs these values nowhere but inside
//! `#[target_feature(enable = "avx2,fma")]` functions that it calls after detecting both.

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::lane::Lane;
use super::lane_geometry::{Frame, Q4, V3};
use super::{approx, Real};

/// 8 `f32` lanes in a `__m256`.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct F32x8(__m256);

/// 8 lane booleans: all-ones or all-zeros words.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct M8(__m256);

/// Wraps an AVX2/FMA expression; see the module docs for why it is sound.
macro_rules! avx2 {
    ($e:expr) => {
        // SAFETY: only reached where AVX2 and FMA are present (module docs).
        unsafe { $e }
    };
}

macro_rules! binary {
    ($ty:ident, $tr:ident, $f:ident, $op:ident) => {
        impl $tr for $ty {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                $ty(avx2!($op(self.0, o.0)))
            }
        }
    };
}

binary!(F32x8, Add, add, _mm256_add_ps);
binary!(F32x8, Sub, sub, _mm256_sub_ps);
binary!(F32x8, Mul, mul, _mm256_mul_ps);
binary!(F32x8, Div, div, _mm256_div_ps);
binary!(M8, BitAnd, bitand, _mm256_and_ps);
binary!(M8, BitOr, bitor, _mm256_or_ps);

impl Not for M8 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        M8(avx2!(_mm256_xor_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))))
    }
}

impl Neg for F32x8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F32x8(avx2!(_mm256_xor_ps(self.0, _mm256_set1_ps(-0.0))))
    }
}

impl Lane for F32x8 {
    const WIDTH: usize = 8;
    type Mask = M8;
    type Vec3 = V3<Self>;
    type Quat = Q4<Self>;
    type Iso = Frame<Self>;

    #[inline(always)]
    fn splat(x: Real) -> Self {
        F32x8(avx2!(_mm256_set1_ps(x)))
    }
    #[inline(always)]
    fn load(src: &[Real]) -> Self {
        assert!(src.len() >= 8);
        F32x8(avx2!(_mm256_loadu_ps(src.as_ptr())))
    }
    #[inline(always)]
    fn store(self, dst: &mut [Real]) {
        assert!(dst.len() >= 8);
        avx2!(_mm256_storeu_ps(dst.as_mut_ptr(), self.0))
    }
    #[inline(always)]
    fn mask_from(lanes: &[bool]) -> M8 {
        let mut words = [0i32; 8];
        for (w, &b) in words.iter_mut().zip(&lanes[..8]) {
            *w = -(b as i32);
        }
        M8(avx2!(_mm256_castsi256_ps(_mm256_loadu_si256(words.as_ptr().cast()))))
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        F32x8(avx2!(_mm256_fmadd_ps(self.0, a.0, b.0)))
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        F32x8(avx2!(_mm256_fnmadd_ps(self.0, a.0, b.0)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F32x8(avx2!(_mm256_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x8(avx2!(_mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0)))
    }
    #[inline(always)]
    fn floor(self) -> Self {
        F32x8(avx2!(_mm256_floor_ps(self.0)))
    }
    #[inline(always)]
    fn round(self) -> Self {
        F32x8(avx2!(_mm256_round_ps::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0)))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        F32x8(avx2!(_mm256_min_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F32x8(avx2!(_mm256_max_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        M8(avx2!(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0)))
    }
    #[inline(always)]
    fn le(self, o: Self) -> M8 {
        M8(avx2!(_mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0)))
    }
    #[inline(always)]
    fn select(m: M8, a: Self, b: Self) -> Self {
        F32x8(avx2!(_mm256_blendv_ps(b.0, a.0, m.0)))
    }
    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        let e = avx2!(_mm256_add_epi32(_mm256_cvtps_epi32(n.0), _mm256_set1_epi32(127)));
        F32x8(avx2!(_mm256_castsi256_ps(_mm256_slli_epi32::<23>(e))))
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
