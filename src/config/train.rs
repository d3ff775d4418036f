//! `configs/<name>.toml`: what one training run does. Every key has the thesis's value as its
//! default; unknown keys are rejected with their path, invalid values with the valid range.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::agent::Agent;
use crate::env::params::{Base, JointLimitParams};
use crate::env::{Control, EnvParams, RewardWeights, Task};
use crate::error::{Error, Result};
use crate::io::did_you_mean::with_hint;
use crate::plan::agent8::PlannerParams;
use crate::policy::matmul::Precision;

/// `[env]`: the task's numbers.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvSection {
    /// Control period (s).
    pub dt: f32,
    /// DLS damping k.
    pub damping: f32,
    /// DLS task-space gain K (1/s).
    pub gain: f32,
    /// Steps per episode.
    pub episode_len: u32,
    /// Reward coefficients.
    pub reward: RewardWeights,
    /// The base controller the hybrid agents (3, 4) correct and observe: `"dls"` (Agent 5, the
    /// thesis's pseudo-inverse), `"nullspace"` (Agent 6: DLS with joint-limit handling) or
    /// `"planner"` (Agent 8: each episode's planned joint path, then Agent 6 with the damper
    /// where `[env.damper]` sets it; `docs/agent8.md`).
    #[serde(with = "crate::agent::base_name")]
    pub base: Agent,
    /// Agent 6's parameters, used with `base = "nullspace"` (`docs/agent6.md`).
    pub joint_limits: JointLimitParams,
    /// Bound (rad/s) on the action and on the commanded velocity (0: the joints' limits only;
    /// the thesis author's code: 1). See `EnvParams::action_bound`.
    pub action_bound: f32,
    /// Reach: the error is divided by `far_error_divisor` beyond this distance (m) before the
    /// DLS solve (0: never; the thesis author's Agent 5: 0.5 and 3).
    pub far_error_distance: f32,
    /// See `far_error_distance`.
    pub far_error_divisor: f32,
    /// How commands become motion and velocity readings: `{ kind = "kinematic" }` (the
    /// thesis's text), or `{ kind = "servo", displacement, displacement_carry, readback,
    /// readback_carry }`, a position servo's fitted response (`src/env/actuator.rs`,
    /// `tools/fit_servo.py`).
    pub actuator: crate::env::Actuator,
    /// Also observe the end-effector and target positions (`x_ee`, `x_target`), as the thesis
    /// author's code does.
    pub observe_positions: bool,
    /// Pose task: the orientation error the base controller tracks, `"rotation-vector"` or
    /// `"rpy"` (the thesis author's KDL roll, pitch, yaw).
    pub orientation_error: crate::env::params::OrientationError,
    /// The self-collision velocity damper on the base controller's velocity, `{ influence,
    /// safety, gain }` (m, m, m/s; Agent 7's are 0.03, 0.01, 1 with `base = "nullspace"`;
    /// `docs/agent7.md`); off by default. CPU backend only.
    pub damper: crate::env::DamperParams,
    /// Self-collision distances for learned agents, `{ observe, gradient, penalty, range }`:
    /// observe the `observe` smallest tested-pair distances and (`gradient`) the smallest's
    /// joint-space gradient, and lose `penalty·(1 − d_min/range)` while a pair is within `range`
    /// (m; `src/env/proximity.rs`). Off by default. CPU backend only.
    pub proximity: crate::env::ProximityParams,
    /// Agent 8's settings, used with `base = "planner"`: `{ restarts, speed }` (IK starts per
    /// episode; the share of the joint speed limits the path is followed at). Written out only
    /// where they differ from the defaults.
    #[serde(skip_serializing_if = "PlannerSection::is_default")]
    pub planner: PlannerSection,
}

/// `[env.planner]`: Agent 8's settings for a learned agent on its base.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSection {
    /// IK starts per episode: the episode's start, then workspace configurations.
    pub restarts: usize,
    /// The share of each joint's speed limit the path is followed at, in (0, 1].
    pub speed: f32,
}

impl Default for PlannerSection {
    fn default() -> Self {
        let p = PlannerParams::default();
        PlannerSection { restarts: p.restarts, speed: p.speed }
    }
}

impl PlannerSection {
    /// Whether these are the defaults (`eval --agent planner`'s).
    pub fn is_default(&self) -> bool {
        *self == PlannerSection::default()
    }

    /// The planner's parameters: these, the rest at Agent 8's defaults.
    pub fn params(&self) -> PlannerParams {
        PlannerParams { restarts: self.restarts, speed: self.speed, ..PlannerParams::default() }
    }
}

