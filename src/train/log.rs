//! The per-iteration metrics log, `metrics.csv` in the run directory, under fixed column names.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::ppo::LossStats;

/// One row of `metrics.csv`.
#[derive(Clone, Debug, Default, Serialize)]
pub struct IterationLog {
    /// Iteration (1-based).
    pub iteration: u64,
    /// Environment steps so far.
    pub env_steps: u64,
    /// Environment steps per second over this iteration, update included.
    pub sps: f64,
    /// Curriculum region the rollout used.
    pub region: usize,
    /// Episodes that ended during the rollout.
    pub episodes: usize,
    /// Their mean return.
    pub episode_return: f64,
    /// Their mean length.
    pub episode_length: f64,
    /// Share of them that ended within 1 cm.
    pub success_1cm: f64,
    /// Share that ended within 5 cm.
    pub success_5cm: f64,
    /// Mean final distance (cm).
    pub final_distance_cm: f64,
    /// Update statistics.
    #[serde(flatten)]
    pub loss: LossStats,
    /// Seconds spent on the rollout.
    pub rollout_s: f64,
    /// Seconds spent on the update.
    pub update_s: f64,
    /// Share that ended before the time limit, i.e. in a self-collision (0 with collisions
    /// ignored; a collision on the very last step counts as a time-limit end).
    pub collision_rate: f64,
}

const HEADER: &str = "iteration,env_steps,sps,region,episodes,episode_return,episode_length,success_1cm,success_5cm,final_distance_cm,policy_loss,value_loss,entropy,approx_kl,clip_fraction,explained_variance,grad_norm,samples,rollout_s,update_s,collision_rate";

impl IterationLog {
    fn csv(&self) -> String {
        let l = &self.loss;
        format!(
            "{},{},{:.1},{},{},{:.4},{:.1},{:.4},{:.4},{:.3},{:.6},{:.6},{:.4},{:.6},{:.4},{:.4},{:.4},{},{:.3},{:.3},{:.4}",
            self.iteration,
            self.env_steps,
            self.sps,
            self.region,
            self.episodes,
            self.episode_return,
            self.episode_length,
            self.success_1cm,
            self.success_5cm,
            self.final_distance_cm,
            l.policy_loss,
            l.value_loss,
            l.entropy,
            l.approx_kl,
            l.clip_fraction,
            l.explained_variance,
            l.grad_norm,
            l.samples,
            self.rollout_s,
            self.update_s,
            self.collision_rate
        )
    }
}

/// Appends rows to `metrics.csv`.
pub struct MetricsLog {
    path: PathBuf,
}

impl MetricsLog {
    /// Opens the log of `run_dir`, keeping only rows up to `iteration` (those a resumed run has
    /// already accounted for); a fresh run passes 0.
    pub fn open(run_dir: &Path, iteration: u64) -> Result<Self> {
        let path = run_dir.join("metrics.csv");
        let kept: Vec<String> = match std::fs::read_to_string(&path) {
            Ok(text) => text
                .lines()
                .skip(1)
                .filter(|l| l.split(',').next().and_then(|v| v.parse::<u64>().ok()).is_some_and(|i| i <= iteration))
                .map(str::to_owned)
                .collect(),
            Err(_) => Vec::new(),
        };
        let mut body = format!("{HEADER}\n");
        for l in kept {
            body.push_str(&l);
            body.push('\n');
        }
        crate::io::write_atomic(&path, body.as_bytes())?;
        Ok(MetricsLog { path })
    }

    /// The log of `run_dir` without touching the file (for a run being inspected, not trained).
    pub fn open_readonly(run_dir: &Path) -> Self {
        MetricsLog { path: run_dir.join("metrics.csv") }
    }

    /// Appends one row.
    pub fn append(&self, row: &IterationLog) -> Result<()> {
        let mut f =
            std::fs::OpenOptions::new().append(true).open(&self.path).map_err(|e| Error::writing(&self.path, e))?;
        writeln!(f, "{}", row.csv()).map_err(|e| Error::writing(&self.path, e))
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
