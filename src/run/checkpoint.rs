//! Checkpoints: everything a run needs to continue bit for bit.
//!
//! `runs/<name>/checkpoints/it-NNNNNN/` holds `model.safetensors` (parameters `[actor | log_std
//! | critic]` and Adam's moments), `env.safetensors` (the batched environment state and current
//! observations) and `trainer.json` (iteration, steps, random-number clock, curriculum, Adam's
//! settings). Each checkpoint is written into a temporary folder and renamed into place, then
//! `checkpoints/latest` is replaced atomically, so a crash never leaves a half-written one.
//!
//! Reading takes the checkpoint `latest` names and, when that one is unreadable, damaged or holds
//! non-finite numbers, falls back to the newest intact one, with a warning. Checkpoints are
//! ordered by their iteration number, never by their names as text.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::fingerprint::TrainedWith;
use crate::backend::layout::{Column, ColumnMut};
use crate::backend::EnvState;
use crate::error::{Error, Result};
use crate::io::tensors::{write_tensors, OwnedTensor, TensorFile};
use crate::io::write_atomic;
use crate::policy::matmul::Precision;
use crate::policy::normalize::ObsNorm;
use crate::policy::{ActorCritic, Adam};
use crate::train::curriculum::Curriculum;
use crate::workspace::regions::N_REGIONS;

/// How far a policy has trained: the part of [`TrainerState`] that describes the policy, which
/// evaluation, recordings and export report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Trained {
    /// Iterations completed.
    pub iteration: u64,
    /// Environment steps taken.
    pub env_steps: u64,
}

/// The trainer's counters as `trainer.json` records them: how far the policy has trained, and
/// the training loop's own noise clock and curriculum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainerState {
    /// Iterations completed.
    pub iteration: u64,
    /// Environment steps taken.
    pub env_steps: u64,
    /// Vector steps taken: the `step` of the action-noise key.
    pub clock: u32,
    /// The curriculum schedule.
    pub curriculum: Curriculum,
}

impl TrainerState {
    /// How far the policy has trained.
    pub fn trained(&self) -> Trained {
        Trained { iteration: self.iteration, env_steps: self.env_steps }
    }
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
    /// What the policy was trained on (checkpoints written before the record have none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    trained_with: Option<TrainedWith>,
}

/// Refuses a checkpoint whose record of what it was trained on differs from `expected` (the
/// run's config.toml and robot as they are now).
fn check_trained_with(dir: &Path, j: &TrainerJson, expected: &TrainedWith) -> Result<()> {
    let Some(was) = &j.trained_with else { return Ok(()) };
    let d = was.differences(expected);
    if d.is_empty() {
        return Ok(());
    }
    Err(Error::BadData {
        path: dir.join("trainer.json"),
        message: format!(
            "this policy was trained with other settings than the run's config.toml and robot give now ({}); \
             restore the config it was trained with, or train a new run",
            d.join("; ")
        ),
    })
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
    /// The environment file, for state a wrapper keeps beside [`EnvState`]
    /// ([`crate::backend::EnvBackend::restore_extra`]).
    pub env_file: TensorFile,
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
    extra: Vec<OwnedTensor>,
    state: &TrainerState,
    trained_with: &TrainedWith,
) -> Result<PathBuf> {
    let root = checkpoints_dir(run_dir);
    let name = format!("{PREFIX}{:06}", state.iteration);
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
    // Each state field under its own name, then the observation.
    let mut tensors: Vec<OwnedTensor> = EnvState::FIELDS
        .iter()
        .zip(env.columns())
        .map(|(f, column)| match column {
            Column::F32(v) => OwnedTensor::f32(f.name, f.shape(dof, n), v),
            Column::U32(v) => OwnedTensor::u32(f.name, f.shape(dof, n), v),
        })
        .collect();
    tensors.push(OwnedTensor::f32("obs", vec![n, obs.len() / n.max(1)], obs));
    tensors.extend(extra);
    write_tensors(&tmp.join("env.safetensors"), &tensors, HashMap::from([("format".to_owned(), FORMAT.to_owned())]))?;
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
        trained_with: Some(trained_with.clone()),
    };
    crate::io::json::write_json(&tmp.join("trainer.json"), &json)?;
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::rename(&tmp, &dir).map_err(|e| Error::writing(&dir, e))?;
    write_atomic(&root.join("latest"), format!("{name}\n").as_bytes())?;
    prune(&root, keep, &name)?;
    Ok(dir)
}

/// The prefix of checkpoint folder names; the iteration follows.
const PREFIX: &str = "it-";

