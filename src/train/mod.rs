//! The training runner: rollout → GAE → update, the curriculum schedule, metrics logs,
//! divergence checks and checkpoints with resume; the trained policy a run directory holds and
//! its export (its evaluation and recordings: `eval::trained`).

pub mod checkpoint;
pub mod curriculum;
pub mod divergence;
pub mod fingerprint;
pub mod finish;
pub mod log;
pub mod progress;
pub mod rollout;
pub mod runner;
pub mod stop;
pub mod tensorboard;
pub mod trained;
pub mod world;

pub use runner::{TrainOutcome, Trainer};
pub use trained::TrainedPolicy;
pub use world::World;
