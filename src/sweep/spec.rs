//! A sweep file (`configs/sweep.toml`) and its expansion into training configs: robots × tasks ×
//! each group's agents and collision switch, every run getting the `[base]` keys. Runs are named
//! `<robot>-<task>-a<agent>` (`-coll` with collisions on), in the thesis's table order.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::config::TrainConfig;
use crate::env::Task;
use crate::error::{Error, Result};

/// Agents and the collision switch shared by a block of runs.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Group {
    /// Agents 1–4.
    pub agents: Vec<u8>,
    /// Self-collision penalty and termination.
    #[serde(default)]
    pub collisions: bool,
}

/// Contents of a sweep file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Robots (shipped names or paths relative to the sweep file).
    pub robots: Vec<String>,
    /// Tasks.
    pub tasks: Vec<Task>,
    /// Blocks of agents, each with its collision switch.
    pub groups: Vec<Group>,
    /// Training-config keys every run gets (any key but name, robot, task, agent, collisions).
    #[serde(default)]
    pub base: toml::Table,
}

/// One run of a sweep.
#[derive(Clone, Debug)]
pub struct SweepRun {
    /// Position in the sweep (the Slurm array index).
    pub index: usize,
    /// The run's config (its `name` is the run directory's name).
    pub config: TrainConfig,
}

/// An expanded sweep.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The sweep's name (the file's stem).
    pub name: String,
    /// The sweep file.
    pub path: PathBuf,
    /// Every run, in order.
    pub runs: Vec<SweepRun>,
}

const RESERVED: [&str; 5] = ["name", "robot", "task", "agent", "collisions"];

/// The short name a robot gets in run names: a shipped name, or its directory's or file's stem.
pub fn robot_label(robot: &str) -> String {
    let p = Path::new(robot);
    let stem = if p.file_name().and_then(|f| f.to_str()) == Some("robot.toml") { p.parent() } else { Some(p) };
    stem.and_then(|s| s.file_stem()).map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| robot.to_owned())
}

impl Sweep {
    /// Reads (from disk, else the shipped copy of that name: [`crate::config::shipped`]) and
    /// expands the sweep file `--sweep` names, validating every run's config.
    pub fn load(given: &Path) -> Result<Self> {
        Self::load_as(given, None)
    }

    /// [`Sweep::load`] with every run under `profile` where given (`--profile`; it replaces a
    /// `profile` key of the file's `[base]`).
    pub fn load_as(given: &Path, profile: Option<crate::config::profile::Profile>) -> Result<Self> {
        Self::load_with(given, profile, &[])
    }