impl Default for EnvSection {
    fn default() -> Self {
        let p = EnvParams::new(Task::Reach, Control::Hybrid);
        EnvSection {
            dt: p.dt,
            damping: p.damping,
            gain: p.gain,
            episode_len: p.episode_len,
            reward: p.reward,
            base: Agent::Pinv,
            joint_limits: JointLimitParams::default(),
            action_bound: p.action_bound,
            far_error_distance: p.far_error_distance,
            far_error_divisor: p.far_error_divisor,
            actuator: p.actuator,
            observe_positions: p.observe_positions,
            orientation_error: p.orientation_error,
            damper: p.damper,
            proximity: p.proximity,
            planner: PlannerSection::default(),
        }
    }
}

/// `[ppo]`: Table 6.2 and Stable-Baselines3's PPO defaults.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PpoSection {
    /// Parallel environments.
    pub n_envs: usize,
    /// Steps per environment per rollout.
    pub n_steps: usize,
    /// Minibatch size.
    pub batch_size: usize,
    /// Passes over each rollout.
    pub epochs: usize,
    /// Adam learning rate.
    pub learning_rate: f32,
    /// Adam epsilon.
    pub adam_eps: f32,
    /// Discount γ.
    pub gamma: f32,
    /// GAE λ.
    pub gae_lambda: f32,
    /// Surrogate clip ε.
    pub clip_range: f32,
    /// Value-loss coefficient.
    pub vf_coef: f32,
    /// Entropy coefficient.
    pub ent_coef: f32,
    /// Global gradient-norm limit.
    pub max_grad_norm: f32,
    /// Hidden layer widths of both networks.
    pub hidden: Vec<usize>,
    /// Initial log standard deviation of the actions.
    pub log_std_init: f32,
    /// Normalise observations with running statistics (SB3's `VecNormalize`, clip 10); off in
    /// the thesis's setting.
    pub normalize_observations: bool,
}

impl Default for PpoSection {
    fn default() -> Self {
        PpoSection {
            n_envs: 100,
            n_steps: 1000,
            batch_size: 2048,
            epochs: 10,
            learning_rate: 3e-4,
            adam_eps: 1e-5,
            gamma: 0.95,
            gae_lambda: 0.95,
            clip_range: 0.2,
            vf_coef: 0.5,
            ent_coef: 0.0,
            max_grad_norm: 0.5,
            hidden: vec![128, 128, 128],
            log_std_init: 0.0,
            normalize_observations: false,
        }
    }
}

/// `[curriculum]`: when the curriculum moves on to the next region.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurriculumSection {
    /// Training steps between curriculum evaluations.
    pub eval_every: u64,
    /// Episodes per curriculum evaluation.
    pub eval_episodes: usize,
    /// Move on when the evaluation's MAE is below this (cm) …
    pub max_mae_cm: f64,
    /// … and its MJV below this (rad/s).
    pub max_mjv: f64,
    /// With self-collisions on: move on every this many steps instead.
    pub collision_every: u64,
}

impl Default for CurriculumSection {
    fn default() -> Self {
        CurriculumSection {
            eval_every: 2_000_000,
            eval_episodes: 500,
            max_mae_cm: 5.0,
            max_mjv: 0.15,
            collision_every: 3_000_000,
        }
    }
}

/// `[workspace]`: the point set episodes are drawn from.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorkspaceSection {
    /// Joint vectors sampled.
    pub samples: u32,
    /// Seed of the draw (also fixes the test episodes).
    pub seed: u32,
    /// Instead of sampling: a fixed point-set folder (`W1.csv` … `W4.csv`, `test_episodes.csv`;
    /// e.g. `data/thesis-code/panda` with `robots/thesis-code/panda`), relative to the config.
    /// Each curriculum region draws from its file, the test episodes are the folder's. `""`:
    /// sample, also under a profile that has point sets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point_set: Option<String>,
    /// Sampled workspace only: each curriculum region keeps this many of its points, drawn once
    /// with `seed`, and the test episodes pair points of the last region's (the shape of the
    /// thesis author's point sets: 36 for the UR5); 0: every point.
    pub points_per_region: usize,
}

impl WorkspaceSection {
    /// The point-set folder, if episodes come from one (`""` samples).
    pub fn point_set(&self) -> Option<&str> {
        self.point_set.as_deref().filter(|s| !s.is_empty())
    }
}

