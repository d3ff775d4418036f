//! Atomic file replacement: write a temporary file beside the target, flush it, rename it over
//! the target. A crash leaves either the old file or the new one, never half of one, and the
//! temporaries a crash leaves are recognisable, for the next owner of the directory to remove.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// What every temporary name contains (after a leading dot), so stale ones can be found.
const TEMP_MARK: &str = ".tmp-";

/// A temporary name beside `path`, unique per process and per call (several threads of one
/// process may write the same target at once, e.g. two sweep runs filling one cache entry). It
/// keeps the extension last, because image writers choose the format by it.
pub fn temp_path(path: &Path) -> std::path::PathBuf {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let stem = path.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = path.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    path.with_file_name(format!(".{stem}{TEMP_MARK}{}-{k}{ext}", std::process::id()))
}

/// Removes the temporary files and folders a killed process left in `dir` (names starting with
/// a dot and holding `.tmp-`). Only for a directory this process holds the lock of: another
/// writer's temporaries would go too.
pub fn remove_stale_temps(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.contains(TEMP_MARK) {
            let p = e.path();
            let _ = if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) };
        }
    }
}

/// Draws a figure into a temporary file beside `path` and renames it into place, so a failed
/// or interrupted drawing never leaves a partial figure; `draw` gets the temporary path.
pub fn draw_atomic(path: &Path, draw: impl FnOnce(&Path) -> std::result::Result<(), String>) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::writing(dir, e))?;
    }
    let tmp = temp_path(path);
    let result = draw(&tmp)
        .map_err(|message| Error::Plot { path: path.to_owned(), message })
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::writing(path, e)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path` atomically, creating parent directories.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::writing(dir, e))?;
    }
    let tmp = temp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::writing(path, e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_and_leaves_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/figures.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(p.parent().unwrap()).unwrap().count(), 1);
    }

    #[test]
    fn stale_temporaries_are_removed_and_failed_drawings_leave_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let keep = dir.path().join("latest");
        std::fs::write(&keep, "it-000001\n").unwrap();
        std::fs::write(temp_path(&keep), "it-0000").unwrap();
        std::fs::create_dir(dir.path().join(".tmp-it-000002")).unwrap();
        remove_stale_temps(dir.path());
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["latest"]);
        let fig = dir.path().join("fig.png");
        let e = draw_atomic(&fig, |tmp| {
            std::fs::write(tmp, b"half a png").unwrap();
            Err("out of ink".into())
        });
        assert!(e.unwrap_err().to_string().contains("out of ink"));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no partial figure");
    }
}
