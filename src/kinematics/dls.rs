//! Damped least squares: `qd = Jᵀ (J Jᵀ + k² I)⁻¹ v`, solved by Cholesky of the small symmetric
//! positive-definite matrix (3×3 for position targets, 6×6 for poses).

use super::jacobian::Jacobian;
use crate::math::{Lane, Real, Vector3};

/// Solves `a x = b` in place for symmetric positive-definite `a` (only the lower triangle is
/// read); `b` becomes `x`. `a` is overwritten by its Cholesky factor.
#[inline(always)]
pub fn cholesky_solve<L: Lane, const M: usize>(a: &mut [[L; M]; M], b: &mut [L; M]) {
    for j in 0..M {
        let mut d = a[j][j];
        for k in 0..j {
            d = a[j][k].neg_mul_add(a[j][k], d);
        }
        let d = d.max(L::splat(Real::MIN_POSITIVE)).sqrt();
        a[j][j] = d;
        for i in j + 1..M {
            let mut s = a[i][j];
            for k in 0..j {
                s = a[i][k].neg_mul_add(a[j][k], s);
            }
            a[i][j] = s / d;
        }
    }
    for i in 0..M {
        let mut s = b[i];
        for k in 0..i {
            s = a[i][k].neg_mul_add(b[k], s);
        }
        b[i] = s / a[i][i];
    }
    for i in (0..M).rev() {
        let mut s = b[i];
        for k in i + 1..M {
            s = a[k][i].neg_mul_add(b[k], s);
        }
        b[i] = s / a[i][i];
    }
}

/// Joint velocities that move the end-effector position at velocity `v` (3×n DLS, damping `k`).
/// Writes `jac.dof` values into `qd`.
#[inline(always)]
pub fn dls_position<L: Lane>(jac: &Jacobian<L>, k: Real, v: L::Vec3, qd: &mut [L]) {
    let n = jac.dof;
    let mut a = [[L::splat(0.0); 3]; 3];
    for c in 0..n {
        let (x, y, z) = (jac.lin[c].x(), jac.lin[c].y(), jac.lin[c].z());
        a[0][0] = x.mul_add(x, a[0][0]);
        a[1][0] = y.mul_add(x, a[1][0]);
        a[1][1] = y.mul_add(y, a[1][1]);
        a[2][0] = z.mul_add(x, a[2][0]);
        a[2][1] = z.mul_add(y, a[2][1]);
        a[2][2] = z.mul_add(z, a[2][2]);
    }
    let k2 = L::splat(k * k);
    for (d, row) in a.iter_mut().enumerate() {
        row[d] = row[d] + k2;
    }
    let mut y = [v.x(), v.y(), v.z()];
    cholesky_solve(&mut a, &mut y);
    let y = L::Vec3::new(y[0], y[1], y[2]);
    for c in 0..n {
        qd[c] = jac.lin[c].dot(y);
    }
}

/// Joint velocities for end-effector twist (`v_lin`, `v_ang`) (6×n DLS, damping `k`).
#[inline(always)]
pub fn dls_pose<L: Lane>(jac: &Jacobian<L>, k: Real, v_lin: L::Vec3, v_ang: L::Vec3, qd: &mut [L]) {
    let n = jac.dof;
    let mut a = [[L::splat(0.0); 6]; 6];
    for c in 0..n {
        let (l, w) = (jac.lin[c], jac.ang[c]);
        let col = [l.x(), l.y(), l.z(), w.x(), w.y(), w.z()];
        for i in 0..6 {
            for j in 0..=i {
                a[i][j] = col[i].mul_add(col[j], a[i][j]);
            }
        }
    }
    let k2 = L::splat(k * k);
    for (d, row) in a.iter_mut().enumerate() {
        row[d] = row[d] + k2;
    }
    let mut y = [v_lin.x(), v_lin.y(), v_lin.z(), v_ang.x(), v_ang.y(), v_ang.z()];
    cholesky_solve(&mut a, &mut y);
    let (yl, ya) = (L::Vec3::new(y[0], y[1], y[2]), L::Vec3::new(y[3], y[4], y[5]));
    for c in 0..n {
        qd[c] = jac.lin[c].dot(yl) + jac.ang[c].dot(ya);
    }
}

