//! Where caches live: `--cache-dir`, else `$REACHRL_CACHE_DIR`, else `$XDG_CACHE_HOME/reachrl`,
//! else `$HOME/.cache/reachrl`, else `./.reachrl-cache`.

use std::path::PathBuf;

/// The cache directory, honouring an explicit choice first.
pub fn cache_dir(explicit: Option<&PathBuf>) -> PathBuf {
    if let Some(p) = explicit {
        return p.clone();
    }
    if let Some(p) = std::env::var_os("REACHRL_CACHE_DIR") {
        return PathBuf::from(p);
    }
    if let Some(p) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(p).join("reachrl");
    }
    if let Some(p) = std::env::var_os("HOME") {
        return PathBuf::from(p).join(".cache/reachrl");
    }
    PathBuf::from(".reachrl-cache")
}
