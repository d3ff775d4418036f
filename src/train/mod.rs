//! The training runner: rollout → GAE → update, the curriculum schedule, metrics logs,
//! divergence checks and checkpoints with resume.

pub mod checkpoint;
pub mod curriculum;
pub mod divergence;
pub mod finish;
pub mod log;
pub mod progress;
pub mod runner;

pub use runner::{FinalEval, TrainOutcome, Trainer};
