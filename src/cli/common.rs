//! Pieces several subcommands share: robot selection, workspace loading, JSON output.

use std::path::{Path, PathBuf};

use crate::collision::SphereModel;
use crate::error::Result;
use crate::figure::number::thousands;
use crate::io::cache_dir::cache_dir;
use crate::robot::{load_robot, shipped, Robot};
use crate::workspace::cache::{load_or_sample, CacheStatus};
use crate::workspace::{Workspace, WorkspaceSpec};

/// The robots `--robot` names: `all` expands to the shipped robots.
pub fn robots(spec: &str) -> Result<Vec<Robot>> {
    robots_as(spec, |name| Ok(name.to_owned()))
}

/// The robots `--robot` names, each name (after `all` expands to the shipped robots) first
/// mapped by `map` (a profile's robot variants).
pub fn robots_as(spec: &str, map: impl Fn(&str) -> Result<String>) -> Result<Vec<Robot>> {
    let names: Vec<&str> = if spec == "all" { shipped::SHIPPED.iter().map(|r| r.name).collect() } else { vec![spec] };
    names.into_iter().map(|name| load_robot(&map(name)?)).collect()
}

/// Workspace sampling options.
#[derive(Debug, Clone, clap::Args)]
pub struct WorkspaceArgs {
    /// Joint vectors sampled per robot.
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u32).range(1000..))]
    pub samples: u32,
    /// Seed of the workspace draw.
    #[arg(long, default_value_t = 0)]
    pub workspace_seed: u32,
    /// Cache directory (default: $REACHRL_CACHE_DIR, $XDG_CACHE_HOME/reachrl or ~/.cache/reachrl).
    #[arg(long)]
    pub cache_dir: Option<PathBuf>,
}

impl WorkspaceArgs {
    /// The sampling spec for `robot`.
    pub fn spec(&self, robot: &Robot) -> WorkspaceSpec {
        WorkspaceSpec::for_robot(&robot.config, self.samples, self.workspace_seed)
    }

    /// The workspace of `robot`, from the cache when possible; with a collision model, only
    /// collision-free joint vectors are kept.
    pub fn load(&self, robot: &Robot, collision: Option<&SphereModel>) -> Result<(Workspace, CacheStatus, PathBuf)> {
        load_or_sample(&robot.chain, &self.spec(robot), collision, &self.cache())
    }

    /// The cache directory in force.
    pub fn cache(&self) -> PathBuf {
        cache_dir(self.cache_dir.as_ref())
    }
}

/// Checks a `--json` target before the work whose figures it will hold.
pub fn check_json(path: Option<&Path>) -> Result<()> {
    path.map_or(Ok(()), crate::io::json::check_writable)
}

/// Writes `value` to `path` when `--json` was given, and says so.
pub fn maybe_json<T: serde::Serialize>(path: Option<&Path>, value: &T) -> Result<()> {
    if let Some(p) = path {
        crate::io::json::write_json(p, value)?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}

/// The note `train` and `sweep run` print when a config's total steps are not a whole number of
/// iterations: training runs whole iterations, so it trains more steps than asked for.
pub fn rounding_note(cfg: &crate::config::TrainConfig) -> Option<String> {
    let rollout = cfg.rollout_len() as u64;
    let steps = cfg.total_steps();
    (!steps.is_multiple_of(rollout)).then(|| {
        format!(
            "note: {} steps is not a whole number of iterations of {} steps ({} envs × {} steps): training {} iterations = {} steps",
            thousands(steps),
            thousands(rollout),
            cfg.ppo.n_envs,
            cfg.ppo.n_steps,
            cfg.total_iterations(),
            thousands(cfg.total_iterations() * rollout)
        )
    })
}

/// The error of a flag whose value is outside `valid`.
fn invalid(what: &str, value: String, valid: &str) -> crate::error::Error {
    crate::error::Error::InvalidValue { what: what.into(), value, valid: valid.into() }
}

/// Checks that flag `what` is a finite number > 0.
pub fn check_positive(what: &str, v: f32) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(what, v.to_string(), "a finite number > 0"))
    }
}

/// Checks that flag `what` is a finite number >= 0.
pub fn check_non_negative(what: &str, v: f32) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(what, v.to_string(), "a finite number >= 0"))
    }
}

/// Checks that the count flag `what` is at least 1.
pub fn check_count(what: &str, n: usize) -> Result<()> {
    if n >= 1 {
        Ok(())
    } else {
        Err(invalid(what, n.to_string(), "1 or more"))
    }
}
