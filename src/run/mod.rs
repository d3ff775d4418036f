//! A run directory, as it lies on disk, apart from the training loop that writes it (`train`):
//!
//! - `config.toml`, the resolved training config;
//! - `checkpoints/latest` and `checkpoints/it-N/` ([`checkpoint`]): `trainer.json` (counters,
//!   curriculum, optimiser settings and [`fingerprint`]'s record of what the policy was trained
//!   on), `model.safetensors` (networks, observation statistics, optimiser moments) and
//!   `env.safetensors` (the environments' state, for an exact resume);
//! - `metrics.csv`, `tensorboard/`, `learning_curve.{png,svg}`, written as training goes
//!   (`train::log`, `train::tensorboard`, `train::finish`);
//! - `eval.json` ([`EVAL_FILE`]), the final evaluation, whose presence marks the run finished.
//!
//! [`TrainedPolicy`] is what a run directory holds read back: its config and robot, the networks,
//! the observation statistics, the action limits and the counters of the training that produced
//! it; [`World`] is the workspace and collision model its config names. Evaluation
//! (`eval::trained`), export and the sweep's report read runs through these.

pub mod checkpoint;
pub mod fingerprint;
pub mod policy;
pub mod world;

use std::path::Path;

pub use policy::TrainedPolicy;
pub use world::World;

/// The final evaluation's file in a run directory.
pub const EVAL_FILE: &str = "eval.json";

/// Whether the run in `run_dir` has finished (its final evaluation is written).
pub fn is_finished(run_dir: &Path) -> bool {
    run_dir.join(EVAL_FILE).is_file()
}