/// The checkpoint folders under `root` as (iteration, name), oldest first.
fn checkpoint_dirs(root: &Path) -> Result<Vec<(u64, String)>> {
    let mut found: Vec<(u64, String)> = std::fs::read_dir(root)
        .map_err(|e| Error::reading(root, e))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter_map(|n| Some((n.strip_prefix(PREFIX)?.parse().ok()?, n)))
        .collect();
    found.sort();
    Ok(found)
}

/// Removes all but the newest `keep` checkpoints, never `current` (the one just written, which
/// a newer, unusable leftover must not push out).
fn prune(root: &Path, keep: usize, current: &str) -> Result<()> {
    for (_, old) in checkpoint_dirs(root)?.iter().rev().skip(keep).filter(|(_, n)| n != current) {
        let _ = std::fs::remove_dir_all(root.join(old));
    }
    Ok(())
}

/// Whether `run_dir` holds any checkpoint folder (intact or not) or a `latest` pointer.
pub fn any(run_dir: &Path) -> bool {
    let root = checkpoints_dir(run_dir);
    root.join("latest").exists() || checkpoint_dirs(&root).is_ok_and(|d| !d.is_empty())
}

/// Whether the checkpoints of `run_dir` are a shipped policy (`sweep ship`: weights without
/// the optimiser and environment state), which evaluates and exports but does not resume.
pub fn is_shipped(run_dir: &Path) -> bool {
    let root = checkpoints_dir(run_dir);
    let newest = latest_name(run_dir).or_else(|| checkpoint_dirs(&root).ok()?.pop().map(|(_, n)| n));
    newest.is_some_and(|n| {
        root.join(&n).join("model.safetensors").is_file() && !root.join(&n).join("env.safetensors").exists()
    })
}

/// The checkpoint `checkpoints/latest` names, if it names one.
pub fn latest_name(run_dir: &Path) -> Option<String> {
    let name = std::fs::read_to_string(checkpoints_dir(run_dir).join("latest")).ok()?;
    let name = name.trim();
    name.strip_prefix(PREFIX)?.parse::<u64>().ok()?;
    Some(name.to_owned())
}

/// Reads the newest usable checkpoint of `run_dir` with `read` (given its folder and its
/// `trainer.json`): the one `latest` names, else the others from the newest down, warning about
/// each one skipped. When none is usable, the error is the newest one's.
fn newest_intact<T>(run_dir: &Path, read: impl Fn(&Path, TrainerJson) -> Result<T>) -> Result<T> {
    let root = checkpoints_dir(run_dir);
    let latest = latest_name(run_dir);
    let mut names: Vec<String> = latest.iter().cloned().collect();
    if let Ok(dirs) = checkpoint_dirs(&root) {
        names.extend(dirs.into_iter().rev().map(|(_, n)| n).filter(|n| Some(n) != latest.as_ref()));
    }
    let mut skipped: Vec<(String, Error)> = Vec::new();
    if latest.is_none() {
        let path = root.join("latest");
        let why = match std::fs::read_to_string(&path) {
            Err(e) => Error::reading(&path, e),
            Ok(text) => {
                Error::BadData { path, message: format!("names {:?}, not a checkpoint folder it-N", text.trim()) }
            }
        };
        skipped.push(("latest".into(), why));
    }
    for name in names {
        let dir = root.join(&name);
        match read_json(&dir).and_then(|j| read(&dir, j)) {
            Ok(value) => {
                for (what, why) in &skipped {
                    eprintln!("warning: skipping checkpoint {what} ({why}); using {}", dir.display());
                }
                return Ok(value);
            }
            Err(e) => skipped.push((name, e)),
        }
    }
    Err(skipped.into_iter().next().map(|(_, e)| e).expect("`latest` or a folder was tried"))
}

/// What a run's checkpoints must hold to belong to it: the sizes its config and robot give and
/// the record of what it was trained with.
pub struct Expected {
    /// Network parameters.
    pub n_params: usize,
    /// Environments (`ppo.n_envs`).
    pub n_envs: usize,
    /// The robot's joints.
    pub dof: usize,
    /// Observation length.
    pub obs_dim: usize,
    /// Whether the run normalises observations (the checkpoint then holds their statistics).
    pub normalized: bool,
    /// The config and robot it was trained with.
    pub trained_with: TrainedWith,
}

