//! A trained policy, as a run directory holds it: the run's config and robot, the actor and
//! critic, the observation normalisation, the action limits and the observation layout, with
//! the counters of the training that produced it. Reading one needs neither a workspace nor
//! environments; evaluation builds its own from the policy's config (`eval::trained`).

use std::path::Path;

use super::checkpoint::{self, Trained};
use crate::config::TrainConfig;
use crate::env::{EnvParams, ObsLayout};
use crate::error::{Error, Result};
use crate::policy::matmul::Precision;
use crate::policy::normalize::{ObsNorm, CLIP};
use crate::policy::ActorCritic;
use crate::robot::{load_robot, Robot};

/// The networks of a run and everything needed to turn observations into actions.
pub struct TrainedPolicy {
    /// The run's configuration.
    pub cfg: TrainConfig,
    /// The robot.
    pub robot: Robot,
    /// The environment the policy acts in.
    pub params: EnvParams,
    /// The observation layout the networks read.
    pub layout: ObsLayout,
    /// The networks.
    pub ac: ActorCritic,
    /// The observation statistics of runs that normalise.
    pub obs_norm: Option<ObsNorm>,
    /// Velocity limit of each joint: the actions' bounds.
    pub limits: Vec<f32>,
    /// How far it has trained.
    pub trained: Trained,
}

/// The resolved config a run directory holds; runs stored before the precision was a choice
/// trained in fp32.
pub fn read_config(run_dir: &Path) -> Result<TrainConfig> {
    let cfg_path = run_dir.join("config.toml");
    let text = std::fs::read_to_string(&cfg_path).map_err(|e| Error::reading(&cfg_path, e))?;
    let mut cfg = TrainConfig::parse(&text, &cfg_path)?;
    cfg.precision.get_or_insert(Precision::Fp32);
    Ok(cfg)
}

/// The actions' bounds: the joints' velocity limits, within the action bound if any.
pub fn action_limits(chain: &crate::robot::Chain, params: &EnvParams) -> Vec<f32> {
    chain
        .joints
        .iter()
        .map(|j| if params.action_bound > 0.0 { j.velocity.min(params.action_bound) } else { j.velocity })
        .collect()
}

impl TrainedPolicy {
    /// The untrained policy of `cfg` on `robot`: freshly initialised networks, empty observation
    /// statistics, zero counters.
    pub fn new(cfg: TrainConfig, robot: Robot) -> Self {
        let params = cfg.env_params();
        let dof = robot.chain.dof();
        let layout = ObsLayout::new(dof, &params);
        let ac = ActorCritic::new(layout.dim(), dof, &cfg.ppo.hidden, cfg.ppo.log_std_init, cfg.seed)
            .with_precision(cfg.precision.unwrap_or(Precision::Fp32));
        TrainedPolicy {
            obs_norm: cfg.ppo.normalize_observations.then(|| ObsNorm::new(layout.dim(), CLIP)),
            limits: action_limits(&robot.chain, &params),
            trained: Trained::default(),
            cfg,
            robot,
            params,
            layout,
            ac,
        }
    }

    /// The policy of the finished or interrupted run in `run_dir`: its newest intact checkpoint
    /// (or the shipped policy of `sweep ship`), nothing written.
    pub fn load(run_dir: &Path) -> Result<Self> {
        Self::load_at(run_dir, None)
    }

    /// [`TrainedPolicy::load`], of the checkpoint of iteration `iteration` where given.
    pub fn load_at(run_dir: &Path, iteration: Option<u64>) -> Result<Self> {
        let cfg = read_config(run_dir)?;
        let robot = load_robot(&cfg.robot)?;
        let mut p = Self::new(cfg, robot);
        let (params, norm, state, dir) = checkpoint::load_params(run_dir, iteration, &checkpoint::Expected::of(&p))?;
        p.ac.params = params;
        p.obs_norm = norm;
        p.trained = state.trained();
        eprintln!("opened {} at iteration {} ({})", p.cfg.name, p.trained.iteration, dir.display());
        Ok(p)
    }