impl Default for WorkspaceSection {
    fn default() -> Self {
        WorkspaceSection { samples: 200_000, seed: 0, point_set: None, points_per_region: 0 }
    }
}

/// `[checkpoint]`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CheckpointSection {
    /// Iterations between checkpoints (and always at the end).
    pub every: u32,
    /// Checkpoints kept on disk.
    pub keep: usize,
}

impl Default for CheckpointSection {
    fn default() -> Self {
        CheckpointSection { every: 5, keep: 2 }
    }
}

/// `[eval]`: the final evaluation.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalSection {
    /// Test episodes (at most 1000).
    pub episodes: usize,
    /// Switching radius (m): inside it hybrid agents use the DLS velocity alone.
    pub switching_radius: f32,
    /// Read a collided episode's final speed as 0, the arm stopped at the contact as the thesis
    /// author's physics stops it (`profile = "thesis-code"`).
    pub stopped_at_contact: bool,
}

impl Default for EvalSection {
    fn default() -> Self {
        EvalSection { episodes: 1000, switching_radius: 0.05, stopped_at_contact: false }
    }
}

/// One training run.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Run name (the run directory's name); defaults to the config file's stem.
    #[serde(default)]
    pub name: String,
    /// `default` or `thesis-code`: the latter fills in every key this file leaves out with the
    /// thesis author's setting (`src/config/profile.rs`; a key set here wins) and maps a
    /// shipped robot to its variant in `robots/thesis-code/`.
    #[serde(default)]
    pub profile: super::profile::Profile,
    /// Robot: shipped name, robot directory, robot.toml or URDF (paths relative to the config).
    pub robot: String,
    /// Reach or pose.
    pub task: Task,
    /// Agent 1–4 (`agent = n`).
    #[serde(with = "crate::agent::trained_number")]
    pub agent: Agent,
    /// Self-collision penalty and termination.
    #[serde(default)]
    pub collisions: bool,
    /// Environment steps to train; defaults to 18 M (hybrid) or 33 M (pure RL).
    #[serde(default)]
    pub total_steps: Option<u64>,
    /// Seed of initialisation, sampling and resets.
    #[serde(default)]
    pub seed: u32,
    /// Worker threads.
    #[serde(default = "default_threads")]
    pub threads: usize,
    /// Where the environments run (`cpu`, `gpu`, `gpu-software`, `auto`); the policy and the
    /// PPO update run on the CPU.
    #[serde(default = "default_backend")]
    pub backend: crate::backend::BackendKind,
    /// Operand precision of the networks' matrix products (`fp32` or `bf16`, fp32 accumulation
    /// either way); by default the fastest this processor has. A run directory's config holds
    /// the precision the run resolved to, so that it resumes in the same one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub precision: Option<Precision>,
    /// Task numbers.
    #[serde(default)]
    pub env: EnvSection,
    /// PPO settings.
    #[serde(default)]
    pub ppo: PpoSection,
    /// Curriculum schedule (agents 2 and 4).
    #[serde(default)]
    pub curriculum: CurriculumSection,
    /// Workspace sampling.
    #[serde(default)]
    pub workspace: WorkspaceSection,
    /// Checkpointing.
    #[serde(default)]
    pub checkpoint: CheckpointSection,
    /// Final evaluation.
    #[serde(default)]
    pub eval: EvalSection,
}

fn default_backend() -> crate::backend::BackendKind {
    crate::backend::BackendKind::Cpu
}

fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(2, |n| n.get())
}