impl Expected {
    /// What the checkpoints of `p`'s run must hold.
    pub fn of(p: &super::TrainedPolicy) -> Self {
        Expected {
            n_params: p.ac.params.len(),
            n_envs: p.cfg.ppo.n_envs,
            dof: p.robot.chain.dof(),
            obs_dim: p.ac.obs_dim,
            normalized: p.cfg.ppo.normalize_observations,
            trained_with: TrainedWith::of(p),
        }
    }
}

/// The newest checkpoint of `run_dir`, checked against what the run expects.
pub fn load(run_dir: &Path, expected: &Expected) -> Result<Checkpoint> {
    newest_intact(run_dir, |dir, j| {
        check_trained_with(dir, &j, &expected.trained_with)?;
        read_checkpoint(dir, j, expected)
    })
}

/// One checkpoint folder, checked against the expected sizes (parameters, environments, joints,
/// observation size) and for non-finite numbers.
fn read_checkpoint(dir: &Path, j: TrainerJson, expected: &Expected) -> Result<Checkpoint> {
    let Expected { n_params, n_envs, dof, obs_dim, normalized, .. } = *expected;
    let json_path = dir.join("trainer.json");
    let mismatch = |what: &str, got: usize, want: usize| Error::BadData {
        path: json_path.clone(),
        message: format!(
            "checkpoint has {what} = {got}, but the run's config gives {want}; it belongs to another configuration"
        ),
    };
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
    let model_path = dir.join("model.safetensors");
    let model = TensorFile::read(&model_path)?;
    let env_path = dir.join("env.safetensors");
    let env = TensorFile::read(&env_path)?;
    let n = n_envs;
    let adam = Adam {
        lr: j.adam_lr,
        beta1: j.adam_beta1,
        beta2: j.adam_beta2,
        eps: j.adam_eps,
        t: j.adam_t,
        m: finite(&model_path, "adam.m", model.f32("adam.m", &[n_params])?)?,
        v: finite(&model_path, "adam.v", model.f32("adam.v", &[n_params])?)?,
    };
    let f = |name: &str, shape: &[usize]| finite(&env_path, name, env.f32(name, shape)?);
    let mut state = EnvState::default();
    for (field, column) in EnvState::FIELDS.iter().zip(state.columns_mut()) {
        let shape = field.shape(dof, n);
        match column {
            ColumnMut::F32(v) => *v = f(field.name, &shape)?,
            ColumnMut::U32(v) => *v = env.u32(field.name, &shape)?,
        }
    }
    Ok(Checkpoint {
        params: finite(&model_path, "params", model.f32("params", &[n_params])?)?,
        obs_norm: if normalized { Some(read_norm(&model, &model_path, obs_dim)?) } else { None },
        adam,
        env: state,
        obs: f("obs", &[n, obs_dim])?,
        env_file: env,
        state: j.state,
        precision: j.precision,
        dir: dir.to_owned(),
    })
}

/// Writes the trained policy of `run_dir`'s newest intact checkpoint into `to` in the same
/// layout — `checkpoints/latest`, `checkpoints/it-N/{trainer.json, model.safetensors}` — with
/// the parameters and observation statistics only: no optimiser moments and no environment
/// state. [`load_params`] (evaluation, export, recording) reads it as it reads a checkpoint;
/// resuming it is refused for want of the moments. Returns the folder written.
pub fn ship_policy(run_dir: &Path, to: &Path) -> Result<PathBuf> {
    newest_intact(run_dir, |dir, _| {
        let model_path = dir.join("model.safetensors");
        let model = TensorFile::read(&model_path)?;
        let n = model.shape("params")?.iter().product::<usize>();
        let mut tensors =
            vec![OwnedTensor::f32("params", vec![n], &finite(&model_path, "params", model.f32("params", &[n])?)?)];
        if let Ok(shape) = model.shape("obs_norm.mean") {
            let d = shape.iter().product::<usize>();
            tensors.push(OwnedTensor::f64("obs_norm.mean", vec![d], &model.f64("obs_norm.mean", &[d])?));
            tensors.push(OwnedTensor::f64("obs_norm.var", vec![d], &model.f64("obs_norm.var", &[d])?));
            tensors.push(OwnedTensor::f64("obs_norm.count", vec![1], &model.f64("obs_norm.count", &[1])?));
        }
        let name = dir.file_name().expect("a checkpoint folder has a name");
        let out = checkpoints_dir(to).join(name);
        let mut metadata = model.metadata()?;
        metadata.insert(
            "contents".into(),
            "trained policy only (no optimiser state): evaluate or export, not resume".into(),
        );
        write_tensors(&out.join("model.safetensors"), &tensors, metadata)?;
        let json = std::fs::read(dir.join("trainer.json")).map_err(|e| Error::reading(dir.join("trainer.json"), e))?;
        write_atomic(&out.join("trainer.json"), &json)?;
        write_atomic(&checkpoints_dir(to).join("latest"), name.to_string_lossy().as_bytes())?;
        Ok(out)
    })
}

