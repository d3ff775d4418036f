//! Struct-of-arrays buffers shared by the backends. Per-joint arrays are `x[k * n_envs + env]`
//! so neighbouring environments read neighbouring words (on the GPU: coalesced loads).

use crate::math::Real;

/// Calls the macro `$m` with the table of the per-environment state's fields, each with its
/// docs: `name: word [rows per environment] gpu_offset`. This table is the state's one
/// definition: [`EnvState`] and its field list, the CPU backend's parallel views, the offsets of
/// the GPU backend's buffers (`gpu_offset` names the field of `backend::gpu::env_step::Params`)
/// and the checkpoint's `env.safetensors` tensors are all built from it.
macro_rules! with_state_fields {
    ($m:ident) => {
        $m! {
            /// Joint positions `(dof, n_envs)`.
            q: F32 [Rows::Joints] o_q,
            /// Actual joint velocities of the last step `(dof, n_envs)`.
            qd: F32 [Rows::Joints] o_qd,
            /// DLS velocity at the current configuration `(dof, n_envs)`.
            qd_pinv: F32 [Rows::Joints] o_qd_pinv,
            /// Target position `(3, n_envs)`.
            target_pos: F32 [Rows::Fixed(3)] o_tpos,
            /// Target orientation (x, y, z, w) `(4, n_envs)`.
            target_quat: F32 [Rows::Fixed(4)] o_tquat,
            /// Step within the episode `(n_envs,)`.
            t: U32 [Rows::Fixed(1)] u_t,
            /// Steps taken since construction `(n_envs,)`: the `step` of the random-number key.
            clock: U32 [Rows::Fixed(1)] u_clock,
            /// Return accumulated in the current episode `(n_envs,)`.
            ep_return: F32 [Rows::Fixed(1)] o_ep_return,
        }
    };
}
pub(crate) use with_state_fields;

/// The Rust type of a state word.
macro_rules! state_word {
    (F32) => {
        Real
    };
    (U32) => {
        u32
    };
}
pub(crate) use state_word;

/// Declares [`EnvState`] from the table.
macro_rules! declare_env_state {
    ($($(#[$doc:meta])* $name:ident: $word:ident [$rows:expr] $gpu:ident),* $(,)?) => {
        /// Per-environment state, struct-of-arrays: each field `(rows, n_envs)`.
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct EnvState {
            $($(#[$doc])* pub $name: Vec<state_word!($word)>,)*
        }

        impl EnvState {
            /// Every field, in the table's order.
            pub const FIELDS: &'static [StateField] =
                &[$(StateField { name: stringify!($name), word: Word::$word, rows: $rows, gpu: stringify!($gpu) }),*];

            /// Zeroed state for `n` environments of `dof` joints.
            pub fn zeros(n: usize, dof: usize) -> Self {
                let mut s = EnvState::default();
                for (f, c) in EnvState::FIELDS.iter().zip(s.columns_mut()) {
                    c.resize(f.len(dof, n));
                }
                s
            }

            /// Each field's values, in the order of [`EnvState::FIELDS`].
            pub fn columns(&self) -> Vec<Column<'_>> {
                vec![$(Column::from(&self.$name[..])),*]
            }

            /// Each field's values to write, in the order of [`EnvState::FIELDS`].
            pub fn columns_mut(&mut self) -> Vec<ColumnMut<'_>> {
                vec![$(ColumnMut::from(&mut self.$name)),*]
            }
        }
    };
}

with_state_fields!(declare_env_state);

/// The word type of a state field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Word {
    /// `f32` (the GPU's float buffer `fs`).
    F32,
    /// `u32` (the GPU's integer buffer `us`).
    U32,
}

/// How many rows of `n_envs` words a state field has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rows {
    /// One per joint.
    Joints,
    /// A fixed number.
    Fixed(usize),
}

/// One field of [`EnvState`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateField {
    /// The field's name, also its checkpoint tensor's.
    pub name: &'static str,
    /// Its word type.
    pub word: Word,
    /// Its rows per environment.
    pub rows: Rows,
    /// The GPU `Params` field holding its offset.
    pub gpu: &'static str,
}

impl StateField {
    /// Rows for a chain of `dof` joints.
    pub fn row_count(&self, dof: usize) -> usize {
        match self.rows {
            Rows::Joints => dof,
            Rows::Fixed(k) => k,
        }
    }

    /// Words for `n` environments of `dof` joints.
    pub fn len(&self, dof: usize, n: usize) -> usize {
        self.row_count(dof) * n
    }

    /// The tensor shape: `[rows, n]`, or `[n]` for one row.
    pub fn shape(&self, dof: usize, n: usize) -> Vec<usize> {
        match self.row_count(dof) {
            1 => vec![n],
            k => vec![k, n],
        }
    }
}

/// A state field's values.
#[derive(Clone, Copy, Debug)]
pub enum Column<'a> {
    /// Of an `f32` field.
    F32(&'a [Real]),
    /// Of a `u32` field.
    U32(&'a [u32]),
}

impl<'a> From<&'a [Real]> for Column<'a> {
    fn from(v: &'a [Real]) -> Self {
        Column::F32(v)
    }
}

impl<'a> From<&'a [u32]> for Column<'a> {
    fn from(v: &'a [u32]) -> Self {
        Column::U32(v)
    }
}

