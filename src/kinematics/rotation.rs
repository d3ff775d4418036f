//! Orientation errors between unit quaternions.

use crate::math::{Quat, Real, Vec3};

/// Rotation vector (axis × angle, world frame) of the rotation taking `cur` to `target`:
/// the angular velocity that closes the error in one second. Angle in [0, π].
#[inline]
pub fn rotation_error(cur: Quat, target: Quat) -> Vec3 {
    let mut e = target * cur.conjugate();
    if e.w < 0.0 {
        e = -e;
    }
    let v = Vec3::new(e.x, e.y, e.z);
    let s = v.length();
    if s < 1e-7 {
        return v * 2.0;
    }
    v * (2.0 * s.atan2(e.w) / s)
}

/// The observation's orientation difference `cur ⊗ target⁻¹`, sign fixed so that w ≥ 0.
#[inline]
pub fn orientation_difference(cur: Quat, target: Quat) -> Quat {
    let d = cur * target.conjugate();
    if d.w < 0.0 {
        -d
    } else {
        d
    }
}

/// Rotation angle β (rad, in [0, π]) of a unit quaternion: `2·acos(|w|)`, computed as
/// `2·atan2(|v|, |w|)` to keep precision at small angles in `f32`.
#[inline]
pub fn rotation_angle(d: Quat) -> Real {
    2.0 * Vec3::new(d.x, d.y, d.z).length().atan2(d.w.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_error_is_the_axis_angle_between() {
        let cur = Quat::from_rotation_y(0.4);
        let target = Quat::from_rotation_z(0.9) * cur;
        let e = rotation_error(cur, target);
        assert!((e - Vec3::new(0.0, 0.0, 0.9)).length() < 1e-5, "{e:?}");
        // Sign of the quaternion does not matter.
        let e2 = rotation_error(-cur, target);
        assert!((e2 - e).length() < 1e-5);
    }

    #[test]
    fn angle_and_difference() {
        let cur = Quat::from_rotation_x(2.5);
        let d = orientation_difference(cur, Quat::IDENTITY);
        assert!(d.w >= 0.0);
        assert!((rotation_angle(d) - 2.5).abs() < 1e-5);
        let small = Quat::from_rotation_x(1e-3);
        assert!((rotation_angle(small) - 1e-3).abs() < 1e-7);
    }
}