impl TrainConfig {
    /// Reads (from disk, else the shipped copy of that name: [`super::shipped`]), parses and
    /// validates the config `--config` names; relative robot paths become relative to its folder.
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_as(path, None)
    }

    /// [`TrainConfig::load`] under `profile` where given (`--profile`), else under the file's
    /// own `profile` key.
    pub fn load_as(path: &Path, profile: Option<super::profile::Profile>) -> Result<Self> {
        Self::load_with(path, profile, &[])
    }

    /// [`TrainConfig::load_as`] with `--set` overrides applied to the file's keys first.
    pub fn load_with(
        path: &Path,
        profile: Option<super::profile::Profile>,
        set: &[super::overrides::Assignment],
    ) -> Result<Self> {
        let (text, shown) = super::shipped::read_config(super::shipped::ConfigKind::Training, path)?;
        let text = super::overrides::apply_to_text(&text, set, &shown)?;
        let mut cfg = Self::parse_as(&text, &shown, profile)?;
        if cfg.name.is_empty() {
            cfg.name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
        }
        if crate::robot::shipped::find(&cfg.robot).is_none() {
            let p = Path::new(&cfg.robot);
            if p.is_relative() {
                cfg.robot = path.parent().unwrap_or(Path::new(".")).join(p).display().to_string();
            }
        }
        if let Some(set) = cfg.workspace.point_set.as_mut().filter(|s| !s.is_empty()) {
            if Path::new(set.as_str()).is_relative() {
                *set = path.parent().unwrap_or(Path::new(".")).join(&*set).display().to_string();
            }
        }
        Ok(cfg)
    }

    /// Parses and validates TOML text; `path` names it in errors. A `profile` fills in the
    /// keys the text leaves out before the keys are read.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        Self::parse_as(text, path, None)
    }

    /// [`TrainConfig::parse`] under `profile` where given (`--profile`), else under the text's
    /// own `profile` key.
    pub fn parse_as(text: &str, path: &Path, profile: Option<super::profile::Profile>) -> Result<Self> {
        let bad = |message: String| Error::Config { path: path.to_owned(), message: with_hint(&message) };
        let mut table: toml::Table = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
        let named = match (profile, table.get("profile")) {
            (Some(p), _) => p,
            (None, None) => super::profile::Profile::Default,
            (None, Some(v)) => v.clone().try_into().map_err(|e: toml::de::Error| bad(format!("profile: {e}")))?,
        };
        let cfg: TrainConfig = if named == super::profile::Profile::Default && table.get("profile").is_none() {
            toml::from_str(text).map_err(|e| bad(e.to_string()))?
        } else {
            named.fill(&mut table)?;
            table.insert("profile".into(), toml::Value::try_from(named).map_err(|e| bad(e.to_string()))?);
            table.try_into().map_err(|e: toml::de::Error| bad(e.to_string()))?
        };
        cfg.validate(path)?;
        Ok(cfg)
    }

    /// Environment steps this run trains for.
    pub fn total_steps(&self) -> u64 {
        self.total_steps.unwrap_or_else(|| self.agent.default_steps())
    }

    /// The per-environment parameters.
    pub fn env_params(&self) -> EnvParams {
        let mut p = EnvParams::new(self.task, self.agent.control());
        p.dt = self.env.dt;
        p.damping = self.env.damping;
        p.gain = self.env.gain;
        p.episode_len = self.env.episode_len;
        p.reward = self.env.reward;
        p.collisions = self.collisions;
        p.action_bound = self.env.action_bound;
        p.far_error_distance = self.env.far_error_distance;
        p.far_error_divisor = self.env.far_error_divisor;
        p.actuator = self.env.actuator;
        p.observe_positions = self.env.observe_positions;
        p.orientation_error = self.env.orientation_error;
        p.damper = self.env.damper;
        p.proximity = self.env.proximity;
        p.base = match self.env.base {
            // Agent 8 hands over to Agent 6 at the goal.
            Agent::Nullspace | Agent::Planner => Base::Nullspace(self.env.joint_limits),
            _ => Base::Dls,
        };
        p
    }

    /// Samples per rollout (n_envs × n_steps; validation has checked that it fits).
    pub fn rollout_len(&self) -> usize {
        self.ppo.n_envs * self.ppo.n_steps
    }

    /// Iterations the run takes: total steps over the rollout length, rounded up.
    pub fn total_iterations(&self) -> u64 {
        self.total_steps().div_ceil(self.rollout_len() as u64)
    }

    /// The config as TOML, with every default written out (stored in the run directory).
    /// Under a profile, a shipped arm's variant and its point set are written as the arm's name
    /// and left out, as the profile fills them in again wherever the checkout lies.
    pub fn to_toml(&self) -> String {
        let mut c = self.clone();
        for arm in crate::robot::shipped::SHIPPED.iter().map(|r| r.name) {
            if self.profile == super::profile::Profile::Default
                || self.profile.robot(arm).ok() != Some(self.robot.clone())
            {
                continue;
            }
            c.robot = arm.to_owned();
            let filled = self.profile.point_set().ok().flatten().map(|set| set.join(arm).display().to_string());
            if c.workspace.point_set.is_some() && c.workspace.point_set == filled {
                c.workspace.point_set = None;
            }
        }
        toml::to_string_pretty(&c).unwrap_or_default()
    }
}

