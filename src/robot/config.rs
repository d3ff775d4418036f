//! The robot config (`robot.toml`) that sits beside a URDF: which links bound the chain, where
//! off-chain joints are held, where `package://` paths point, and the workspace height range.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::io::fixed_array::{exact, exact_each};
use crate::io::names::is_plain_file_name;

/// Contents of a `robot.toml`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Short robot name used in tables and file names.
    pub name: String,
    /// The URDF file, relative to the config file.
    pub urdf: PathBuf,
    /// Link the chain starts at; poses are expressed in its frame.
    pub base_link: String,
    /// End-effector link.
    pub ee_link: String,
    /// Workspace height range [z_min, z_max] in metres (SPEC §3).
    #[serde(deserialize_with = "exact")]
    pub workspace_z: [f64; 2],
    /// Values (rad or m) at which joints off the base→end-effector chain are held. Off-chain
    /// joints not listed are held at 0, or at the nearest limit when 0 is outside their limits;
    /// `reachrl robot` prints every held value.
    #[serde(default)]
    pub fixed_joints: BTreeMap<String, f64>,
    /// `package://NAME/...` roots: package name → directory (relative to the config file).
    #[serde(default)]
    pub package_roots: BTreeMap<String, PathBuf>,
    /// The self-collision model and overrides of its allowed-collision matrix.
    #[serde(default)]
    pub collision: CollisionConfig,
}

/// The `[collision]` table of a robot config.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionConfig {
    /// The collision model file (relative to the config file), written by `reachrl collision
    /// fit`; without one the model is fitted to the URDF's own collision geometry and cached.
    pub model: Option<PathBuf>,
    /// Link pairs never to test, on top of the model's allowed-collision matrix.
    #[serde(default, deserialize_with = "exact_each")]
    pub allow: Vec<[String; 2]>,
    /// Link pairs to test even though the model's matrix allows them.
    #[serde(default, deserialize_with = "exact_each")]
    pub check: Vec<[String; 2]>,
}

impl RobotConfig {
    /// Parses and validates a config from TOML text; `path` names it in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self> {
        let cfg: RobotConfig =
            toml::from_str(text).map_err(|e| Error::Config { path: path.to_owned(), message: e.to_string() })?;
        if !is_plain_file_name(&cfg.name) {
            return Err(Error::Config {
                path: path.to_owned(),
                message: format!(
                    "key 'name' = {:?}: the name becomes part of cache file names; use {}",
                    cfg.name,
                    crate::io::names::VALID_NAME
                ),
            });
        }
        let [lo, hi] = cfg.workspace_z;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(Error::Config {
                path: path.to_owned(),
                message: format!("key 'workspace_z' = [{lo}, {hi}]: must be two finite numbers, min < max"),
            });
        }
        for (joint, v) in &cfg.fixed_joints {
            if !v.is_finite() {
                return Err(Error::Config {
                    path: path.to_owned(),
                    message: format!("key 'fixed_joints.{joint}' = {v}: must be a finite number"),
                });
            }
        }
        Ok(cfg)
    }

    /// The config a bare URDF gets: base = the URDF root, end-effector = its single leaf link,
    /// and the workspace z range of SPEC §3 for arms standing on a table.
    pub fn for_bare_urdf(name: String, urdf: PathBuf, base_link: String, ee_link: String) -> Self {
        RobotConfig {
            name,
            urdf,
            base_link,
            ee_link,
            workspace_z: [-0.1, 0.9],
            fixed_joints: BTreeMap::new(),
            package_roots: BTreeMap::new(),
            collision: CollisionConfig::default(),
        }
    }
}
