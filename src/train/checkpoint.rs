//! Checkpoints: everything a run needs to continue bit for bit.
//!
//! `runs/<name>/checkpoints/it-NNNNNN/` holds `model.safetensors` (parameters `[actor | log_std
//! | critic]` and Adam's moments), `env.safetensors` (the batched environment state and current
//! observations) and `trainer.json` (iteration, steps, random-number clock, curriculum, Adam's
//! settings). Each checkpoint is written into a temporary folder and renamed into place, then
//! `checkpoints/latest` is replaced atomically, so a crash never leaves a half-written one.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::curriculum::Curriculum;
use crate::backend::EnvState;
use crate::error::{Error, Result};
use crate::io::tensors::{write_tensors, OwnedTensor, TensorFile};
use crate::io::write_atomic;
use crate::policy::matmul::Precision;
use crate::policy::normalize::ObsNorm;
use crate::policy::{ActorCritic, Adam};

/// The trainer's own counters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainerState {
    /// Iterations completed.
    pub iteration: u32,
    /// Environment steps taken.
    pub env_steps: u64,
    /// Vector steps taken: the `step` of the action-noise key.
    pub clock: u32,
    /// The curriculum schedule.
    pub curriculum: Curriculum,
}

/// `trainer.json`.
#[derive(Serialize, Deserialize)]
struct TrainerJson {
    format: String,
    state: TrainerState,
    adam_lr: f32,
    adam_beta1: f32,
    adam_beta2: f32,
    adam_eps: f32,
    adam_t: u64,
    n_params: usize,
    n_envs: usize,
    dof: usize,
    obs_dim: usize,
    /// The precision of the networks' products (checkpoints written before it was a choice
    /// are fp32).
    #[serde(default = "fp32")]
    precision: Precision,
    /// The kernel that computed them, for the record.
    #[serde(default)]
    kernel: String,
}

fn fp32() -> Precision {
    Precision::Fp32
}

const FORMAT: &str = "reachrl-checkpoint-1";

/// A loaded checkpoint.
pub struct Checkpoint {
    /// Where it was read from.
    pub dir: PathBuf,
    /// Network parameters.
    pub params: Vec<f32>,
    /// Optimiser state.
    pub adam: Adam,
    /// Batched environment state.
    pub env: EnvState,
    /// Current observations.
    pub obs: Vec<f32>,
    /// Counters and curriculum.
    pub state: TrainerState,
    /// Observation statistics, for runs that normalise.
    pub obs_norm: Option<ObsNorm>,
    /// The precision it was trained in.
    pub precision: Precision,
}

fn checkpoints_dir(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoints")
}

/// Writes a checkpoint of iteration `state.iteration` and keeps the newest `keep`.
#[allow(clippy::too_many_arguments)]
pub fn save(
    run_dir: &Path,
    keep: usize,
    ac: &ActorCritic,
    adam: &Adam,
    obs_norm: Option<&ObsNorm>,
    env: &EnvState,
    obs: &[f32],
    state: &TrainerState,
) -> Result<PathBuf> {
    let root = checkpoints_dir(run_dir);
    let name = format!("it-{:06}", state.iteration);
    let tmp = root.join(format!(".tmp-{name}"));
    let dir = root.join(&name);
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| Error::writing(&tmp, e))?;
    let n = env.t.len();
    let dof = env.q.len() / n.max(1);
    let mut model = vec![
        OwnedTensor::f32("params", vec![ac.params.len()], &ac.params),
        OwnedTensor::f32("adam.m", vec![adam.m.len()], &adam.m),
        OwnedTensor::f32("adam.v", vec![adam.v.len()], &adam.v),
    ];
    if let Some(norm) = obs_norm {
        model.push(OwnedTensor::f64("obs_norm.mean", vec![norm.mean.len()], &norm.mean));
        model.push(OwnedTensor::f64("obs_norm.var", vec![norm.var.len()], &norm.var));
        model.push(OwnedTensor::f64("obs_norm.count", vec![1], &[norm.count]));
    }
    write_tensors(
        &tmp.join("model.safetensors"),
        &model,
        HashMap::from([
            ("format".to_owned(), FORMAT.to_owned()),
            ("obs_dim".to_owned(), ac.obs_dim.to_string()),
            ("act_dim".to_owned(), ac.act_dim.to_string()),
            ("hidden".to_owned(), format!("{:?}", &ac.actor.sizes[1..ac.actor.sizes.len() - 1])),
            ("layout".to_owned(), "actor (W,b per layer, W row-major out×in) | log_std | critic".to_owned()),
        ]),
    )?;
    write_tensors(
        &tmp.join("env.safetensors"),
        &[
            OwnedTensor::f32("q", vec![dof, n], &env.q),
            OwnedTensor::f32("qd", vec![dof, n], &env.qd),
            OwnedTensor::f32("qd_pinv", vec![dof, n], &env.qd_pinv),
            OwnedTensor::f32("target_pos", vec![3, n], &env.target_pos),
            OwnedTensor::f32("target_quat", vec![4, n], &env.target_quat),
            OwnedTensor::u32("t", vec![n], &env.t),
            OwnedTensor::u32("clock", vec![n], &env.clock),
            OwnedTensor::f32("ep_return", vec![n], &env.ep_return),
            OwnedTensor::f32("obs", vec![n, obs.len() / n.max(1)], obs),
        ],
        HashMap::from([("format".to_owned(), FORMAT.to_owned())]),
    )?;
    let json = TrainerJson {
        format: FORMAT.to_owned(),
        state: state.clone(),
        adam_lr: adam.lr,
        adam_beta1: adam.beta1,
        adam_beta2: adam.beta2,
        adam_eps: adam.eps,
        adam_t: adam.t,
        n_params: ac.params.len(),
        n_envs: n,
        dof,
        obs_dim: ac.obs_dim,
        precision: ac.kernel.precision(),
        kernel: ac.kernel.name().to_owned(),
    };
    crate::io::json::write_json(&tmp.join("trainer.json"), &json)?;
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::rename(&tmp, &dir).map_err(|e| Error::writing(&dir, e))?;
    write_atomic(&root.join("latest"), format!("{name}\n").as_bytes())?;
    prune(&root, keep)?;
    Ok(dir)
}

