//! The training and sweep configs shipped in `configs/`, embedded in the binary as the robots
//! are, so that `--config configs/panda_reach_agent3.toml` and the default
//! `--sweep configs/sweep.toml` work from any directory. A file on disk at the given path wins;
//! only a path that names no file falls back to the embedded copy of the same name.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// One shipped config: its path in the repository and its text.
pub struct ShippedConfig {
    /// `configs/<file>.toml`.
    pub path: &'static str,
    /// The file's contents.
    pub text: &'static str,
}

/// Every shipped config whose robots are shipped too (the planar test arm's config reads its
/// URDF from the repository, so it is not among them).
pub const SHIPPED_CONFIGS: [ShippedConfig; 8] = [
    ShippedConfig { path: "configs/sweep.toml", text: include_str!("../../configs/sweep.toml") },
    ShippedConfig {
        path: "configs/panda_reach_agent3.toml",
        text: include_str!("../../configs/panda_reach_agent3.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent4.toml",
        text: include_str!("../../configs/panda_reach_agent4.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent3_gain8.toml",
        text: include_str!("../../configs/panda_reach_agent3_gain8.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent3_gamma099.toml",
        text: include_str!("../../configs/panda_reach_agent3_gamma099.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent3_obsnorm.toml",
        text: include_str!("../../configs/panda_reach_agent3_obsnorm.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent3_sigma037.toml",
        text: include_str!("../../configs/panda_reach_agent3_sigma037.toml"),
    },
    ShippedConfig {
        path: "configs/panda_reach_agent3_std037.toml",
        text: include_str!("../../configs/panda_reach_agent3_std037.toml"),
    },
];

/// The shipped config `path` names: `configs/<file>.toml` or the bare `<file>.toml`.
pub fn find(path: &Path) -> Option<&'static ShippedConfig> {
    SHIPPED_CONFIGS
        .iter()
        .find(|c| Path::new(c.path) == path || Path::new(c.path).file_name() == Some(path.as_os_str()))
}

/// Shipped config paths, comma-separated (for messages).
pub fn names() -> String {
    SHIPPED_CONFIGS.iter().map(|c| c.path).collect::<Vec<_>>().join(", ")
}

/// The text of the config `path` names, read from disk, else from the embedded copy, and the
/// path to name in messages (`<embedded>/configs/...` for an embedded one). `flag` is the
/// option that gave the path; a path that is neither a file nor a shipped config is an error
/// naming it.
pub fn read_config(flag: &'static str, path: &Path) -> Result<(String, PathBuf)> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((text, path.to_owned())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => match find(path) {
            Some(c) => Ok((c.text.to_owned(), PathBuf::from("<embedded>").join(c.path))),
            None => Err(Error::MissingInput {
                flag,
                path: path.to_owned(),
                source: e,
                valid: format!("a file, or a config built into reachrl ({})", names()),
            }),
        },
        Err(e) => Err(Error::reading(path, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_configs_match_the_repository_and_resolve_by_name() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for c in &SHIPPED_CONFIGS {
            assert_eq!(std::fs::read_to_string(root.join(c.path)).unwrap(), c.text, "{}", c.path);
        }
        assert!(find(Path::new("configs/sweep.toml")).is_some() && find(Path::new("sweep.toml")).is_some());
        assert!(find(Path::new("other/sweep.toml")).is_none());
        let (text, shown) = read_config("--sweep", Path::new("configs/sweep.toml")).unwrap();
        assert!(text.contains("[[groups]]"));
        let embedded = Path::new("<embedded>/configs/sweep.toml");
        assert!(shown == Path::new("configs/sweep.toml") || shown == embedded, "{}", shown.display());
        assert!(read_config("--sweep", Path::new("/nonexistent/configs/sweep.toml")).is_err(), "only shipped names");
        let err = read_config("--sweep", Path::new("no_such_sweep.toml")).unwrap_err().to_string();
        assert!(err.starts_with("--sweep no_such_sweep.toml: ") && err.contains("configs/sweep.toml"), "{err}");
    }
}
