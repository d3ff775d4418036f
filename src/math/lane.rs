//! The lane abstraction: one quantity of `WIDTH` environments, processed by each instruction.
//!
//! The struct-of-arrays state (`x[k · n_envs + env]`) already places one quantity of neighbouring
//! environments in neighbouring words, so a SIMD register loads 8 or 16 environments at once and
//! the per-environment functions run unchanged on all of them. Every such function is written
//! once, generic over `L: Lane`:
//!
//! - `f32` is one environment with glam's vector types and std's `sin_cos`/`exp`/`atan2`: the
//!   reference, and the same arithmetic as before lanes existed (bit for bit);
//! - AVX-512's `F32x16` and AVX2's `F32x8` (private to `math`, run through the tokens
//!   `avx512::Avx512` and `avx2::Avx2`) are 16 and 8 environments, with fused
//!   multiply-adds and the polynomial approximations of [`super::approx`]; they agree with the
//!   reference to f32 rounding (the parity tests in `tests/env_simd.rs` state the tolerance).
//!
//! Lane-generic functions are `#[inline(always)]` and take no closures: the SIMD instantiations
//! must be compiled inside the `#[target_feature]` function that dispatches to them (the
//! tokens' `run`); a function left out of line (a closure is one, unless inlined) is
//! compiled for the baseline target and calls every intrinsic it uses.

use std::fmt::Debug;
use std::ops::{Add, BitAnd, Div, Mul, Neg, Not, Sub};

use super::geometry::{Quaternion, Transform, Vector3};
use super::{approx, Real};

/// Work written once for any lane type: the CPU backend's per-block functions. `f32` runs it
/// anywhere; the SIMD lane types run it only through their instruction set's token
/// (`avx2::Avx2::run`, `avx512::Avx512::run`).
pub trait OnLanes {
    /// Does the work starting at environment `e0`, on lanes `L`.
    ///
    /// # Safety
    /// What the implementor documents.
    unsafe fn on<L: Lane>(&self, e0: usize);
}

/// Most environments one lane value holds (the widest implementation).
pub const MAX_LANES: usize = 16;

/// `WIDTH` environments' values of one `f32` quantity.
pub trait Lane:
    Copy + Debug + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// Environments per value (≤ [`MAX_LANES`]).
    const WIDTH: usize;
    /// One boolean per environment.
    type Mask: Copy + BitAnd<Output = Self::Mask> + Not<Output = Self::Mask>;
    /// A 3-vector whose components are lanes.
    type Vec3: Vector3<Lane = Self>;
    /// A quaternion whose components are lanes.
    type Quat: Quaternion<Lane = Self, Vec3 = Self::Vec3>;
    /// A rigid transform whose components are lanes.
    type Iso: Transform<Lane = Self, Vec3 = Self::Vec3>;

    /// `x` in every lane.
    fn splat(x: Real) -> Self;
    /// Lanes from `src[..WIDTH]`.
    fn load(src: &[Real]) -> Self;
    /// Writes the lanes into `dst[..WIDTH]`.
    fn store(self, dst: &mut [Real]);
    /// A mask from `lanes[..WIDTH]`.
    fn mask_from(lanes: &[bool]) -> Self::Mask;

    /// `self · a + b`: fused where the lanes have FMA; unfused for `f32`, whose rounding is the
    /// reference.
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `b − self · a`, fused like [`Lane::mul_add`].
    fn neg_mul_add(self, a: Self, b: Self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Largest integer ≤ self.
    fn floor(self) -> Self;
    /// Nearest integer, ties to even.
    fn round(self) -> Self;
    /// Lane-wise minimum.
    fn min(self, o: Self) -> Self;
    /// Lane-wise maximum.
    fn max(self, o: Self) -> Self;
    /// `self` limited to `[lo, hi]`.
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self ≤ o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `a` where `m` holds, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `2^n` for integer-valued `n` in [−127, 128] (−127 gives 0, 128 gives ∞).
    fn pow2i(n: Self) -> Self;

    /// Sine and cosine ([`approx::sin_cos`] unless the lane type has its own).
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        approx::sin_cos(self)
    }
    /// `e^self` ([`approx::exp`] unless the lane type has its own).
    #[inline(always)]
    fn exp(self) -> Self {
        approx::exp(self)
    }
    /// Four-quadrant arctangent of `self / x` ([`approx::atan2`] unless the lane type has its
    /// own).
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        approx::atan2(self, x)
    }
}