/// A state field's values, to write.
#[derive(Debug)]
pub enum ColumnMut<'a> {
    /// Of an `f32` field.
    F32(&'a mut Vec<Real>),
    /// Of a `u32` field.
    U32(&'a mut Vec<u32>),
}

impl<'a> From<&'a mut Vec<Real>> for ColumnMut<'a> {
    fn from(v: &'a mut Vec<Real>) -> Self {
        ColumnMut::F32(v)
    }
}

impl<'a> From<&'a mut Vec<u32>> for ColumnMut<'a> {
    fn from(v: &'a mut Vec<u32>) -> Self {
        ColumnMut::U32(v)
    }
}

impl ColumnMut<'_> {
    /// Sets the length to `len`, new words zero.
    pub fn resize(self, len: usize) {
        match self {
            ColumnMut::F32(v) => v.resize(len, 0.0),
            ColumnMut::U32(v) => v.resize(len, 0),
        }
    }
}

/// How episodes that ended in the last step ended (valid where `terminated` or `truncated`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EpisodeEnds {
    /// Final ‖dx‖ (m) `(n_envs,)`.
    pub distance: Vec<Real>,
    /// Final ‖qd‖ (rad/s) `(n_envs,)`.
    pub joint_speed: Vec<Real>,
    /// Final orientation angle β (rad) `(n_envs,)`.
    pub angle: Vec<Real>,
    /// Episode return `(n_envs,)`.
    pub ret: Vec<Real>,
    /// Episode length in steps `(n_envs,)`.
    pub length: Vec<u32>,
    /// Observation of the final state, before the auto-reset `(n_envs, obs_dim)`: the critic's
    /// input for the time-limit bootstrap.
    pub obs: Vec<Real>,
}

impl EpisodeEnds {
    /// The training figures of environment `e`'s episode (valid where it ended).
    pub fn episode(&self, e: usize) -> EndedEpisode {
        EndedEpisode { distance: self.distance[e], ret: self.ret[e], length: self.length[e] }
    }
}

/// One episode that ended during a rollout: the figures training logs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndedEpisode {
    /// Final ‖dx‖ (m).
    pub distance: Real,
    /// Episode return.
    pub ret: Real,
    /// Episode length in steps (below the time limit: a termination).
    pub length: u32,
}

/// What a step returns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepOutputs {
    /// Observation after the step (after auto-reset for finished envs) `(n_envs, obs_dim)`
    /// row-major, the layout the policy's matrix products want.
    pub obs: Vec<Real>,
    /// Reward of the step `(n_envs,)`.
    pub reward: Vec<Real>,
    /// Episode ended by a terminal event (self-collision) `(n_envs,)`, 0/1.
    pub terminated: Vec<u8>,
    /// Episode ended by the time limit `(n_envs,)`, 0/1: bootstrap the value.
    pub truncated: Vec<u8>,
    /// Final figures of the episodes that ended.
    pub ends: EpisodeEnds,
}

impl StepOutputs {
    /// Zeroed outputs for `n` environments with observations of `obs_dim`.
    pub fn zeros(n: usize, obs_dim: usize) -> Self {
        StepOutputs {
            obs: vec![0.0; n * obs_dim],
            reward: vec![0.0; n],
            terminated: vec![0; n],
            truncated: vec![0; n],
            ends: EpisodeEnds {
                distance: vec![0.0; n],
                joint_speed: vec![0.0; n],
                angle: vec![0.0; n],
                ret: vec![0.0; n],
                length: vec![0; n],
                obs: vec![0.0; n * obs_dim],
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_state_table_gives_each_field_its_shape_word_and_gpu_offset() {
        let names: Vec<&str> = EnvState::FIELDS.iter().map(|f| f.name).collect();
        assert_eq!(names, ["q", "qd", "qd_pinv", "target_pos", "target_quat", "t", "clock", "ep_return"]);
        for f in EnvState::FIELDS {
            let prefix = match f.word {
                Word::F32 => "o_",
                Word::U32 => "u_",
            };
            assert!(f.gpu.starts_with(prefix), "{}: its GPU offset {} is in the wrong buffer", f.name, f.gpu);
        }
        let (dof, n) = (7, 5);
        let s = EnvState::zeros(n, dof);
        let lens: Vec<usize> = s
            .columns()
            .iter()
            .map(|c| match c {
                Column::F32(v) => v.len(),
                Column::U32(v) => v.len(),
            })
            .collect();
        assert_eq!(lens, [dof * n, dof * n, dof * n, 3 * n, 4 * n, n, n, n]);
        assert_eq!(s.q.len(), dof * n);
        let shapes: Vec<Vec<usize>> = EnvState::FIELDS.iter().map(|f| f.shape(dof, n)).collect();
        assert_eq!(shapes[0], [dof, n]);
        assert_eq!(shapes[3], [3, n]);
        assert_eq!(shapes[5], [n]);
        // The columns are the struct's own fields, in the table's order.
        let mut s = EnvState::zeros(2, 1);
        for (k, c) in s.columns_mut().into_iter().enumerate() {
            match c {
                ColumnMut::F32(v) => v[0] = k as Real,
                ColumnMut::U32(v) => v[0] = k as u32,
            }
        }
        assert_eq!((s.q[0], s.target_pos[0], s.t[0], s.clock[0], s.ep_return[0]), (0.0, 3.0, 5, 6, 7.0));
    }
}