/// The run directory of a run named `name`: `<runs_dir>/<name>`, refused when the name is not
/// one plain path component (it would write outside `runs_dir`).
pub fn run_dir(runs_dir: &Path, name: &str) -> Result<PathBuf> {
    crate::io::names::check_file_name("run name", name)?;
    Ok(runs_dir.join(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TrainConfig> {
        TrainConfig::parse(text, Path::new("configs/x.toml"))
    }

    #[test]
    fn defaults_are_the_thesis_settings() {
        let c = parse("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n").unwrap();
        assert_eq!(c.total_steps(), 18_000_000);
        assert_eq!((c.ppo.n_envs, c.ppo.n_steps, c.ppo.batch_size, c.ppo.epochs), (100, 1000, 2048, 10));
        assert_eq!((c.ppo.gamma, c.ppo.gae_lambda, c.ppo.clip_range, c.ppo.learning_rate), (0.95, 0.95, 0.2, 3e-4));
        assert_eq!(c.ppo.hidden, vec![128, 128, 128]);
        assert_eq!(parse("robot = \"panda\"\ntask = \"pose\"\nagent = 1\n").unwrap().total_steps(), 33_000_000);
    }

    #[test]
    fn bad_keys_and_values_are_named() {
        let e =
            parse("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n[ppo]\nbatchsize = 64\n").unwrap_err().to_string();
        assert!(e.contains("configs/x.toml") && e.contains("batchsize"), "{e}");
        let e = parse("robot = \"panda\"\ntask = \"reach\"\nagent = 7\n").unwrap_err().to_string();
        assert!(e.contains("agent = 7") && e.contains("valid agents"), "{e}");
        let e = parse("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n[ppo]\ngamma = 1.5\n").unwrap_err().to_string();
        assert!(e.contains("ppo.gamma") && e.contains("(0, 1]"), "{e}");
        let e = parse("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n[ppo]\nn_envs = 2\nn_steps = 10\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("ppo.batch_size") && e.contains("= 20"), "{e}");
        let e = parse("robot = \"panda\"\ntask = \"walk\"\nagent = 3\n").unwrap_err().to_string();
        assert!(e.contains("walk"), "{e}");
        let damper = |d: &str| parse(&format!("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n[env]\ndamper = {d}\n"));
        let e = damper("{ influence = 0.01, safety = 0.02, gain = 1.0 }").unwrap_err().to_string();
        assert!(e.contains("env.damper.influence") && e.contains("above env.damper.safety = 0.02"), "{e}");
        let e = damper("{ influence = 0.03, safety = 0.01 }").unwrap_err().to_string();
        assert!(e.contains("env.damper.gain"), "{e}");
        let on = damper("{ influence = 0.03, safety = 0.01, gain = 1.0 }").unwrap().env_params();
        assert_eq!(on.damper, crate::env::DamperParams::AGENT7);
        assert!(on.needs_spheres() && !on.collisions);
    }

    /// `base = "planner"`: Agent 6 after the hand-over, the planner's settings checked, and a
    /// config without it written as before.
    #[test]
    fn the_planned_base_is_checked_and_written_only_where_set() {
        let planned = |agent: u8, planner: &str| {
            parse(&format!(
                "robot = \"panda\"\ntask = \"reach\"\nagent = {agent}\n[env]\nbase = \"planner\"\n{planner}"
            ))
        };
        let c = planned(3, "").unwrap();
        assert!(matches!(c.env_params().base, Base::Nullspace(_)));
        assert_eq!(c.env.planner.params(), PlannerParams::default());
        assert!(c.to_toml().contains("base = \"planner\"") && !c.to_toml().contains("[env.planner]"));
        let c = planned(4, "[env.planner]\nspeed = 0.5\n").unwrap();
        assert_eq!(c.env.planner.params().speed, 0.5);
        assert_eq!(TrainConfig::parse(&c.to_toml(), Path::new("x.toml")).unwrap().env.planner, c.env.planner);
        let e = planned(1, "").unwrap_err().to_string();
        assert!(e.contains("env.base") && e.contains("hybrid agent"), "{e}");
        let e = planned(3, "[env.planner]\nspeed = 1.5\n").unwrap_err().to_string();
        assert!(e.contains("env.planner.speed") && e.contains("(0, 1]"), "{e}");
        let e = planned(3, "[env.planner]\nrestarts = 0\n").unwrap_err().to_string();
        assert!(e.contains("env.planner.restarts"), "{e}");
        let e = planned(3, "[env.planner]\nspeeds = 0.5\n").unwrap_err().to_string();
        assert!(e.contains("speeds"), "{e}");
        let plain = parse("robot = \"panda\"\ntask = \"reach\"\nagent = 3\n").unwrap();
        assert!(!plain.to_toml().contains("planner"));
    }
}
