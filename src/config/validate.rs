//! Validation of a parsed training config: every key against its valid range, with the key, the
//! value and what would be valid in the error; sizes whose products would overflow are refused
//! here, before anything is allocated.

use std::path::Path;

use super::TrainConfig;
use crate::agent::Agent;
use crate::error::{Error, Result};
use crate::io::names::{is_plain_file_name, VALID_NAME};

/// The largest |ppo.log_std_init|: e^20 is a standard deviation of 5·10⁸, and its square still
/// fits an f32 many times over.
pub const MAX_LOG_STD_INIT: f32 = 20.0;

impl TrainConfig {
    /// Checks every value; `path` names the file in errors. [`TrainConfig::parse`] runs it, and
    /// so must whoever changes a parsed config (command-line overrides).
    pub fn validate(&self, path: &Path) -> Result<()> {
        let fail = |key: &str, value: String, valid: &str| {
            Err(Error::Config {
                path: path.to_owned(),
                message: format!("key '{key}' = {value} is invalid; valid: {valid}"),
            })
        };
        let pos = |v: f32| v.is_finite() && v > 0.0;
        let unit = |v: f32| v.is_finite() && v > 0.0 && v <= 1.0;
        let p = &self.ppo;
        if p.n_envs == 0 {
            return fail("ppo.n_envs", p.n_envs.to_string(), "1 or more");
        }
        if p.n_steps == 0 {
            return fail("ppo.n_steps", p.n_steps.to_string(), "1 or more");
        }
        let Some(rollout) = p.n_envs.checked_mul(p.n_steps).filter(|&r| u64::try_from(r).is_ok()) else {
            return fail(
                "ppo.n_envs × ppo.n_steps",
                format!("{} × {}", p.n_envs, p.n_steps),
                "a product below 2^64 (samples per rollout)",
            );
        };
        if p.batch_size < 2 || p.batch_size > rollout {
            return fail(
                "ppo.batch_size",
                p.batch_size.to_string(),
                &format!("2 to ppo.n_envs × ppo.n_steps = {rollout}"),
            );
        }
        if p.epochs == 0 {
            return fail("ppo.epochs", "0".into(), "1 or more");
        }
        for (k, v) in [
            ("ppo.learning_rate", p.learning_rate),
            ("ppo.adam_eps", p.adam_eps),
            ("ppo.clip_range", p.clip_range),
            ("ppo.max_grad_norm", p.max_grad_norm),
        ] {
            if !pos(v) {
                return fail(k, v.to_string(), "a finite number > 0");
            }
        }
        for (k, v) in [("ppo.gamma", p.gamma), ("ppo.gae_lambda", p.gae_lambda)] {
            if !unit(v) {
                return fail(k, v.to_string(), "in (0, 1]");
            }
        }
        for (k, v) in [("ppo.vf_coef", p.vf_coef), ("ppo.ent_coef", p.ent_coef)] {
            if !(v.is_finite() && v >= 0.0) {
                return fail(k, v.to_string(), "a finite number ≥ 0");
            }
        }
        if p.hidden.is_empty() || p.hidden.contains(&0) {
            return fail("ppo.hidden", format!("{:?}", p.hidden), "one or more layer widths ≥ 1");
        }
        if !(p.log_std_init.is_finite() && p.log_std_init.abs() <= MAX_LOG_STD_INIT) {
            return fail(
                "ppo.log_std_init",
                p.log_std_init.to_string(),
                &format!("a number in [-{MAX_LOG_STD_INIT}, {MAX_LOG_STD_INIT}] (beyond, the action density over- or underflows)"),
            );
        }
        let e = &self.env;
        for (k, v) in [("env.dt", e.dt), ("env.damping", e.damping), ("env.gain", e.gain)] {
            if !pos(v) {
                return fail(k, v.to_string(), "a finite number > 0");
            }
        }
        if e.episode_len == 0 {
            return fail("env.episode_len", "0".into(), "1 or more");
        }
        for (k, v) in [("env.action_bound", e.action_bound), ("env.far_error_distance", e.far_error_distance)] {
            if !(v.is_finite() && v >= 0.0) {
                return fail(k, v.to_string(), "a finite number ≥ 0 (0: off)");
            }
        }
        if !(e.far_error_divisor.is_finite() && e.far_error_divisor >= 1.0) {
            return fail("env.far_error_divisor", e.far_error_divisor.to_string(), "a finite number ≥ 1");
        }
        if let Some(s) = e.actuator.servo().filter(|s| !s.is_sane()) {
            return fail(
                "env.actuator",
                format!("{s:?}"),
                "finite coefficients with displacement_carry and readback_carry within (-1, 1)",
            );
        }
        let d = &e.damper;
        if d.on() || d.safety != 0.0 || d.gain != 0.0 {
            if let Some((key, value, valid)) = d.invalid(|f| format!("env.damper.{f}")) {
                return fail(&key, value, &valid);
            }
        }
        if let Some((key, value, valid)) = e.proximity.invalid(|f| format!("env.proximity.{f}")) {
            return fail(&key, value, &valid);
        }
        if e.base == Agent::Planner {
            if !self.agent.hybrid() {
                return fail(
                    "env.base",
                    "\"planner\"".into(),
                    "with a hybrid agent (3 or 4), which corrects the planned path's velocity; agents 1 and 2 have no base",
                );
            }
            if e.planner.restarts == 0 {
                return fail("env.planner.restarts", "0".into(), "1 or more");
            }
            if !(e.planner.speed > 0.0 && e.planner.speed <= 1.0) {
                return fail("env.planner.speed", e.planner.speed.to_string(), "in (0, 1]");
            }
        }
        let l = &e.joint_limits;
        for (k, v) in [
            ("env.joint_limits.gain", l.gain),
            ("env.joint_limits.weighting", l.weighting),
            ("env.joint_limits.handover", l.handover),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return fail(k, v.to_string(), "a finite number ≥ 0");
            }
        }
        let w = &e.reward;
        for (k, v) in [
            ("env.reward.position", w.position),
            ("env.reward.velocity", w.velocity),
            ("env.reward.orientation", w.orientation),
            ("env.reward.collision", w.collision),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return fail(k, v.to_string(), "a finite number ≥ 0");
            }
        }
        let c = &self.curriculum;
        if c.eval_every == 0 || c.collision_every == 0 {
            return fail("curriculum.eval_every / collision_every", "0".into(), "1 or more steps");
        }
        if c.eval_episodes == 0 || c.eval_episodes > 100_000 {
            return fail("curriculum.eval_episodes", c.eval_episodes.to_string(), "1 to 100000");
        }
        if self.eval.episodes == 0 || self.eval.episodes > crate::eval::episodes::N_TEST_EPISODES {
            return fail("eval.episodes", self.eval.episodes.to_string(), "1 to 1000");
        }
        if !pos(self.eval.switching_radius) {
            return fail("eval.switching_radius", self.eval.switching_radius.to_string(), "a finite number > 0 (m)");
        }
        if self.workspace.samples < 1000 {
            return fail("workspace.samples", self.workspace.samples.to_string(), "1000 or more");
        }
        let fixed = self.workspace.points_per_region;
        if fixed == 1 || (fixed > 0 && self.workspace.point_set().is_some()) {
            return fail(
                "workspace.points_per_region",
                fixed.to_string(),
                "0 (every point), or 2 or more with the sampled workspace (not with point_set, whose files fix the points)",
            );
        }
        if self.checkpoint.every == 0 || self.checkpoint.keep == 0 {
            return fail("checkpoint.every / checkpoint.keep", "0".into(), "1 or more");
        }
        if self.threads == 0 {
            return fail("threads", "0".into(), "1 or more");
        }
        if self.total_steps == Some(0) {
            return fail("total_steps", "0".into(), "1 or more");
        }
        // Steps are counted per whole rollout, so the last iteration may overshoot the total.
        let total = self.total_steps();
        if total.div_ceil(rollout as u64).checked_mul(rollout as u64).is_none() {
            return fail("total_steps", total.to_string(), "a count whose whole rollouts stay below 2^64 steps");
        }
        if !self.name.is_empty() && !is_plain_file_name(&self.name) {
            return fail("name", format!("{:?}", self.name), VALID_NAME);
        }
        Ok(())
    }
}
