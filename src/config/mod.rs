//! Training configuration: TOML schema with the thesis's settings as defaults (SPEC §5),
//! load → validate → resolve.

mod footprint;
pub mod shipped;
pub mod train;
mod validate;

pub use train::{Agent, TrainConfig};
