//! Parallel views of the state and output buffers for one batched call, and lane access to a
//! block of their environments.

use super::lanes_io;
use super::par_slice::ParSlice;
use crate::backend::layout::{state_word, with_state_fields, EnvState, StepOutputs};
use crate::math::{Lane, Real};

/// Declares [`StateViews`] from the state's table (`backend::layout`).
macro_rules! declare_state_views {
    ($($(#[$doc:meta])* $name:ident: $word:ident [$rows:expr] $gpu:ident),* $(,)?) => {
        /// Parallel views of the per-environment state, a field each.
        pub struct StateViews<'a> {
            $($(#[$doc])* pub $name: ParSlice<'a, state_word!($word)>,)*
        }

        impl<'a> StateViews<'a> {
            fn new(s: &'a mut EnvState) -> Self {
                StateViews { $($name: ParSlice::new(&mut s.$name),)* }
            }
        }
    };
}

with_state_fields!(declare_state_views);

/// Parallel views of the state and output buffers.
pub struct Views<'a> {
    pub n: usize,
    pub reset_points: &'a [u32],
    /// The per-environment state.
    pub state: StateViews<'a>,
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
            state: StateViews::new(s),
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
