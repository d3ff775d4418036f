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

/// The thesis author's orientation error: roll, pitch and yaw (KDL's `Rotation::GetRPY`, `R =
/// Rz(yaw)·Ry(pitch)·Rx(roll)`) of the same world-frame rotation `target ⊗ cur⁻¹`, used as the
/// angular velocity. It equals the rotation vector to first order and parts from it for large
/// errors. KDL's gimbal-lock branch (|pitch| within 1e-12 of π/2) is below `f32` resolution and
/// left out.
#[inline(always)]
pub fn rpy_error<Q: Quaternion>(cur: Q, target: Q) -> Q::Vec3 {
    type V<Q> = <Q as Quaternion>::Vec3;
    let e = target * cur.conjugate();
    let (x, y, z, w) = (e.x(), e.y(), e.z(), e.w());
    let (one, two) = (Q::Lane::splat(1.0), Q::Lane::splat(2.0));
    let r00 = one - two * (y * y + z * z);
    let r10 = two * (x * y + w * z);
    let r20 = two * (x * z - w * y);
    let r21 = two * (y * z + w * x);
    let r22 = one - two * (x * x + y * y);
    let pitch = (-r20).atan2((r00 * r00 + r10 * r10).sqrt());
    <V<Q> as Vector3>::new(r21.atan2(r22), pitch, r10.atan2(r00))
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

    /// Hand-computed: a rotation about one axis is that angle in its RPY slot; small errors
    /// agree with the rotation vector; a composed rotation gives back its roll, pitch and yaw.
    #[test]
    fn rpy_error_is_kdls_roll_pitch_yaw_of_the_error() {
        let cur = Quat::from_rotation_y(0.4);
        let e = rpy_error(cur, Quat::from_rotation_z(0.9) * cur);
        assert!((e - Vec3::new(0.0, 0.0, 0.9)).length() < 1e-5, "{e:?}");
        let small = Quat::from_rotation_x(0.01) * Quat::from_rotation_y(-0.02) * cur;
        assert!((rpy_error(cur, small) - rotation_error(cur, small)).length() < 5e-4);
        let (roll, pitch, yaw) = (0.3f32, -0.5, 1.2);
        let r = Quat::from_rotation_z(yaw) * Quat::from_rotation_y(pitch) * Quat::from_rotation_x(roll);
        let e = rpy_error(Quat::IDENTITY, r);
        assert!((e - Vec3::new(roll, pitch, yaw)).length() < 1e-5, "{e:?}");
        assert!((rpy_error(-cur, r * cur) - e).length() < 1e-5, "the sign of a quaternion does not matter");
        assert!((rotation_error(Quat::IDENTITY, r) - e).length() > 0.1, "large errors part from the rotation vector");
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
