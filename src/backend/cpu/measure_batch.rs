//! FK → Jacobian → DLS alone for a batch of configurations, at the vector width: the
//! `fk+jacobian+dls` row of `reachrl bench`, which separates the kinematics from the rest of the
//! environment step.

use super::kernel::Kernel;
use super::lanes_io;
use super::par_slice::ParSlice;
use crate::env::{measure, EnvParams};
use crate::math::lane::OnLanes;
use crate::math::{Lane, Quaternion, Real, Vector3, MAX_DOF};
use crate::robot::Chain;

/// Row `k` of the struct-of-arrays `buf` (`n` environments a row) for envs `e0..e0 + valid`.
#[inline(always)]
fn row<L: Lane>(buf: &[Real], n: usize, k: usize, e0: usize, valid: usize) -> L {
    lanes_io::load(&buf[k * n + e0..k * n + e0 + valid])
}

/// One block's measurement: reads configurations and targets, writes DLS velocities.
struct MeasureOp<'a> {
    chain: &'a Chain,
    params: &'a EnvParams,
    n: usize,
    q: &'a [Real],
    target_pos: &'a [Real],
    target_quat: &'a [Real],
    qd_pinv: ParSlice<'a, Real>,
}

impl OnLanes for MeasureOp<'_> {
    #[inline(always)]
    unsafe fn on<L: Lane>(&self, e0: usize) {
        let (n, dof) = (self.n, self.chain.dof());
        let valid = L::WIDTH.min(n - e0);
        let mut q = [L::splat(0.0); MAX_DOF];
        for k in 0..dof {
            q[k] = row(self.q, n, k, e0, valid);
        }
        let (p, r) = (self.target_pos, self.target_quat);
        let target_pos = L::Vec3::new(row(p, n, 0, e0, valid), row(p, n, 1, e0, valid), row(p, n, 2, e0, valid));
        let target_quat = L::Quat::from_xyzw(
            row(r, n, 0, e0, valid),
            row(r, n, 1, e0, valid),
            row(r, n, 2, e0, valid),
            row(r, n, 3, e0, valid),
        );
        let m = measure(self.chain, self.params, &q[..dof], target_pos, target_quat);
        for k in 0..dof {
            // SAFETY: this block's environments belong to this task only.
            lanes_io::store(m.qd_pinv[k], unsafe { self.qd_pinv.chunk(k * n + e0, valid) });
        }
    }
}

/// DLS velocities `qd_pinv` `(dof, n)` at configurations `q` `(dof, n)` toward targets
/// `target_pos` `(3, n)` and `target_quat` `(4, n)` (x, y, z, w), all struct-of-arrays, for
/// `params`' task, with `kernel` on `pool`.
#[allow(clippy::too_many_arguments)]
pub fn measure_batch(
    kernel: Kernel,
    pool: &rayon::ThreadPool,
    chain: &Chain,
    params: &EnvParams,
    q: &[Real],
    target_pos: &[Real],
    target_quat: &[Real],
    qd_pinv: &mut [Real],
) {
    let n = target_pos.len() / 3;
    let dof = chain.dof();
    assert!(q.len() == dof * n && target_quat.len() == 4 * n && qd_pinv.len() == dof * n, "shapes (dof|3|4, n)");
    let op = MeasureOp { chain, params, n, q, target_pos, target_quat, qd_pinv: ParSlice::new(qd_pinv) };
    // SAFETY: a block writes only its own environments' entries.
    unsafe { kernel.run(pool, n, &op) }
}
