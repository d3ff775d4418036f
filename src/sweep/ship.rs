//! A sweep's finished runs as results a repository can hold: per run its resolved config, final
//! evaluation, metrics log, learning curve and trained policy — no optimiser state, no
//! intermediate checkpoints. `reachrl report --runs-dir` rebuilds the tables from such a folder,
//! and `reachrl eval --checkpoint` and `reachrl export` read its policy.
//!
//! Shipping is atomic and locked: the shipped folder is built beside its destination under a
//! temporary name and swapped into place whole, so a kill or a full disk leaves the earlier
//! shipped folder or the new one, never a mixture; the destination's parent folder is locked
//! while a run ships into it, and the run's own directory while it is read.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::atomic::{remove_stale_temps, temp_path};
use crate::io::lock::{DirLock, RUN_LOCK};
use crate::io::write_atomic;
use crate::run::checkpoint::ship_policy;

/// The files of a run copied as they are.
pub const SHIPPED_FILES: [&str; 4] = ["config.toml", "eval.json", "metrics.csv", "learning_curve.png"];

/// The lock file of a folder that runs are shipped into.
pub const SHIP_LOCK: &str = ".reachrl-ship.lock";

/// Writes the shipped form of the finished run in `run_dir` into `to`, replacing an earlier one
/// whole. Refuses a destination inside the run directory, or one that holds it.
pub fn ship_run(run_dir: &Path, to: &Path) -> Result<()> {
    let (from, dest) = (resolved(run_dir)?, resolved(to)?);
    if dest.starts_with(&from) || from.starts_with(&dest) {
        return Err(Error::InvalidValue {
            what: "ship destination".into(),
            value: format!("{} (resolves to {})", to.display(), dest.display()),
            valid: format!(
                "a folder outside the run directory {} and not holding it (shipping there would replace the run's own files)",
                run_dir.display()
            ),
        });
    }
    let parent = dest.parent().ok_or_else(|| Error::InvalidValue {
        what: "ship destination".into(),
        value: to.display().to_string(),
        valid: "a folder below some parent folder".into(),
    })?;
    let _run = DirLock::acquire(&from, RUN_LOCK, "run")?;
    let _ship = DirLock::acquire(parent, SHIP_LOCK, "results")?;
    remove_stale_temps(parent);
    let staging = temp_path(&dest);
    let result = (|| {
        for name in SHIPPED_FILES {
            let src = from.join(name);
            let bytes = std::fs::read(&src).map_err(|e| Error::reading(&src, e))?;
            write_atomic(&staging.join(name), &bytes)?;
        }
        ship_policy(&from, &staging)?;
        replace_dir(&staging, &dest)
    })();
    // After a swap the staging name holds the earlier shipped folder; after a failure, the
    // partial new one.
    let _ = std::fs::remove_dir_all(&staging);
    result
}

/// `path` made absolute with every existing ancestor's links resolved, so two spellings of one
/// folder compare equal.
fn resolved(path: &Path) -> Result<PathBuf> {
    let abs = std::path::absolute(path).map_err(|e| Error::reading(path, e))?;
    let mut existing = abs.as_path();
    let mut rest = Vec::new();
    while !existing.exists() {
        let (Some(name), Some(up)) = (existing.file_name(), existing.parent()) else { break };
        rest.push(name.to_owned());
        existing = up;
    }
    let mut out = std::fs::canonicalize(existing).map_err(|e| Error::reading(existing, e))?;
    out.extend(rest.iter().rev());
    Ok(out)
}

/// Moves the folder `new` to `dest`, replacing what is there in one step where the system can
/// (Linux's exchanging rename); `new` then names the earlier folder.
fn replace_dir(new: &Path, dest: &Path) -> Result<()> {
    if !dest.exists() {
        return std::fs::rename(new, dest).map_err(|e| Error::writing(dest, e));
    }
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::ffi::OsStrExt;
        let c = |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes()).map_err(|e| Error::writing(p, e.into()));
        let (a, b) = (c(new)?, c(dest)?);
        // SAFETY: both are valid NUL-terminated paths for the duration of the call.
        let rc =
            unsafe { libc::renameat2(libc::AT_FDCWD, a.as_ptr(), libc::AT_FDCWD, b.as_ptr(), libc::RENAME_EXCHANGE) };
        if rc == 0 {
            return Ok(());
        }
    }
    // Elsewhere (or a file system without the exchange): the earlier folder aside, then the new
    // one in; a kill between the two leaves no shipped folder rather than a mixed one.
    let aside = temp_path(dest);
    std::fs::rename(dest, &aside).map_err(|e| Error::writing(dest, e))?;
    std::fs::rename(new, dest).map_err(|e| Error::writing(dest, e))?;
    std::fs::rename(&aside, new).map_err(|e| Error::writing(new, e))
}
