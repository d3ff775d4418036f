//! Exclusive locks on run and sweep directories, so two processes never write one run.
//!
//! A lock is a file holding the holder's PID, locked with the operating system's advisory file
//! lock (`flock` on Unix). The kernel drops that lock when its process ends, however it ends, so
//! a lock file left by a killed process is stale by construction and the next process takes it
//! over; the PID in the file is only there to name the holder in the error. The file is removed
//! when the lock is released.
//!
//! Threads of one process share a lock: a sweep's workers, each training its own run, and a
//! trainer created inside a worker that already holds the run's lock, never refuse each other.

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use crate::error::{Error, Result};

/// The lock file of a run directory.
pub const RUN_LOCK: &str = "reachrl.lock";

/// Locks this process holds: lock file → (holders in this process, the locked file).
fn held() -> &'static Mutex<HashMap<PathBuf, (usize, File)>> {
    static HELD: OnceLock<Mutex<HashMap<PathBuf, (usize, File)>>> = OnceLock::new();
    HELD.get_or_init(Default::default)
}

/// An exclusive lock on a directory, released when dropped.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
}

impl DirLock {
    /// Takes the lock file `name` in `dir` (created if needed); `what` ("run", "sweep") names
    /// the directory in the error another process gets.
    pub fn acquire(dir: &Path, name: &str, what: &'static str) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| Error::writing(dir, e))?;
        let dir = std::fs::canonicalize(dir).map_err(|e| Error::reading(dir, e))?;
        let path = dir.join(name);
        let mut locks = held().lock().unwrap_or_else(|e| e.into_inner());
        if let Some((holders, _)) = locks.get_mut(&path) {
            *holders += 1;
            return Ok(DirLock { path });
        }
        let file = lock_file(&path, what)?;
        locks.insert(path.clone(), (1, file));
        Ok(DirLock { path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let mut locks = held().lock().unwrap_or_else(|e| e.into_inner());
        let Some((holders, _)) = locks.get_mut(&self.path) else { return };
        *holders -= 1;
        if *holders == 0 {
            // Removed while still locked, then closed: a process that opened the old file
            // meanwhile sees that the path no longer names it and tries again.
            let _ = std::fs::remove_file(&self.path);
            locks.remove(&self.path);
        }
    }
}

/// Opens and locks `path`, writing this process's PID into it.
fn lock_file(path: &Path, what: &'static str) -> Result<File> {
    loop {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| Error::writing(path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = read_pid(&mut file).unwrap_or_else(|| "unknown".to_owned());
                return Err(Error::Locked { path: path.to_owned(), what, holder });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(Error::writing(path, e)),
        }
        // The holder may have removed the file between our open and our lock.
        let current = std::fs::metadata(path);
        let opened = file.metadata().map_err(|e| Error::reading(path, e))?;
        if !current.is_ok_and(|c| same_file(&c, &opened)) {
            continue;
        }
        if let Some(pid) = read_pid(&mut file) {
            eprintln!("warning: taking over {}, left by process {pid}, which has ended", path.display());
        }
        let me = format!("{}\n", std::process::id());
        file.set_len(0)
            .and_then(|()| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(me.as_bytes()))
            .and_then(|()| file.sync_all())
            .map_err(|e| Error::writing(path, e))?;
        return Ok(file);
    }
}

/// The PID a lock file names, if it names one.
fn read_pid(file: &mut File) -> Option<String> {
    let mut text = String::new();
    file.read_to_string(&mut text).ok()?;
    let pid = text.trim();
    (!pid.is_empty()).then(|| pid.to_owned())
}

/// Whether two metadata describe the same file.
#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    (a.dev(), a.ino()) == (b.dev(), b.ino())
}

/// Whether two metadata describe the same file (no inode numbers here: a locked file cannot be
/// removed on this platform, so the path still names it).
#[cfg(not(unix))]
fn same_file(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_of_one_process_share_a_lock_and_the_last_removes_it() {
        let dir = tempfile::tempdir().unwrap();
        let a = DirLock::acquire(dir.path(), RUN_LOCK, "run").unwrap();
        let b = DirLock::acquire(dir.path(), RUN_LOCK, "run").unwrap();
        let text = std::fs::read_to_string(a.path()).unwrap();
        assert_eq!(text.trim(), std::process::id().to_string());
        drop(a);
        assert!(b.path().exists(), "still held by the second holder");
        let path = b.path().to_owned();
        drop(b);
        assert!(!path.exists(), "removed with the last holder");
    }

    #[test]
    fn a_file_locked_elsewhere_is_refused_with_its_pid() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(RUN_LOCK);
        let other = File::create(&path).unwrap();
        other.try_lock().unwrap();
        (&other).write_all(b"4242\n").unwrap();
        let e = DirLock::acquire(dir.path(), RUN_LOCK, "run").unwrap_err().to_string();
        assert!(e.contains("locked by process 4242"), "{e}");
    }
}
