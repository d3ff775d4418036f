//! Parallel views of the state and output buffers for one batched call, and lane access to a
//! block of their environments.

use super::lanes_io;
use super::par_slice::ParSlice;
use crate::backend::layout::{EnvState, StepOutputs};
use crate::math::{Lane, Real};

/// Parallel views of the state and output buffers.
pub struct Views<'a> {
    pub n: usize,
    pub reset_points: &'a [u32],
    pub q: ParSlice<'a, Real>,
    pub qd: ParSlice<'a, Real>,
    pub qd_pinv: ParSlice<'a, Real>,
    pub target_pos: ParSlice<'a, Real>,
    pub target_quat: ParSlice<'a, Real>,
    pub t: ParSlice<'a, u32>,
    pub clock: ParSlice<'a, u32>,
    pub ep_return: ParSlice<'a, Real>,
    /// Each environment's clearance per tested pair (m, `(pairs, n_envs)`), a lower bound carried
    /// from step to step ([`crate::collision::clearance`]).
    pub clearance: ParSlice<'a, Real>,
    pub obs: ParSlice<'a, Real>,
    pub reward: ParSlice<'a, Real>,
    pub terminated: ParSlice<'a, u8>,
    pub truncated: ParSlice<'a, u8>,
    pub end_distance: ParSlice<'a, Real>,
    pub end_speed: ParSlice<'a, Real>,
    pub end_angle: ParSlice<'a, Real>,
    pub end_return: ParSlice<'a, Real>,
    pub end_length: ParSlice<'a, u32>,
    pub end_obs: ParSlice<'a, Real>,
}

impl<'a> Views<'a> {
    pub fn new(
        s: &'a mut EnvState,
        clearance: &'a mut [Real],
        o: &'a mut StepOutputs,
        n: usize,
        reset_points: &'a [u32],
    ) -> Self {
        Views {
            n,
            reset_points,
            q: ParSlice::new(&mut s.q),
            qd: ParSlice::new(&mut s.qd),
            qd_pinv: ParSlice::new(&mut s.qd_pinv),
            target_pos: ParSlice::new(&mut s.target_pos),
            target_quat: ParSlice::new(&mut s.target_quat),
            t: ParSlice::new(&mut s.t),
            clock: ParSlice::new(&mut s.clock),
            ep_return: ParSlice::new(&mut s.ep_return),
            clearance: ParSlice::new(clearance),
            obs: ParSlice::new(&mut o.obs),
            reward: ParSlice::new(&mut o.reward),
            terminated: ParSlice::new(&mut o.terminated),
            truncated: ParSlice::new(&mut o.truncated),
            end_distance: ParSlice::new(&mut o.ends.distance),
            end_speed: ParSlice::new(&mut o.ends.joint_speed),
            end_angle: ParSlice::new(&mut o.ends.angle),
            end_return: ParSlice::new(&mut o.ends.ret),
            end_length: ParSlice::new(&mut o.ends.length),
            end_obs: ParSlice::new(&mut o.ends.obs),
        }
    }

    /// Row `k` of the struct-of-arrays buffer `buf` for envs `e0..e0 + valid`, as lanes.
    ///
    /// # Safety
    /// These envs are processed by one task only.
    #[inline(always)]
    pub unsafe fn lanes<L: Lane>(&self, buf: &ParSlice<Real>, k: usize, e0: usize, valid: usize) -> L {
        lanes_io::load(buf.chunk(k * self.n + e0, valid))
    }

    /// Rows `0..K` of `buf` for envs `e0..e0 + valid`, as lanes.
    ///
    /// # Safety
    /// These envs are processed by one task only.
    #[inline(always)]
    pub unsafe fn rows<L: Lane, const K: usize>(&self, buf: &ParSlice<Real>, e0: usize, valid: usize) -> [L; K] {
        let mut x = [L::splat(0.0); K];
        for k in 0..K {
            x[k] = self.lanes(buf, k, e0, valid);
        }
        x
    }

    /// Writes lanes `x` into row `k` of `buf` for envs `e0..e0 + valid`.
    ///
    /// # Safety
    /// These envs are processed by one task only.
    #[inline(always)]
    pub unsafe fn set_lanes<L: Lane>(&self, buf: &ParSlice<Real>, k: usize, e0: usize, valid: usize, x: L) {
        lanes_io::store(x, buf.chunk(k * self.n + e0, valid))
    }
}
