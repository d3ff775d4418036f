//! `--set key=value`: one config key changed from the command line (or the Python package) by
//! its dotted path, before the config is read, so it is checked like the file's own keys:
//! `--set env.reward.velocity=0`, `--set ppo.hidden=[64,64]`, `--set env.base=nullspace`. The
//! value is read as a TOML value, else taken as a string.

use std::path::Path;
use std::str::FromStr;

use crate::error::{Error, Result};

/// One `key=value` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// The dotted key, e.g. `env.reward.velocity`.
    pub key: String,
    /// The value.
    pub value: toml::Value,
}

impl Assignment {
    /// `key` set to `value`.
    pub fn new(key: impl Into<String>, value: impl Into<toml::Value>) -> Self {
        Assignment { key: key.into(), value: value.into() }
    }
}

impl FromStr for Assignment {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (key, value) = s
            .split_once('=')
            .ok_or_else(|| format!("'{s}' is not key=value (e.g. env.reward.velocity=0 or ppo.hidden=[64,64])"))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(format!("'{key}' is not a dotted config key (e.g. env.reward.velocity)"));
        }
        let text = value.trim();
        // A TOML value where it parses as one (numbers, booleans, arrays, quoted strings), else
        // the bare text as a string (`env.base=nullspace`).
        let value = toml::from_str::<toml::Table>(&format!("v = {text}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(text.to_owned()));
        Ok(Assignment { key: key.to_owned(), value })
    }
}

/// Sets every assignment in `table`, creating the tables on a key's path; `path` names the
/// config in errors.
pub fn apply(table: &mut toml::Table, assignments: &[Assignment], path: &Path) -> Result<()> {
    for a in assignments {
        let parts: Vec<&str> = a.key.split('.').collect();
        let (last, tables) = parts.split_last().expect("a key has one part at least");
        let mut t = &mut *table;
        for (i, part) in tables.iter().enumerate() {
            let entry = t.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            t = entry.as_table_mut().ok_or_else(|| Error::Config {
                path: path.to_owned(),
                message: format!("--set {}: '{}' is a value, not a table of keys", a.key, parts[..=i].join(".")),
            })?;
        }
        t.insert(last.to_string(), a.value.clone());
    }
    Ok(())
}

/// The config text `text` with the assignments applied (unchanged without any).
pub fn apply_to_text(text: &str, assignments: &[Assignment], path: &Path) -> Result<String> {
    if assignments.is_empty() {
        return Ok(text.to_owned());
    }
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| Error::Config { path: path.to_owned(), message: e.to_string() })?;
    apply(&mut table, assignments, path)?;
    Ok(toml::to_string(&table).expect("a TOML table serialises"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_toml_else_as_strings() {
        let a: Assignment = "env.reward.velocity=0".parse().unwrap();
        assert_eq!(a, Assignment::new("env.reward.velocity", 0));
        let a: Assignment = "ppo.hidden = [64, 64]".parse().unwrap();
        assert_eq!(a.value, toml::Value::Array(vec![64.into(), 64.into()]));
        let a: Assignment = "env.base=nullspace".parse().unwrap();
        assert_eq!(a.value, toml::Value::String("nullspace".into()));
        let a: Assignment = "collisions=true".parse().unwrap();
        assert_eq!(a.value, toml::Value::Boolean(true));
        assert!("env.reward.velocity".parse::<Assignment>().unwrap_err().contains("key=value"));
        assert!("env..x=1".parse::<Assignment>().unwrap_err().contains("dotted"));
    }

    #[test]
    fn keys_land_in_their_tables_and_a_value_on_the_path_is_an_error() {
        let text = "robot = \"panda\"\n[env]\ndt = 0.01\n";
        let set = ["env.reward.velocity=0.5".parse().unwrap(), "seed=4".parse().unwrap()];
        let out: toml::Table = toml::from_str(&apply_to_text(text, &set, Path::new("c.toml")).unwrap()).unwrap();
        assert_eq!(out["env"]["reward"]["velocity"].as_float(), Some(0.5));
        assert_eq!(out["env"]["dt"].as_float(), Some(0.01));
        assert_eq!(out["seed"].as_integer(), Some(4));
        let bad = ["robot.name=x".parse().unwrap()];
        let err = apply_to_text(text, &bad, Path::new("c.toml")).unwrap_err().to_string();
        assert!(err.contains("c.toml") && err.contains("'robot' is a value"), "{err}");
    }
}
