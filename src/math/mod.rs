//! Scalar, vector and lane types used everywhere, named once.
//!
//! The hot loop runs in `f32` on both backends (WGSL has no `f64` in the baseline), so the batched
//! state, kinematics and rewards use [`Real`]. URDF parsing and chain construction stay in `f64`
//! and round once when the flat chain is built.
//!
//! The per-environment functions of [`crate::kinematics`] and [`crate::env`] are generic over a
//! [`Lane`]: `f32` (one environment, glam's vector types: the reference) or a SIMD type holding
//! one quantity of 8 or 16 environments (AVX2's `F32x8`, AVX-512's `F32x16`, run through the
//! tokens `avx2::Avx2` and `avx512::Avx512`), so the CPU backend runs the same code path at the
//! processor's vector width.

pub mod approx;
// Their lane types are private to `math`; outside it, work runs on them only through the
// instruction set's token (`Avx2`, `Avx512`), which detection alone makes.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx512;
pub mod geometry;
pub mod lane;
pub mod lane_geometry;
mod scalar;
#[cfg(target_arch = "x86_64")]
mod simd;

pub use geometry::{Quaternion, Transform, Vector3};
pub use lane::Lane;

/// The scalar of the batched hot loop (CPU and GPU).
pub type Real = f32;
/// A 3-vector of [`Real`] (SIMD-aligned on the CPU).
pub type Vec3 = glam::Vec3A;
/// A 3×3 rotation matrix of [`Real`].
pub type Mat3 = glam::Mat3A;
/// A unit quaternion of [`Real`], stored (x, y, z, w) by glam; printed (w, x, y, z) by the CLI.
pub type Quat = glam::Quat;
/// A rigid transform (rotation + translation) of [`Real`].
pub type Iso = glam::Affine3A;

/// Largest number of movable joints on a chain. Fixed so that per-environment scratch arrays live
/// on the stack (CPU) and in registers/private memory (GPU).
pub const MAX_DOF: usize = 12;

/// π as [`Real`].
pub const PI: Real = std::f32::consts::PI;

/// Wraps an angle into [-π, π) (lane-wise).
#[inline(always)]
pub fn wrap_angle<L: Lane>(a: L) -> L {
    let two_pi = L::splat(2.0 * PI);
    a - two_pi * ((a + L::splat(PI)) / two_pi).floor()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_maps_into_range() {
        for &(a, want) in &[(0.0, 0.0), (PI + 0.5, -PI + 0.5), (-PI - 0.5, PI - 0.5), (7.0, 7.0 - 2.0 * PI)] {
            let w = wrap_angle(a);
            assert!((w - want).abs() < 1e-5, "wrap({a}) = {w}, want {want}");
            assert!((-PI..PI).contains(&w));
        }
    }
}
