//! Profiles: named ways to run the thesis. `default` is this program's reading of the thesis's
//! text (sampled workspaces, every link pair, its own Agent 5); `thesis-code` runs as the thesis
//! author's code ran, as far as that is expressible (`docs/thesis_tables.md`, section "What the
//! thesis's numbers depend on"): the robot variants of `robots/thesis-code/`, the author's fixed
//! point sets and test episodes (`data/thesis-code/`), the ±1 rad/s action bound, the author's
//! error scaling and near-undamped pseudo-inverse, PyBullet's position servo as a fitted
//! actuator model, the end-effector and target positions in the observation, γ = 0.99 and the
//! author's curriculum check period, and collided episodes read with the arm stopped at the
//! contact. Each setting is also a flag or key of its own, so one can be switched alone: in a
//! training config, `profile = "thesis-code"` fills in every key the file leaves out
//! ([`Profile::fill`]), and a key the file sets wins.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::env::params::OrientationError;
use crate::env::{Actuator, Control, EnvParams, ServoModel, Task};
use crate::error::{Error, Result};

/// A named way to run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Profile {
    /// The thesis's text as this program reads it.
    #[default]
    Default,
    /// The thesis author's code as far as expressible.
    ThesisCode,
}

/// The author's bound on commanded joint velocities (rad/s).
pub const AUTHOR_ACTION_BOUND: f32 = 1.0;

/// The author's Agent 5 divides the reach error by 3 beyond 0.5 m.
pub const AUTHOR_FAR_ERROR: (f32, f32) = (0.5, 3.0);

/// The DLS damping standing in for the author's undamped pseudo-inverse: small enough not to
/// change its solutions away from singularities, large enough to keep the solve finite at them.
pub const AUTHOR_DAMPING: f32 = 1e-3;

/// PyBullet's position servo under the author's forces, fitted per arm by `tools/fit_servo.py`
/// (pybullet 3.2.7, 24 episodes of each action kind from W4 starts; the fit's R² and its
/// statistics against the measurement are in `docs/thesis_code.md`, section "Servo").
pub const SERVO_FITS: [(&str, ServoModel); 4] = [
    (
        "panda",
        ServoModel { displacement: 0.6827, displacement_carry: 0.4031, readback: 0.4000, readback_carry: 0.1058 },
    ),
    ("ur5", ServoModel { displacement: 0.5994, displacement_carry: 0.6176, readback: 0.2603, readback_carry: 0.5572 }),
    (
        "jaco6",
        ServoModel { displacement: 0.7244, displacement_carry: 0.3565, readback: 0.3576, readback_carry: 0.2255 },
    ),
    (
        "jaco7",
        ServoModel { displacement: 0.7542, displacement_carry: 0.3141, readback: 0.3775, readback_carry: -0.0321 },
    ),
];

/// The author's discount: SB3's default, the YAMLs' 0.95 being unused for PPO.
pub const AUTHOR_GAMMA: f32 = 0.99;

/// Steps between the author's curriculum checks: `evalFreqOnTraining`, 3 M on the Panda and
/// 2 M on the other arms.
pub fn author_check_period(arm: &str) -> u64 {
    if arm == "panda" {
        3_000_000
    } else {
        2_000_000
    }
}

/// The robot variants' folder and the point sets' folder, relative to the repository root.
const VARIANTS: &str = "robots/thesis-code";
const POINT_SETS: &str = "data/thesis-code";

