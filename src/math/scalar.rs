//! `f32` as a lane of one environment: the reference. Every operation is the plain `f32` (or
//! glam) operation the per-environment functions used before they were generic, so the scalar
//! instantiation computes exactly what it always did.

use super::lane::Lane;
use super::{Iso, Quat, Real, Vec3};

impl Lane for Real {
    const WIDTH: usize = 1;
    type Mask = bool;
    type Vec3 = Vec3;
    type Quat = Quat;
    type Iso = Iso;

    #[inline(always)]
    fn splat(x: Real) -> Self {
        x
    }
    #[inline(always)]
    fn load(src: &[Real]) -> Self {
        src[0]
    }
    #[inline(always)]
    fn store(self, dst: &mut [Real]) {
        dst[0] = self;
    }
    #[inline(always)]
    fn mask_from(lanes: &[bool]) -> bool {
        lanes[0]
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self, b: Self) -> Self {
        b - self * a
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Real::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Real::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        Real::floor(self)
    }
    #[inline(always)]
    fn round(self) -> Self {
        Real::round_ties_even(self)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Real::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Real::max(self, o)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        Real::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn pow2i(n: Self) -> Self {
        Real::from_bits(((n as i32 + 127) as u32) << 23)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        Real::sin_cos(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        Real::exp(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        Real::atan2(self, x)
    }
}
