//! The GPU backend and the lockstep rollout, through wgpu (Vulkan, Metal, DX12).
//!
//! - [`backend`]: [`GpuBackend`], the environments' step in WGSL over the CPU reference's
//!   struct-of-arrays layout; [`env_step`] its uniform mirror and tables, [`collision`] the
//!   sphere test and distances.
//! - [`lockstep`]: the handle a rollout holds to a GPU environment; [`rollout`]: T steps of the
//!   policy kernels ([`policy`]) and the environment step in one submission.
//! - Shared by every kernel: [`constants`] and the generated WGSL [`prelude`], [`bindings`],
//!   [`device`].

pub mod backend;
pub mod bindings;
pub mod collision;
pub mod constants;
pub mod device;
pub mod env_step;
pub mod lockstep;
#[cfg(test)]
mod mirror;
pub mod policy;
pub mod prelude;
pub mod rollout;

pub use backend::GpuBackend;
pub(crate) use bindings::{bind_group, bind_group_layout, compute_pipelines, read_buffer, Binding};
pub use device::{AdapterChoice, GpuContext};
