//! Struct-of-arrays buffers shared by the backends. Per-joint arrays are `x[k * n_envs + env]`
//! so neighbouring environments read neighbouring words (on the GPU: coalesced loads).

use crate::math::Real;

/// Per-environment state, struct-of-arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvState {
    /// Joint positions `(dof, n_envs)`.
    pub q: Vec<Real>,
    /// Actual joint velocities of the last step `(dof, n_envs)`.
    pub qd: Vec<Real>,
    /// DLS velocity at the current configuration `(dof, n_envs)`.
    pub qd_pinv: Vec<Real>,
    /// Target position `(3, n_envs)`.
    pub target_pos: Vec<Real>,
    /// Target orientation (x, y, z, w) `(4, n_envs)`.
    pub target_quat: Vec<Real>,
    /// Step within the episode `(n_envs,)`.
    pub t: Vec<u32>,
    /// Steps taken since construction `(n_envs,)`: the `step` of the random-number key.
    pub clock: Vec<u32>,
    /// Return accumulated in the current episode `(n_envs,)`.
    pub ep_return: Vec<Real>,
}

impl EnvState {
    /// Zeroed state for `n` environments of `dof` joints.
    pub fn zeros(n: usize, dof: usize) -> Self {
        EnvState {
            q: vec![0.0; dof * n],
            qd: vec![0.0; dof * n],
            qd_pinv: vec![0.0; dof * n],
            target_pos: vec![0.0; 3 * n],
            target_quat: vec![0.0; 4 * n],
            t: vec![0; n],
            clock: vec![0; n],
            ep_return: vec![0.0; n],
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
