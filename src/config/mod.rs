//! Training configuration: TOML schema with the thesis's settings as defaults (its Table 6.2, the rest
//! as Stable-Baselines3's PPO),
//! load → validate → resolve.

mod footprint;
pub mod overrides;
pub mod profile;
pub mod shipped;
pub mod train;
mod validate;

pub use crate::agent::Agent;
pub use train::TrainConfig;
