//! Training configuration: TOML schema with the thesis's settings as defaults (SPEC §5),
//! load → validate → resolve.

pub mod train;

pub use train::{Agent, TrainConfig};
