//! 3-vectors, quaternions and rigid transforms whose components are SIMD lanes (one value per
//! environment in each component), with fused multiply-adds where the formula allows.
//!
//! The formulas are glam's, so the SIMD path agrees with the `f32` reference to rounding.

use std::ops::{Add, Mul, Neg, Sub};

use super::geometry::{components, Quaternion, Transform, Vector3};
use super::lane::Lane;
use super::Iso;

/// A 3-vector of lanes.
#[derive(Clone, Copy, Debug)]
pub struct V3<L> {
    /// x component.
    pub x: L,
    /// y component.
    pub y: L,
    /// z component.
    pub z: L,
}

impl<L: Lane> Add for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<L: Lane> Sub for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<L: Lane> Neg for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        V3 { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl<L: Lane> Mul<L> for V3<L> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: L) -> Self {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

impl<L: Lane<Vec3 = V3<L>>> Vector3 for V3<L> {
    type Lane = L;
    #[inline(always)]
    fn new(x: L, y: L, z: L) -> Self {
        V3 { x, y, z }
    }
    components!(L; x, y, z);
    #[inline(always)]
    fn mul_add(self, s: L, b: Self) -> Self {
        V3 { x: self.x.mul_add(s, b.x), y: self.y.mul_add(s, b.y), z: self.z.mul_add(s, b.z) }
    }
    #[inline(always)]
    fn dot(self, o: Self) -> L {
        self.z.mul_add(o.z, self.y.mul_add(o.y, self.x * o.x))
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        V3 {
            x: self.y.mul_add(o.z, -(self.z * o.y)),
            y: self.z.mul_add(o.x, -(self.x * o.z)),
            z: self.x.mul_add(o.y, -(self.y * o.x)),
        }
    }
    #[inline(always)]
    fn length(self) -> L {
        self.dot(self).sqrt()
    }
}

/// A quaternion of lanes (x, y, z, w).
#[derive(Clone, Copy, Debug)]
pub struct Q4<L> {
    /// x component.
    pub x: L,
    /// y component.
    pub y: L,
    /// z component.
    pub z: L,
    /// w (scalar) component.
    pub w: L,
}

impl<L: Lane> Mul for Q4<L> {
    type Output = Self;
    /// The Hamilton product `self ⊗ o`.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let (a, b) = (self, o);
        Q4 {
            x: a.w.mul_add(b.x, a.x.mul_add(b.w, a.y.mul_add(b.z, -(a.z * b.y)))),
            y: a.w.mul_add(b.y, a.y.mul_add(b.w, a.z.mul_add(b.x, -(a.x * b.z)))),
            z: a.w.mul_add(b.z, a.z.mul_add(b.w, a.x.mul_add(b.y, -(a.y * b.x)))),
            w: a.w.mul_add(b.w, -a.x.mul_add(b.x, a.y.mul_add(b.y, a.z * b.z))),
        }
    }
}

