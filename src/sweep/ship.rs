//! A sweep's finished runs as results a repository can hold: per run its resolved config, final
//! evaluation, metrics log, learning curve and trained policy — no optimiser state, no
//! intermediate checkpoints. `reachrl report --runs-dir` rebuilds the tables from such a folder,
//! and `reachrl eval --checkpoint` and `reachrl export` read its policy.

use std::path::Path;

use crate::error::{Error, Result};
use crate::train::checkpoint::ship_policy;

/// The files of a run copied as they are.
pub const SHIPPED_FILES: [&str; 4] = ["config.toml", "eval.json", "metrics.csv", "learning_curve.png"];

/// Writes the shipped form of the finished run in `run_dir` into `to` (replacing an earlier one).
pub fn ship_run(run_dir: &Path, to: &Path) -> Result<()> {
    let _ = std::fs::remove_dir_all(to.join("checkpoints"));
    std::fs::create_dir_all(to).map_err(|e| Error::writing(to, e))?;
    for name in SHIPPED_FILES {
        let (from, dest) = (run_dir.join(name), to.join(name));
        let bytes = std::fs::read(&from).map_err(|e| Error::reading(&from, e))?;
        crate::io::write_atomic(&dest, &bytes)?;
    }
    ship_policy(run_dir, to)?;
    Ok(())
}
