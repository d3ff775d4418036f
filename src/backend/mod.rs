//! The batched environment interface and its implementations. The CPU backend is the reference;
//! the GPU backend runs the same step in WGSL over the same struct-of-arrays layout.

pub mod cpu;
pub mod gpu;
pub mod layout;
pub mod select;
pub mod threads;

pub use cpu::CpuBackend;
pub use layout::{EndedEpisode, EnvState, EpisodeEnds, StepOutputs};
pub use select::{make_backend, BackendKind, BackendSpec};

use std::path::Path;

use crate::env::ObsLayout;
use crate::error::Result;
use crate::io::tensors::{OwnedTensor, TensorFile};
use crate::math::Real;

/// N environments stepped in lockstep.
///
/// Shape contracts: `actions` is `(n_envs, dof)` row-major; every output in [`StepOutputs`] is
/// described there.
pub trait EnvBackend {
    /// Number of environments.
    fn n_envs(&self) -> usize;
    /// The observation layout.
    fn layout(&self) -> ObsLayout;
    /// Uses these workspace points (indices) for auto-resets from now on (curriculum changes).
    fn set_reset_points(&mut self, indices: &[u32]);
    /// Starts a fresh episode in every environment from the reset points.
    fn reset(&mut self);
    /// Starts env i's episode at workspace point `starts[i]` with the target taken from point
    /// `targets[i]` (both `(n_envs,)`); used for the fixed test episodes.
    fn reset_to(&mut self, starts: &[u32], targets: &[u32]);
    /// Advances every environment one control step; finished ones auto-reset.
    fn step(&mut self, actions: &[Real]);
    /// The outputs of the last `reset`/`step`.
    fn outputs(&self) -> &StepOutputs;
    /// Advances `steps` steps without actions (pinv control) when only the state after them
    /// matters; a GPU backend skips the readbacks in between.
    fn advance(&mut self, steps: u32) {
        for _ in 0..steps {
            self.step(&[]);
        }
    }
    /// The GPU environment a lockstep rollout can step in its own pass, if this is one.
    fn lockstep(&mut self) -> Option<&mut dyn gpu::lockstep::LockstepEnv> {
        None
    }
    /// A copy of the state and the current observations `(n_envs, obs_dim)`, for checkpoints.
    fn snapshot(&self) -> (EnvState, Vec<Real>);
    /// Restores a snapshot taken from a backend of the same size and robot.
    fn restore(&mut self, state: EnvState, obs: Vec<Real>);
    /// State a wrapper keeps beside [`EnvState`] (Agent 8's trackers,
    /// [`crate::plan::PlannedEnv`]), as named tensors for the checkpoint's environment file;
    /// none for a backend itself.
    fn extra_state(&self) -> Vec<OwnedTensor> {
        Vec::new()
    }
    /// Restores [`EnvBackend::extra_state`] from the checkpoint's environment file `file`
    /// (read from `path`), after [`EnvBackend::restore`].
    fn restore_extra(&mut self, _file: &TensorFile, _path: &Path) -> Result<()> {
        Ok(())
    }
}
