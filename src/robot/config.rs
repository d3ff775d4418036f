//! The robot config (`robot.toml`) that sits beside a URDF: which links bound the chain, where
//! off-chain joints are held, where `package://` paths point, and the workspace height range.
//! Only `urdf`, `base_link` and `ee_link` are required.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::io::fixed_array::{exact_each, exact_optional};
use crate::io::names::is_plain_file_name;

/// Contents of a `robot.toml`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Short robot name used in tables and file names (default: the URDF's file stem).
    #[serde(default)]
    pub name: String,
    /// The URDF file, relative to the config file.
    pub urdf: PathBuf,
    /// Link the chain starts at; poses are expressed in its frame.
    pub base_link: String,
    /// End-effector link.
    pub ee_link: String,
    /// Workspace height range [z_min, z_max] of the end effector in metres; without it, no
    /// height filter beyond the sampled workspace itself.
    #[serde(default, deserialize_with = "exact_optional")]
    pub workspace_z: Option<[f64; 2]>,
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
    /// The end effector's allowed height range (m): the config's, else unbounded.
    pub fn z_range(&self) -> [f64; 2] {
        self.workspace_z.unwrap_or([f64::NEG_INFINITY, f64::INFINITY])
    }

    /// Parses and validates a config from TOML text; `path` names it in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self> {
        let mut cfg: RobotConfig = toml::from_str(text).map_err(|e| Error::Config {
            path: path.to_owned(),
            message: crate::io::did_you_mean::with_hint(&e.to_string()),
        })?;
        if cfg.name.is_empty() {
            cfg.name = cfg.urdf.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        }
        if !is_plain_file_name(&cfg.name) {
            return Err(Error::Config {
                path: path.to_owned(),
                message: format!(
                    "key 'name' = {:?} (or the URDF's file stem when 'name' is not given): the name becomes part of cache file names; use {}",
                    cfg.name,
                    crate::io::names::VALID_NAME
                ),
            });
        }
        if let Some([lo, hi]) = cfg.workspace_z.filter(|[lo, hi]| !(lo.is_finite() && hi.is_finite() && lo < hi)) {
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
    /// no workspace height range.
    pub fn for_bare_urdf(name: String, urdf: PathBuf, base_link: String, ee_link: String) -> Self {
        RobotConfig {
            name,
            urdf,
            base_link,
            ee_link,
            workspace_z: None,
            fixed_joints: BTreeMap::new(),
            package_roots: BTreeMap::new(),
            collision: CollisionConfig::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urdf_base_and_end_effector_are_all_a_config_needs() {
        let path = Path::new("arm/robot.toml");
        let cfg =
            RobotConfig::from_toml("urdf = \"urdf/my_arm.urdf\"\nbase_link = \"b\"\nee_link = \"e\"\n", path).unwrap();
        assert_eq!(cfg.name, "my_arm", "named after the URDF's file stem");
        assert_eq!(cfg.workspace_z, None);
        assert_eq!(cfg.z_range(), [f64::NEG_INFINITY, f64::INFINITY], "no height filter");
        let with = RobotConfig::from_toml(
            "name = \"x\"\nurdf = \"a.urdf\"\nbase_link = \"b\"\nee_link = \"e\"\nworkspace_z = [0.0, 0.5]\n",
            path,
        )
        .unwrap();
        assert_eq!((with.name.as_str(), with.z_range()), ("x", [0.0, 0.5]));
        for missing in ["base_link = \"b\"\nee_link = \"e\"\n", "urdf = \"a.urdf\"\nee_link = \"e\"\n"] {
            let e = RobotConfig::from_toml(missing, path).unwrap_err().to_string();
            assert!(e.contains("robot.toml") && e.contains("missing field"), "{e}");
        }
    }
}
