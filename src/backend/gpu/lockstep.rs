//! What a rollout needs of a GPU environment to run the policy kernels in lockstep with it: the
//! device, the environment's buffers and their offsets ([`StateBuffers`]), the step's encoding
//! into the rollout's pass, and the read-back of the state to the host once the rollout is done.
//! The environment stays an environment ([`crate::backend::EnvBackend`]); the rollout
//! (`backend::gpu::rollout`) holds only this handle to it.

use std::sync::Arc;

use super::env_step::Params;
use super::GpuContext;

/// The environment's buffers a lockstep rollout binds beside its own.
pub struct StateBuffers<'a> {
    /// The device they live on.
    pub ctx: &'a Arc<GpuContext>,
    /// The environment uniform: where each state field and output lies in `fs` and `us`.
    pub params: &'a Params,
    /// Environments.
    pub n_envs: usize,
    /// The float state and outputs.
    pub fs: &'a wgpu::Buffer,
    /// The integer state and outputs.
    pub us: &'a wgpu::Buffer,
    /// The actions the next step reads `(n_envs, dof)`.
    pub actions: &'a wgpu::Buffer,
}

/// A GPU environment a rollout can step inside its own compute pass.
pub trait LockstepEnv {
    /// Its buffers.
    fn buffers(&self) -> StateBuffers<'_>;
    /// Encodes one environment step into `pass` (it reads the actions buffer).
    fn encode_step(&self, pass: &mut wgpu::ComputePass<'_>);
    /// Copies the device state into the host mirrors (state, outputs).
    fn read_back(&mut self);
}