/// `trainer.json` of the checkpoint in `dir`, its format and counters checked.
fn read_json(dir: &Path) -> Result<TrainerJson> {
    let json_path = dir.join("trainer.json");
    let text = std::fs::read_to_string(&json_path).map_err(|e| Error::reading(&json_path, e))?;
    let bad = |message: String| Error::BadData { path: json_path.clone(), message };
    let j: TrainerJson = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    if j.format != FORMAT {
        return Err(bad(format!("format '{}', expected '{FORMAT}'", j.format)));
    }
    let adam = [j.adam_lr, j.adam_beta1, j.adam_beta2, j.adam_eps];
    if !adam.iter().all(|v| v.is_finite()) {
        return Err(bad(format!("Adam settings (lr, beta1, beta2, eps) = {adam:?} are not all finite")));
    }
    let region = j.state.curriculum.region;
    if !(1..=N_REGIONS).contains(&region) {
        return Err(bad(format!("curriculum region {region}; valid: 1 to {N_REGIONS}")));
    }
    Ok(j)
}

/// `values` of tensor `name` in `path`, refused when one is not a finite number (a diverged or
/// damaged checkpoint would otherwise train, evaluate or export NaN).
fn finite<T: Into<f64> + Copy>(path: &Path, name: &str, values: Vec<T>) -> Result<Vec<T>> {
    match values.iter().position(|v| !(*v).into().is_finite()) {
        None => Ok(values),
        Some(i) => Err(Error::BadData {
            path: path.to_owned(),
            message: format!(
                "tensor '{name}' holds {} at index {i}: the run diverged or the file is damaged",
                values[i].into()
            ),
        }),
    }
}

fn read_norm(model: &TensorFile, path: &Path, obs_dim: usize) -> Result<ObsNorm> {
    Ok(ObsNorm {
        mean: finite(path, "obs_norm.mean", model.f64("obs_norm.mean", &[obs_dim])?)?,
        var: finite(path, "obs_norm.var", model.f64("obs_norm.var", &[obs_dim])?)?,
        count: finite(path, "obs_norm.count", model.f64("obs_norm.count", &[1])?)?[0],
        clip: crate::policy::normalize::CLIP,
    })
}

/// Reads the checkpoint of iteration `it` of `run_dir` with `read`; an error listing the
/// iterations there are where it has none.
fn at_iteration<T>(run_dir: &Path, it: u64, read: impl Fn(&Path, TrainerJson) -> Result<T>) -> Result<T> {
    let root = checkpoints_dir(run_dir);
    let dirs = checkpoint_dirs(&root)?;
    match dirs.iter().find(|(n, _)| *n == it) {
        Some((_, name)) => {
            let dir = root.join(name);
            read_json(&dir).and_then(|j| read(&dir, j))
        }
        None => Err(Error::InvalidValue {
            what: "--iteration".into(),
            value: it.to_string(),
            valid: format!(
                "an iteration with a checkpoint in {}: {} (runs keep their newest `[checkpoint] keep`)",
                root.display(),
                dirs.iter().map(|(n, _)| n.to_string()).collect::<Vec<_>>().join(", ")
            ),
        }),
    }
}

/// The trained policy of the newest checkpoint, or of iteration `iteration` where given:
/// parameters, observation statistics (if the run normalises) and counters (evaluation,
/// export).
#[allow(clippy::type_complexity)]
pub fn load_params(
    run_dir: &Path,
    iteration: Option<u64>,
    expected: &Expected,
) -> Result<(Vec<f32>, Option<ObsNorm>, TrainerState, PathBuf)> {
    let Expected { n_params, obs_dim, normalized, .. } = *expected;
    let read = |dir: &Path, j: TrainerJson| {
        check_trained_with(dir, &j, &expected.trained_with)?;
        let path = dir.join("model.safetensors");
        let model = TensorFile::read(&path)?;
        let norm = if normalized { Some(read_norm(&model, &path, obs_dim)?) } else { None };
        let params = finite(&path, "params", model.f32("params", &[n_params])?)?;
        Ok((params, norm, j.state, dir.to_owned()))
    };
    match iteration {
        Some(it) => at_iteration(run_dir, it, read),
        None => newest_intact(run_dir, read),
    }
}