fn prune(root: &Path, keep: usize) -> Result<()> {
    let mut names: Vec<String> = std::fs::read_dir(root)
        .map_err(|e| Error::reading(root, e))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("it-"))
        .collect();
    names.sort();
    for old in names.iter().rev().skip(keep) {
        let _ = std::fs::remove_dir_all(root.join(old));
    }
    Ok(())
}

/// The newest checkpoint of `run_dir`, checked against the expected sizes.
pub fn load(
    run_dir: &Path,
    n_params: usize,
    n_envs: usize,
    dof: usize,
    obs_dim: usize,
    normalized: bool,
) -> Result<Checkpoint> {
    let (dir, json_path, j) = newest(run_dir)?;
    let mismatch = |what: &str, got: usize, want: usize| Error::BadData {
        path: json_path.clone(),
        message: format!(
            "checkpoint has {what} = {got}, but the run's config gives {want}; it belongs to another configuration"
        ),
    };
    if j.format != FORMAT {
        return Err(Error::BadData { path: json_path, message: format!("format '{}', expected '{FORMAT}'", j.format) });
    }
    for (what, got, want) in [
        ("parameters", j.n_params, n_params),
        ("environments", j.n_envs, n_envs),
        ("joints", j.dof, dof),
        ("observation size", j.obs_dim, obs_dim),
    ] {
        if got != want {
            return Err(mismatch(what, got, want));
        }
    }
    let model = TensorFile::read(&dir.join("model.safetensors"))?;
    let env = TensorFile::read(&dir.join("env.safetensors"))?;
    let n = n_envs;
    let adam = Adam {
        lr: j.adam_lr,
        beta1: j.adam_beta1,
        beta2: j.adam_beta2,
        eps: j.adam_eps,
        t: j.adam_t,
        m: model.f32("adam.m", &[n_params])?,
        v: model.f32("adam.v", &[n_params])?,
    };
    Ok(Checkpoint {
        params: model.f32("params", &[n_params])?,
        obs_norm: if normalized { Some(read_norm(&model, obs_dim)?) } else { None },
        adam,
        env: EnvState {
            q: env.f32("q", &[dof, n])?,
            qd: env.f32("qd", &[dof, n])?,
            qd_pinv: env.f32("qd_pinv", &[dof, n])?,
            target_pos: env.f32("target_pos", &[3, n])?,
            target_quat: env.f32("target_quat", &[4, n])?,
            t: env.u32("t", &[n])?,
            clock: env.u32("clock", &[n])?,
            ep_return: env.f32("ep_return", &[n])?,
        },
        obs: env.f32("obs", &[n, obs_dim])?,
        state: j.state,
        precision: j.precision,
        dir,
    })
}

/// The newest checkpoint's folder, the path of its `trainer.json` and its contents.
fn newest(run_dir: &Path) -> Result<(PathBuf, PathBuf, TrainerJson)> {
    let root = checkpoints_dir(run_dir);
    let latest = root.join("latest");
    let name = std::fs::read_to_string(&latest).map_err(|e| Error::reading(&latest, e))?;
    let dir = root.join(name.trim());
    let json_path = dir.join("trainer.json");
    let text = std::fs::read_to_string(&json_path).map_err(|e| Error::reading(&json_path, e))?;
    let j: TrainerJson =
        serde_json::from_str(&text).map_err(|e| Error::BadData { path: json_path.clone(), message: e.to_string() })?;
    Ok((dir, json_path, j))
}

fn read_norm(model: &TensorFile, obs_dim: usize) -> Result<ObsNorm> {
    Ok(ObsNorm {
        mean: model.f64("obs_norm.mean", &[obs_dim])?,
        var: model.f64("obs_norm.var", &[obs_dim])?,
        count: model.f64("obs_norm.count", &[1])?[0],
        clip: crate::policy::normalize::CLIP,
    })
}

/// The trained policy of the newest checkpoint: parameters, observation statistics (if the run
/// normalises) and counters (evaluation, export).
#[allow(clippy::type_complexity)]
pub fn load_params(
    run_dir: &Path,
    n_params: usize,
    obs_dim: usize,
    normalized: bool,
) -> Result<(Vec<f32>, Option<ObsNorm>, TrainerState, PathBuf)> {
    let (dir, _, j) = newest(run_dir)?;
    let model = TensorFile::read(&dir.join("model.safetensors"))?;
    let norm = if normalized { Some(read_norm(&model, obs_dim)?) } else { None };
    Ok((model.f32("params", &[n_params])?, norm, j.state, dir))
}