impl Profile {
    /// The name the CLI and configs use.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Default => "default",
            Profile::ThesisCode => "thesis-code",
        }
    }

    /// The robot `spec` names under this profile: under `thesis-code`, a shipped arm's name
    /// becomes its variant's folder; any other robot stays as given.
    pub fn robot(self, spec: &str) -> Result<String> {
        if self == Profile::Default || crate::robot::shipped::find(spec).is_none() {
            return Ok(spec.to_owned());
        }
        Ok(repository_path(&Path::new(VARIANTS).join(spec))?.display().to_string())
    }

    /// The point-set folder episodes are drawn from, if the profile has one.
    pub fn point_set(self) -> Result<Option<PathBuf>> {
        match self {
            Profile::Default => Ok(None),
            Profile::ThesisCode => repository_path(Path::new(POINT_SETS)).map(Some),
        }
    }

    /// Whether a collided episode's arm is read as stopped at the contact (the author's
    /// physics stops it; this program's kinematic arm does not).
    pub fn stops_at_contacts(self) -> bool {
        self == Profile::ThesisCode
    }

    /// The actuator of `arm` (a shipped arm's name) under this profile: the fitted servo under
    /// `thesis-code`, kinematic otherwise and for arms without a fit.
    pub fn actuator(self, arm: &str) -> Actuator {
        match self {
            Profile::Default => Actuator::Kinematic,
            Profile::ThesisCode => SERVO_FITS
                .iter()
                .find(|(name, _)| *name == arm)
                .map_or(Actuator::Kinematic, |(_, s)| Actuator::Servo(*s)),
        }
    }

    /// The environment settings of `arm` under this profile that leave the observation's
    /// layout alone, so they apply to Agent 5 and to evaluating a trained policy alike: bound,
    /// error scaling, damping, gain, orientation error and actuator.
    pub fn runtime(self, p: EnvParams, arm: &str) -> EnvParams {
        match self {
            Profile::Default => p,
            Profile::ThesisCode => EnvParams {
                action_bound: AUTHOR_ACTION_BOUND,
                far_error_distance: AUTHOR_FAR_ERROR.0,
                far_error_divisor: AUTHOR_FAR_ERROR.1,
                damping: AUTHOR_DAMPING,
                gain: 1.0,
                actuator: self.actuator(arm),
                orientation_error: OrientationError::Rpy,
                ..p
            },
        }
    }

    /// Fills in a training config's TOML `table` with this profile's value of every key the
    /// table leaves out (a key it sets wins), and maps `robot` to its variant. Paths are made
    /// absolute, so the filled config reads the same from anywhere.
    pub fn fill(self, table: &mut toml::Table) -> Result<()> {
        if self == Profile::Default {
            return Ok(());
        }
        let Some(toml::Value::String(robot)) = table.get("robot").cloned() else { return Ok(()) };
        let arm = crate::robot::shipped::find(&robot).map(|r| r.name);
        table.insert("robot".into(), self.robot(&robot)?.into());
        let mut defaults = toml::Table::new();
        // The runtime settings, written as the config's keys.
        let author = self.runtime(EnvParams::new(Task::Reach, Control::Hybrid), arm.unwrap_or(""));
        let as_toml = |what: &str, v: std::result::Result<toml::Value, toml::ser::Error>| {
            v.map_err(|e| Error::InvalidValue {
                what: format!("profile {what}"),
                value: robot.clone(),
                valid: e.to_string(),
            })
        };
        let mut env = toml::Table::new();
        for (key, v) in [
            ("action_bound", author.action_bound),
            ("far_error_distance", author.far_error_distance),
            ("far_error_divisor", author.far_error_divisor),
            ("damping", author.damping),
            ("gain", author.gain),
        ] {
            env.insert(key.into(), toml::Value::Float(v.into()));
        }
        env.insert("observe_positions".into(), true.into());
        // Only the pose task tracks an orientation error; reach runs keep the key's default, as
        // runs recorded before it.
        if table.get("task").and_then(|t| t.as_str()) == Some("pose") {
            env.insert(
                "orientation_error".into(),
                as_toml("orientation error", toml::Value::try_from(author.orientation_error))?,
            );
        }
        let mut ppo = toml::Table::new();
        ppo.insert("gamma".into(), toml::Value::Float(AUTHOR_GAMMA.into()));
        let mut eval = toml::Table::new();
        eval.insert("stopped_at_contact".into(), true.into());
        if let Some(arm) = arm {
            env.insert("actuator".into(), as_toml("actuator", toml::Value::try_from(author.actuator))?);
            let curriculum = toml::Table::from_iter([(
                "eval_every".to_owned(),
                toml::Value::Integer(author_check_period(arm) as i64),
            )]);
            defaults.insert("curriculum".into(), curriculum.into());
            // A config that keeps its own fixed points draws them from the sampled workspace.
            let own_points = table
                .get("workspace")
                .and_then(|w| w.get("points_per_region"))
                .and_then(|n| n.as_integer())
                .is_some_and(|n| n > 0);
            if let Some(set) = self.point_set()?.filter(|_| !own_points) {
                let workspace =
                    toml::Table::from_iter([("point_set".to_owned(), set.join(arm).display().to_string().into())]);
                defaults.insert("workspace".into(), workspace.into());
            }
        }
        defaults.insert("env".into(), env.into());
        defaults.insert("ppo".into(), ppo.into());
        defaults.insert("eval".into(), eval.into());
        fill_missing(table, defaults);
        Ok(())
    }
}

