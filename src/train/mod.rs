//! The training runner: rollout → GAE → update, the curriculum schedule, metrics logs,
//! divergence checks and checkpoints with resume. What a run directory holds, and the trained
//! policy read back from it, is `run`; a trained policy's evaluation is `eval::trained`.

pub mod curriculum;
pub mod divergence;
pub mod finish;
pub mod log;
pub mod progress;
pub mod rollout;
pub mod runner;
pub mod stop;
pub mod tensorboard;

pub use runner::{TrainOutcome, Trainer};