/// Weighted DLS with a null-space velocity: `qd = W⁻¹Jᵀ(J W⁻¹ Jᵀ + k²I)⁻¹ (v − J z) + z` for
/// the `M` task rows of `jac` (3: position, 6: position and orientation), inverse column
/// weights `inv_w` and secondary velocity `z`. With unit weights and `z = 0` it is plain DLS.
#[inline(always)]
pub fn dls_weighted<L: Lane, const M: usize>(
    jac: &Jacobian<L>,
    k: Real,
    v: [L; M],
    inv_w: &[L],
    z: &[L],
    qd: &mut [L],
) {
    let n = jac.dof;
    let mut a = [[L::splat(0.0); M]; M];
    let mut y = v;
    for c in 0..n {
        let (l, w) = (jac.lin[c], jac.ang[c]);
        let full = [l.x(), l.y(), l.z(), w.x(), w.y(), w.z()];
        for i in 0..M {
            let wi = full[i] * inv_w[c];
            for j in 0..=i {
                a[i][j] = wi.mul_add(full[j], a[i][j]);
            }
            y[i] = full[i].neg_mul_add(z[c], y[i]);
        }
    }
    let k2 = L::splat(k * k);
    for (d, row) in a.iter_mut().enumerate() {
        row[d] = row[d] + k2;
    }
    cholesky_solve(&mut a, &mut y);
    for c in 0..n {
        let (l, w) = (jac.lin[c], jac.ang[c]);
        let full = [l.x(), l.y(), l.z(), w.x(), w.y(), w.z()];
        let mut s = L::splat(0.0);
        for i in 0..M {
            s = full[i].mul_add(y[i], s);
        }
        qd[c] = inv_w[c].mul_add(s, z[c]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Vec3, MAX_DOF};

    #[test]
    fn cholesky_solves_hand_computed_system() {
        // a = [[4,2,0],[2,5,1],[0,1,3]], x = [1,-1,2] → b = a x = [2, -1, 5]
        let mut a: [[Real; 3]; 3] = [[4.0, 0.0, 0.0], [2.0, 5.0, 0.0], [0.0, 1.0, 3.0]];
        let mut b: [Real; 3] = [2.0, -1.0, 5.0];
        cholesky_solve(&mut a, &mut b);
        for (got, want) in b.iter().zip([1.0, -1.0, 2.0]) {
            assert!((got - want).abs() < 1e-5, "{b:?}");
        }
    }

    fn planar_jacobian() -> Jacobian {
        // Two columns along x and y, one zero column.
        let mut j = Jacobian { lin: [Vec3::ZERO; MAX_DOF], ang: [Vec3::ZERO; MAX_DOF], dof: 3 };
        j.lin[0] = Vec3::X;
        j.lin[1] = Vec3::Y * 2.0;
        j.ang[2] = Vec3::Z;
        j
    }

    #[test]
    fn dls_position_matches_closed_form() {
        // J Jᵀ = diag(1, 4, 0); qd_0 = vx / (1 + k²), qd_1 = 2 vy / (4 + k²).
        let (k, v) = (0.1, Vec3::new(0.3, -0.2, 0.5));
        let mut qd = [0.0; 3];
        dls_position(&planar_jacobian(), k, v, &mut qd);
        assert!((qd[0] - 0.3 / 1.01).abs() < 1e-6);
        assert!((qd[1] - 2.0 * -0.2 / 4.01).abs() < 1e-6);
        assert_eq!(qd[2], 0.0);
    }

    #[test]
    fn weighted_dls_is_plain_dls_with_unit_weights_and_keeps_the_task_with_a_null_space_term() {
        let j = planar_jacobian();
        let (k, v) = (0.1, Vec3::new(0.3, -0.2, 0.5));
        let (mut plain, mut weighted) = ([0.0; 3], [0.0; 3]);
        dls_position(&j, k, v, &mut plain);
        dls_weighted::<Real, 3>(&j, k, [v.x, v.y, v.z], &[1.0; 3], &[0.0; 3], &mut weighted);
        for (a, b) in plain.iter().zip(&weighted) {
            assert!((a - b).abs() < 1e-6, "{plain:?} {weighted:?}");
        }
        // Column 2 moves nothing in position: z on it passes through whole, and the task
        // velocity J·qd is the plain one.
        dls_weighted::<Real, 3>(&j, k, [v.x, v.y, v.z], &[1.0; 3], &[0.0, 0.0, 0.7], &mut weighted);
        assert!((weighted[2] - 0.7).abs() < 1e-6 && (weighted[0] - plain[0]).abs() < 1e-6);
        // A z on column 0 is projected out up to the damping: J·qd stays ≈ v.
        dls_weighted::<Real, 3>(&j, 0.001, [v.x, v.y, v.z], &[1.0; 3], &[0.4, 0.0, 0.0], &mut weighted);
        assert!((weighted[0] - v.x).abs() < 1e-4, "{weighted:?}");
        // Halving column 1's inverse weight with a free column 2 does not change J·qd here
        // (column 1 alone moves y), but a weight on a shared direction does: two columns along x.
        let mut two = planar_jacobian();
        two.lin[2] = Vec3::X;
        dls_weighted::<Real, 3>(&two, 0.001, [0.3, 0.0, 0.0], &[0.25, 1.0, 1.0], &[0.0; 3], &mut weighted);
        // Weighted least norm: qd_0 / qd_2 = inv_w_0 / inv_w_2, and qd_0 + qd_2 = 0.3.
        assert!((weighted[0] - 0.06).abs() < 1e-4 && (weighted[2] - 0.24).abs() < 1e-4, "{weighted:?}");
    }

    #[test]
    fn dls_pose_matches_closed_form() {
        let k = 0.1;
        let mut qd = [0.0; 3];
        dls_pose(&planar_jacobian(), k, Vec3::new(0.3, -0.2, 0.0), Vec3::new(0.0, 0.0, 0.7), &mut qd);
        assert!((qd[0] - 0.3 / 1.01).abs() < 1e-6);
        assert!((qd[1] - 2.0 * -0.2 / 4.01).abs() < 1e-6);
        assert!((qd[2] - 0.7 / 1.01).abs() < 1e-6);
    }
}
