//! Orientation errors between unit quaternions.

use crate::math::{Lane, Quaternion, Vector3};

/// `q` or `−q`, whichever has w ≥ 0 (the same rotation).
#[inline(always)]
fn with_nonnegative_w<Q: Quaternion>(q: Q) -> Q {
    let c = Q::Lane::splat;
    let sign = Q::Lane::select(q.w().lt(c(0.0)), c(-1.0), c(1.0));
    Q::from_xyzw(q.x() * sign, q.y() * sign, q.z() * sign, q.w() * sign)
}

/// Rotation vector (axis × angle, world frame) of the rotation taking `cur` to `target`:
/// the angular velocity that closes the error in one second. Angle in [0, π].
#[inline(always)]
pub fn rotation_error<Q: Quaternion>(cur: Q, target: Q) -> Q::Vec3 {
    let e = with_nonnegative_w(target * cur.conjugate());
    let v = e.xyz();
    let s = v.length();
    let two = Q::Lane::splat(2.0);
    // Below 1e-7 the angle is 2·s to f32 precision and atan2/s would lose it.
    v * Q::Lane::select(s.lt(Q::Lane::splat(1e-7)), two, two * s.atan2(e.w()) / s)
}

/// The observation's orientation difference `cur ⊗ target⁻¹`, sign fixed so that w ≥ 0.
#[inline(always)]
pub fn orientation_difference<Q: Quaternion>(cur: Q, target: Q) -> Q {
    with_nonnegative_w(cur * target.conjugate())
}

/// Rotation angle β (rad, in [0, π]) of a unit quaternion: `2·acos(|w|)`, computed as
/// `2·atan2(|v|, |w|)` to keep precision at small angles in `f32`.
#[inline(always)]
pub fn rotation_angle<Q: Quaternion>(d: Q) -> Q::Lane {
    Q::Lane::splat(2.0) * d.xyz().length().atan2(d.w().abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Quat, Vec3};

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