impl<L: Lane<Vec3 = V3<L>>> Quaternion for Q4<L> {
    type Lane = L;
    type Vec3 = V3<L>;
    #[inline(always)]
    fn from_xyzw(x: L, y: L, z: L, w: L) -> Self {
        Q4 { x, y, z, w }
    }
    /// glam's `from_rotation_axes` (DirectXMath's): the largest of x², y², z², w² is found from the
    /// diagonal, and the other components from off-diagonal sums; each lane selects its case.
    #[inline(always)]
    fn from_rotation_axes(x: V3<L>, y: V3<L>, z: V3<L>) -> Self {
        let (m00, m01, m02) = (x.x, x.y, x.z);
        let (m10, m11, m12) = (y.x, y.y, y.z);
        let (m20, m21, m22) = (z.x, z.y, z.z);
        let (zero, one) = (L::splat(0.0), L::splat(1.0));
        let (dif10, sum10) = (m11 - m00, m11 + m00);
        let (omm22, opm22) = (one - m22, one + m22);
        let xy = m22.le(zero);
        let case_x = xy & dif10.le(zero);
        let case_y = xy & !dif10.le(zero);
        let case_z = !xy & sum10.le(zero);
        let cases = [case_x, case_y, case_z];
        let four = pick(cases, [omm22 - dif10, omm22 + dif10, opm22 - sum10, opm22 + sum10]);
        let inv = L::splat(0.5) / four.sqrt();
        let (p01, p02, p12) = (m01 + m10, m02 + m20, m12 + m21);
        let (d12, d20, d01) = (m12 - m21, m20 - m02, m01 - m10);
        Q4 {
            x: pick(cases, [four, p01, p02, d12]) * inv,
            y: pick(cases, [p01, four, p12, d20]) * inv,
            z: pick(cases, [p02, p12, four, d01]) * inv,
            w: pick(cases, [d12, d20, d01, four]) * inv,
        }
    }
    components!(L; x, y, z, w);
    #[inline(always)]
    fn conjugate(self) -> Self {
        Q4 { x: -self.x, y: -self.y, z: -self.z, w: self.w }
    }
    #[inline(always)]
    fn normalize(self) -> Self {
        let s = self;
        let inv = L::splat(1.0) / s.w.mul_add(s.w, s.z.mul_add(s.z, s.y.mul_add(s.y, s.x * s.x))).sqrt();
        Q4 { x: s.x * inv, y: s.y * inv, z: s.z * inv, w: s.w * inv }
    }
}

/// `v[i]` for the first case `i` whose mask holds, else `v[3]`.
#[inline(always)]
fn pick<L: Lane>(cases: [L::Mask; 3], v: [L; 4]) -> L {
    L::select(cases[0], v[0], L::select(cases[1], v[1], L::select(cases[2], v[2], v[3])))
}

/// A rigid transform of lanes: rotation columns and translation.
#[derive(Clone, Copy, Debug)]
pub struct Frame<L> {
    /// Rotation columns (x, y, z axes of the frame).
    pub axes: [V3<L>; 3],
    /// Translation.
    pub translation: V3<L>,
}

/// `m · (c.x, c.y, c.z) + b` for a matrix of lane columns `m` and a vector `c` shared by all lanes.
#[inline(always)]
fn combine<L: Lane<Vec3 = V3<L>>>(m: &[V3<L>; 3], c: glam::Vec3A, b: V3<L>) -> V3<L> {
    m[2].mul_add(L::splat(c.z), m[1].mul_add(L::splat(c.y), m[0].mul_add(L::splat(c.x), b)))
}

impl<L: Lane<Vec3 = V3<L>>> Transform for Frame<L> {
    type Lane = L;
    type Vec3 = V3<L>;
    #[inline(always)]
    fn identity() -> Self {
        let (o, l) = (L::splat(0.0), L::splat(1.0));
        Frame { axes: [V3::new(l, o, o), V3::new(o, l, o), V3::new(o, o, l)], translation: V3::zero() }
    }
    #[inline(always)]
    fn then(self, fixed: &Iso) -> Self {
        let m = &fixed.matrix3;
        let zero = V3::zero();
        Frame {
            axes: [
                combine(&self.axes, m.x_axis, zero),
                combine(&self.axes, m.y_axis, zero),
                combine(&self.axes, m.z_axis, zero),
            ],
            translation: combine(&self.axes, fixed.translation, self.translation),
        }
    }
    #[inline(always)]
    fn axes(self) -> [V3<L>; 3] {
        self.axes
    }
    #[inline(always)]
    fn set_axes(&mut self, axes: [V3<L>; 3]) {
        self.axes = axes;
    }
    #[inline(always)]
    fn translation(self) -> V3<L> {
        self.translation
    }
    #[inline(always)]
    fn set_translation(&mut self, t: V3<L>) {
        self.translation = t;
    }
}
