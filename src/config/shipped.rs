//! The training and sweep configs shipped in `configs/`, embedded in the binary as the robots
//! are, so that `--config configs/panda_reach_agent3.toml` and the default
//! `--sweep configs/sweep.toml` work from any directory. A file on disk at the given path wins;
//! only a path that names no file falls back to the embedded copy of the same name.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// What a config file describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigKind {
    /// A sweep (`--sweep`): robots × tasks × agent groups.
    Sweep,
    /// One training run (`--config`).
    Training,
}

impl ConfigKind {
    /// The option that names a file of this kind.
    pub fn flag(self) -> &'static str {
        match self {
            ConfigKind::Sweep => "--sweep",
            ConfigKind::Training => "--config",
        }
    }
}

/// One shipped config: its path in the repository, what it describes and its text.
pub struct ShippedConfig {
    /// `configs/<file>.toml`.
    pub path: &'static str,
    /// Sweep or training config.
    pub kind: ConfigKind,
    /// The file's contents.
    pub text: &'static str,
}

/// A shipped training config.
macro_rules! training {
    ($file:literal) => {
        ShippedConfig {
            path: concat!("configs/", $file),
            kind: ConfigKind::Training,
            text: include_str!(concat!("../../configs/", $file)),
        }
    };
}

/// Every shipped config whose robots are shipped too (the planar test arm's config reads its
/// URDF from the repository, so it is not among them).
pub const SHIPPED_CONFIGS: [ShippedConfig; 12] = [
    ShippedConfig {
        path: "configs/sweep.toml",
        kind: ConfigKind::Sweep,
        text: include_str!("../../configs/sweep.toml"),
    },
    ShippedConfig {
        path: "configs/sweep_agent7_base.toml",
        kind: ConfigKind::Sweep,
        text: include_str!("../../configs/sweep_agent7_base.toml"),
    },
    ShippedConfig {
        path: "configs/sweep_agent8_base.toml",
        kind: ConfigKind::Sweep,
        text: include_str!("../../configs/sweep_agent8_base.toml"),
    },
    training!("panda_reach_agent3.toml"),
    training!("panda_reach_agent4.toml"),
    training!("panda_reach_agent3_gain8.toml"),
    training!("panda_reach_agent3_gamma099.toml"),
    training!("panda_reach_agent3_obsnorm.toml"),
    training!("panda_reach_agent3_sigma037.toml"),
    training!("panda_reach_agent3_std037.toml"),
    training!("panda_reach_agent3_nullspace.toml"),
    training!("panda_reach_agent2_pos20.toml"),
];

/// The shipped config of `kind` that `path` names: `configs/<file>.toml` or the bare
/// `<file>.toml`.
pub fn find(kind: ConfigKind, path: &Path) -> Option<&'static ShippedConfig> {
    SHIPPED_CONFIGS.iter().filter(|c| c.kind == kind).find(|c| {
        let shipped = Path::new(c.path);
        shipped == path || shipped.file_name() == Some(path.as_os_str())
    })
}

/// The paths of the shipped configs of `kind`, comma-separated (for messages).
pub fn names(kind: ConfigKind) -> String {
    SHIPPED_CONFIGS.iter().filter(|c| c.kind == kind).map(|c| c.path).collect::<Vec<_>>().join(", ")
}

/// The text of the `kind` config `path` names, read from disk, else from the embedded copy,
/// and the path to name in messages (`<embedded>/configs/...` for an embedded one); a path
/// that is neither a file nor a shipped config is an error naming the option that gave it.
pub fn read_config(kind: ConfigKind, path: &Path) -> Result<(String, PathBuf)> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((text, path.to_owned())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => match find(kind, path) {
            Some(c) => Ok((c.text.to_owned(), PathBuf::from("<embedded>").join(c.path))),
            None => Err(Error::MissingInput {
                flag: kind.flag(),
                path: path.to_owned(),
                source: e,
                valid: format!("a file, or a config built into reachrl ({})", names(kind)),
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
        let sweep = ConfigKind::Sweep;
        assert!(
            find(sweep, Path::new("configs/sweep.toml")).is_some() && find(sweep, Path::new("sweep.toml")).is_some()
        );
        assert!(find(sweep, Path::new("other/sweep.toml")).is_none());
        assert!(find(ConfigKind::Training, Path::new("sweep.toml")).is_none(), "a sweep is no training config");
        assert!(find(ConfigKind::Training, Path::new("panda_reach_agent4.toml")).is_some());
        let (text, shown) = read_config(sweep, Path::new("configs/sweep.toml")).unwrap();
        assert!(text.contains("[[groups]]"));
        let embedded = Path::new("<embedded>/configs/sweep.toml");
        assert!(shown == Path::new("configs/sweep.toml") || shown == embedded, "{}", shown.display());
        assert!(read_config(sweep, Path::new("/nonexistent/configs/sweep.toml")).is_err(), "only shipped names");
        let err = read_config(sweep, Path::new("no_such_sweep.toml")).unwrap_err().to_string();
        assert!(err.starts_with("--sweep no_such_sweep.toml: ") && err.contains("configs/sweep.toml"), "{err}");
        let err = read_config(ConfigKind::Training, Path::new("x.toml")).unwrap_err().to_string();
        assert!(err.starts_with("--config x.toml: ") && !err.contains("sweep.toml"), "{err}");
    }
}