/// Inserts every key of `defaults` that `table` lacks, section by section.
fn fill_missing(table: &mut toml::Table, defaults: toml::Table) {
    for (key, value) in defaults {
        match (table.get_mut(&key), value) {
            (Some(toml::Value::Table(mine)), toml::Value::Table(theirs)) => fill_missing(mine, theirs),
            (Some(_), _) => {}
            (None, value) => {
                table.insert(key, value);
            }
        }
    }
}

/// `relative` below the current directory, else below the source tree this binary was built
/// from, as an absolute path; an error naming both places when neither has it.
fn repository_path(relative: &Path) -> Result<PathBuf> {
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    let found = [relative.to_path_buf(), built_from.clone()].into_iter().find(|p| p.exists());
    found.and_then(|p| std::fs::canonicalize(p).ok()).ok_or_else(|| Error::InvalidValue {
        what: "--profile thesis-code".into(),
        value: relative.display().to_string(),
        valid: format!(
            "a checkout holding {} (looked in the current directory and in {}): run from the repository root",
            relative.display(),
            built_from.display()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Control, Task};

    #[test]
    fn thesis_code_maps_shipped_arms_to_their_variants_and_sets_agent_5() {
        let variant = Profile::ThesisCode.robot("ur5").unwrap();
        assert!(variant.ends_with("robots/thesis-code/ur5"), "{variant}");
        assert_eq!(Profile::ThesisCode.robot("/some/robot").unwrap(), "/some/robot");
        assert_eq!(Profile::Default.robot("ur5").unwrap(), "ur5");
        assert!(Profile::ThesisCode.point_set().unwrap().unwrap().ends_with("data/thesis-code"));
        let p = Profile::ThesisCode.runtime(EnvParams::new(Task::Reach, Control::Pinv), "ur5");
        assert_eq!((p.action_bound, p.far_error_distance, p.far_error_divisor, p.damping), (1.0, 0.5, 3.0, 1e-3));
        assert_eq!(p.actuator, Actuator::Servo(SERVO_FITS[1].1));
        assert_eq!(Profile::ThesisCode.actuator("planar2"), Actuator::Kinematic, "no fit: kinematic");
        let d = Profile::Default.runtime(EnvParams::new(Task::Reach, Control::Pinv), "ur5");
        assert_eq!((d.action_bound, d.far_error_distance, d.damping), (0.0, 0.0, 0.05));
        assert_eq!(d.actuator, Actuator::Kinematic);
    }

    /// The profile fills in what a config leaves out, and a key the config sets wins.
    #[test]
    fn a_config_key_overrides_the_profiles_value() {
        let mut t: toml::Table =
            toml::from_str("robot = \"panda\"\n[env]\naction_bound = 0.0\n[ppo]\nn_envs = 8\n").unwrap();
        Profile::ThesisCode.fill(&mut t).unwrap();
        let env = t["env"].as_table().unwrap();
        assert_eq!(env["action_bound"].as_float(), Some(0.0), "set by the config");
        assert_eq!(env["observe_positions"].as_bool(), Some(true));
        assert_eq!(env["actuator"]["kind"].as_str(), Some("servo"));
        assert_eq!(t["ppo"]["n_envs"].as_integer(), Some(8));
        assert!((t["ppo"]["gamma"].as_float().unwrap() - 0.99).abs() < 1e-6);
        assert_eq!(t["curriculum"]["eval_every"].as_integer(), Some(3_000_000));
        assert!(t["workspace"]["point_set"].as_str().unwrap().ends_with("data/thesis-code/panda"));
        assert!(t["robot"].as_str().unwrap().ends_with("robots/thesis-code/panda"));
        let mut plain = t.clone();
        Profile::Default.fill(&mut plain).unwrap();
        assert_eq!(plain, t, "the default profile fills nothing");
        let mut own: toml::Table = toml::from_str("robot = \"ur5\"\n[workspace]\npoints_per_region = 36\n").unwrap();
        Profile::ThesisCode.fill(&mut own).unwrap();
        assert!(own["workspace"].get("point_set").is_none(), "its own fixed points, not the author's: {own}");
    }
}