    /// The same policy under its config changed by `set` (`eval --set`): settings of the
    /// environment, the evaluation and the workspace change; what the networks read and
    /// output may not (robot, task, agent, observation layout, network shape), and such an
    /// assignment is an error naming it. The fingerprint check ran on the config as trained.
    pub fn with_overrides(mut self, set: &[crate::config::overrides::Assignment]) -> Result<Self> {
        if set.is_empty() {
            return Ok(self);
        }
        let shown = Path::new(&self.cfg.name).join("config.toml");
        let text = crate::config::overrides::apply_to_text(&self.cfg.to_toml(), set, &shown)?;
        let cfg = TrainConfig::parse(&text, &shown)?;
        let params = cfg.env_params();
        let layout = ObsLayout::new(self.robot.chain.dof(), &params);
        let fixed = [
            ("robot", self.cfg.robot != cfg.robot),
            ("task", self.cfg.task != cfg.task),
            ("agent", self.cfg.agent != cfg.agent),
            ("the observation layout", self.layout != layout),
            ("ppo.hidden", self.cfg.ppo.hidden != cfg.ppo.hidden),
            ("ppo.normalize_observations", self.cfg.ppo.normalize_observations != cfg.ppo.normalize_observations),
        ];
        if let Some((what, _)) = fixed.iter().find(|(_, changed)| *changed) {
            let keys: Vec<&str> = set.iter().map(|a| a.key.as_str()).collect();
            return Err(Error::InvalidValue {
                what: format!("--set {}", keys.join(", ")),
                value: format!("changes {what} of the trained policy {}", self.cfg.name),
                valid: "settings that keep what the networks read and output: env.* (but \
                        env.observe_positions), eval.*, workspace.*, collisions, threads, backend"
                    .into(),
            });
        }
        self.limits = action_limits(&self.robot.chain, &params);
        self.cfg = cfg;
        self.params = params;
        Ok(self)
    }

    /// The networks' input for raw observations: normalised when the run normalises.
    pub fn network_input(&self, raw: &[f32], out: &mut Vec<f32>) {
        match &self.obs_norm {
            Some(norm) => norm.apply(raw, out),
            None => {
                out.clear();
                out.extend_from_slice(raw);
            }
        }
    }

    /// What an exported actor needs beside its weights: observation layout, action meaning,
    /// units (the ONNX file's metadata).
    pub fn actor_metadata(&self) -> Vec<(String, String)> {
        crate::export::metadata::actor_metadata(&crate::export::metadata::ActorFacts {
            run: &self.cfg.name,
            chain: &self.robot.chain,
            params: &self.params,
            agent: self.cfg.agent,
            env_steps: self.trained.env_steps,
            limits: &self.limits,
            normalised: self.obs_norm.is_some(),
            switching_radius: self.cfg.agent.hybrid().then_some(self.cfg.eval.switching_radius),
            precision: self.cfg.precision.unwrap_or(Precision::Fp32),
            planner: (self.cfg.env.base == crate::agent::Agent::Planner).then(|| self.cfg.env.planner.params()),
        })
    }

    /// The actor as ONNX, with the run's observation normalisation, action limits and
    /// [`TrainedPolicy::actor_metadata`].
    pub fn actor_onnx(&self) -> Vec<u8> {
        let doc = format!(
            "reachrl actor of run '{}' ({}, {:?}, agent {}, {} steps). Input: observation [batch, {}] in the layout of docs/design.md and the metadata's observation_layout. Outputs: action_mean, and action = action_mean clipped to the joint velocity limits (rad/s); hybrid agents (3, 4) command the DLS velocity plus action.",
            self.cfg.name,
            self.robot.chain.name,
            self.cfg.task,
            self.cfg.agent,
            self.trained.env_steps,
            self.ac.obs_dim
        );
        crate::export::onnx::actor_onnx(&self.ac, self.obs_norm.as_ref(), &self.limits, &doc, &self.actor_metadata())
    }
}
