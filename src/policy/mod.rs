//! The actor-critic policy: tanh MLPs with hand-written batched forward and backward passes on
//! fp32 or bf16 matrix kernels (`matmul`), a diagonal Gaussian head, orthogonal initialisation and Adam.
//! No autograd framework: a 3 × 128 network needs four matrix products forward and eight back.

pub mod activation;
pub mod actor_critic;
pub mod adam;
pub mod gaussian;
pub mod init;
pub mod matmul;
pub mod mlp;
pub mod normalize;

pub use actor_critic::ActorCritic;
pub use adam::Adam;
pub use mlp::{MlpCache, MlpShape};
pub use normalize::ObsNorm;
