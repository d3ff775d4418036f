//! Writing figures as JSON (`--json FILE` on every command that prints figures), and checking
//! the target before the work that produces them.

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// Checks that `path` can be written (its folder exists or can be made, a file can be created
/// in it, and it is not a folder itself), so that a bad `--json` fails before a long training or
/// evaluation rather than after it.
pub fn check_writable(path: &Path) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::writing(dir, e))?;
    }
    if path.is_dir() {
        return Err(Error::writing(path, std::io::Error::from(std::io::ErrorKind::IsADirectory)));
    }
    let probe = super::atomic::temp_path(path);
    std::fs::File::create(&probe).map_err(|e| Error::writing(path, e))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes `value` as pretty JSON to `path`, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::BadData { path: path.to_owned(), message: format!("cannot encode JSON: {e}") })?;
    super::write_atomic(path, format!("{text}\n").as_bytes())
}
