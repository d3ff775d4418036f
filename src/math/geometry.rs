//! The vector, quaternion and rigid-transform operations the kinematics needs, as traits over the
//! lane type, implemented here by glam's types for `f32` lanes (the reference) and by
//! [`super::lane_geometry`] for SIMD lanes.

use std::fmt::Debug;
use std::ops::{Add, Mul, Neg, Sub};

use super::lane::Lane;
use super::{Iso, Mat3, Quat, Real, Vec3};

/// The component accessors of an implementation whose type has public component fields:
/// `fn x(self) -> Lane { self.x }` and so on.
macro_rules! components {
    ($lane:ty; $($c:ident),+) => {
        $(
            #[inline(always)]
            fn $c(self) -> $lane {
                self.$c
            }
        )+
    };
}
pub(super) use components;

/// A 3-vector of lanes.
pub trait Vector3:
    Copy + Debug + Add<Output = Self> + Sub<Output = Self> + Neg<Output = Self> + Mul<Self::Lane, Output = Self>
{
    /// The component type.
    type Lane: Lane;
    /// The vector (x, y, z).
    fn new(x: Self::Lane, y: Self::Lane, z: Self::Lane) -> Self;
    /// x component.
    fn x(self) -> Self::Lane;
    /// y component.
    fn y(self) -> Self::Lane;
    /// z component.
    fn z(self) -> Self::Lane;
    /// `self · s + b`, fused where the lanes have FMA.
    fn mul_add(self, s: Self::Lane, b: Self) -> Self;
    /// Dot product.
    fn dot(self, o: Self) -> Self::Lane;
    /// Cross product.
    fn cross(self, o: Self) -> Self;
    /// Euclidean length.
    fn length(self) -> Self::Lane;
    /// The zero vector.
    #[inline(always)]
    fn zero() -> Self {
        let z = Self::Lane::splat(0.0);
        Self::new(z, z, z)
    }
}

/// A quaternion of lanes, Hamilton convention (glam's).
pub trait Quaternion: Copy + Debug + Mul<Output = Self> {
    /// The component type.
    type Lane: Lane;
    /// The matching 3-vector.
    type Vec3: Vector3<Lane = Self::Lane>;
    /// The quaternion (x, y, z, w).
    fn from_xyzw(x: Self::Lane, y: Self::Lane, z: Self::Lane, w: Self::Lane) -> Self;
    /// The rotation whose matrix has these columns (orthonormal).
    fn from_rotation_axes(x: Self::Vec3, y: Self::Vec3, z: Self::Vec3) -> Self;
    /// x component.
    fn x(self) -> Self::Lane;
    /// y component.
    fn y(self) -> Self::Lane;
    /// z component.
    fn z(self) -> Self::Lane;
    /// w (scalar) component.
    fn w(self) -> Self::Lane;
    /// The conjugate (inverse of a unit quaternion).
    fn conjugate(self) -> Self;
    /// Scaled to unit length.
    fn normalize(self) -> Self;
    /// The vector part (x, y, z).
    #[inline(always)]
    fn xyz(self) -> Self::Vec3 {
        Self::Vec3::new(self.x(), self.y(), self.z())
    }
}

/// A rigid transform of lanes: rotation columns and translation.
pub trait Transform: Copy + Debug {
    /// The component type.
    type Lane: Lane;
    /// The matching 3-vector.
    type Vec3: Vector3<Lane = Self::Lane>;
    /// The identity.
    fn identity() -> Self;
    /// `self ∘ fixed`: a fixed transform shared by every lane applied after (inside) `self`.
    fn then(self, fixed: &Iso) -> Self;
    /// Rotation columns (the frame's x, y, z axes).
    fn axes(self) -> [Self::Vec3; 3];
    /// Replaces the rotation columns.
    fn set_axes(&mut self, axes: [Self::Vec3; 3]);
    /// Translation.
    fn translation(self) -> Self::Vec3;
    /// Replaces the translation.
    fn set_translation(&mut self, t: Self::Vec3);
}

impl Vector3 for Vec3 {
    type Lane = Real;
    #[inline(always)]
    fn new(x: Real, y: Real, z: Real) -> Self {
        Vec3::new(x, y, z)
    }
    components!(Real; x, y, z);
    #[inline(always)]
    fn mul_add(self, s: Real, b: Self) -> Self {
        self * s + b
    }
    #[inline(always)]
    fn dot(self, o: Self) -> Real {
        Vec3::dot(self, o)
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        Vec3::cross(self, o)
    }
    #[inline(always)]
    fn length(self) -> Real {
        Vec3::length(self)
    }
}

impl Quaternion for Quat {
    type Lane = Real;
    type Vec3 = Vec3;
    #[inline(always)]
    fn from_xyzw(x: Real, y: Real, z: Real, w: Real) -> Self {
        Quat::from_xyzw(x, y, z, w)
    }
    #[inline(always)]
    fn from_rotation_axes(x: Vec3, y: Vec3, z: Vec3) -> Self {
        Quat::from_mat3a(&Mat3::from_cols(x, y, z))
    }
    components!(Real; x, y, z, w);
    #[inline(always)]
    fn conjugate(self) -> Self {
        Quat::conjugate(self)
    }
    #[inline(always)]
    fn normalize(self) -> Self {
        Quat::normalize(self)
    }
}

impl Transform for Iso {
    type Lane = Real;
    type Vec3 = Vec3;
    #[inline(always)]
    fn identity() -> Self {
        Iso::IDENTITY
    }
    #[inline(always)]
    fn then(self, fixed: &Iso) -> Self {
        self * *fixed
    }
    #[inline(always)]
    fn axes(self) -> [Vec3; 3] {
        [self.matrix3.x_axis, self.matrix3.y_axis, self.matrix3.z_axis]
    }
    #[inline(always)]
    fn set_axes(&mut self, [x, y, z]: [Vec3; 3]) {
        self.matrix3 = Mat3::from_cols(x, y, z);
    }
    #[inline(always)]
    fn translation(self) -> Vec3 {
        self.translation
    }
    #[inline(always)]
    fn set_translation(&mut self, t: Vec3) {
        self.translation = t;
    }
}
