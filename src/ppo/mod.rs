//! Proximal Policy Optimization (Schulman et al. 2017) as a few verbs: `act` (sample actions),
//! `RolloutBuffer::record_step`, `RolloutBuffer::compute_returns` (GAE, in `gae`) and `update`
//! (→ [`LossStats`]), with
//! Stable-Baselines3's defaults and conventions.

pub mod act;
pub mod buffer;
pub mod gae;
pub mod loss;
pub mod update;

pub use act::act;
pub use buffer::RolloutBuffer;
pub use update::{update, LossStats, Updater};