    /// [`Sweep::load_as`] with `set` (`sweep run --set`) applied to every run's config after
    /// the file's `[base]`; the keys the sweep sets per run cannot be set.
    pub fn load_with(
        given: &Path,
        profile: Option<crate::config::profile::Profile>,
        set: &[crate::config::overrides::Assignment],
    ) -> Result<Self> {
        let (text, shown) = crate::config::shipped::read_config(crate::config::shipped::ConfigKind::Sweep, given)?;
        let path = shown.as_path();
        let file: SweepFile = toml::from_str(&text).map_err(|e| Error::Config {
            path: path.to_owned(),
            message: crate::io::did_you_mean::with_hint(&e.to_string()),
        })?;
        if let Some(k) = file.base.keys().find(|k| RESERVED.contains(&k.as_str())) {
            return Err(Error::Config {
                path: path.to_owned(),
                message: format!(
                    "key 'base.{k}': the sweep sets {} per run; remove it from [base]",
                    RESERVED.join(", ")
                ),
            });
        }
        if let Some(a) = set.iter().find(|a| RESERVED.contains(&a.key.as_str())) {
            return Err(Error::InvalidValue {
                what: format!("--set {}", a.key),
                value: a.value.to_string(),
                valid: format!(
                    "a key the sweep does not set per run (it sets {}; choose runs with --only)",
                    RESERVED.join(", ")
                ),
            });
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut runs = Vec::new();
        for group in &file.groups {
            for robot in &file.robots {
                for task in &file.tasks {
                    for &agent in &group.agents {
                        let mut t = file.base.clone();
                        crate::config::overrides::apply(&mut t, set, path)?;
                        let task_name = match task {
                            Task::Reach => "reach",
                            Task::Pose => "pose",
                        };
                        let label = robot_label(robot);
                        let name =
                            format!("{label}-{task_name}-a{agent}{}", if group.collisions { "-coll" } else { "" });
                        let resolved = match crate::robot::shipped::find(robot) {
                            Some(_) => robot.clone(),
                            None if Path::new(robot).is_relative() => dir.join(robot).display().to_string(),
                            None => robot.clone(),
                        };
                        t.insert("name".into(), name.clone().into());
                        t.insert("robot".into(), resolved.into());
                        t.insert("task".into(), task_name.into());
                        t.insert("agent".into(), (agent as i64).into());
                        t.insert("collisions".into(), group.collisions.into());
                        if let Some(p) = profile {
                            let value = toml::Value::try_from(p).map_err(|e| Error::Config {
                                path: path.to_owned(),
                                message: format!("run '{name}': profile: {e}"),
                            })?;
                            t.insert("profile".into(), value);
                        }
                        let text = toml::to_string(&t).map_err(|e| Error::Config {
                            path: path.to_owned(),
                            message: format!("run '{name}': {e}"),
                        })?;
                        let config = TrainConfig::parse(&text, path).map_err(|e| Error::Config {
                            path: path.to_owned(),
                            message: format!(
                                "run '{name}': {}",
                                e.to_string().trim_start_matches(&format!("{}: ", path.display()))
                            ),
                        })?;
                        runs.push(SweepRun { index: runs.len(), config });
                    }
                }
            }
        }
        let mut names: Vec<&str> = runs.iter().map(|r| r.config.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::Config {
                path: path.to_owned(),
                message: format!("run '{}' appears twice: robots, tasks and each group's agents must not repeat", w[0]),
            });
        }
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "sweep".into());
        Ok(Sweep { name, path: path.to_owned(), runs })
    }

    /// Whether the sweep is the built-in copy of a shipped one (no file on disk).
    pub fn is_embedded(&self) -> bool {
        self.path.starts_with("<embedded>")
    }

    /// The runs whose name matches `pattern` (see [`glob_match`]; no pattern: all).
    pub fn select(&self, pattern: Option<&str>) -> Vec<&SweepRun> {
        self.runs.iter().filter(|r| pattern.is_none_or(|p| glob_match(p, &r.config.name))).collect()
    }
}

/// Whether `text` matches `pattern` as a whole, where `*` stands for any run of characters and
/// every other character for itself: a pattern without `*` matches only the name it spells
/// (`panda-reach-a3` is not `panda-reach-a3-coll`).
pub fn glob_match(pattern: &str, text: &str) -> bool {
    if !pattern.contains('*') {
        return text == pattern;
    }
    let parts: Vec<&str> = pattern.split('*').collect();
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !text.starts_with(first) || !text[first.len()..].ends_with(last) {
        return false;
    }
    let mut rest = &text[first.len()..text.len() - last.len()];
    for mid in &parts[1..parts.len() - 1] {
        match rest.find(mid) {
            Some(i) => rest = &rest[i + mid.len()..],
            None => return false,
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_patterns() {
        assert!(glob_match("panda-reach-a3", "panda-reach-a3"));
        assert!(!glob_match("panda-reach-a3", "panda-reach-a3-coll"), "no star: the whole name");
        assert!(!glob_match("panda", "panda-reach-a3"));
        assert!(glob_match("panda*", "panda-reach-a3"));
        assert!(glob_match("*", "ur5-pose-a4"));
        assert!(glob_match("panda-*-a3", "panda-reach-a3"));
        assert!(glob_match("*-coll", "ur5-pose-a4-coll"));
        assert!(!glob_match("*-coll", "ur5-pose-a4"));
        assert!(glob_match("*reach*a1", "jaco7-reach-a1"));
        assert!(!glob_match("jaco6*a1", "jaco7-reach-a1"));
    }

    #[test]
    fn robot_labels() {
        assert_eq!(robot_label("panda"), "panda");
        assert_eq!(robot_label("../robots/planar2"), "planar2");
        assert_eq!(robot_label("x/my_arm/robot.toml"), "my_arm");
        assert_eq!(robot_label("arm.urdf"), "arm");
    }
}
