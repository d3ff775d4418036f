//! What a run's environments are built from besides the robot and the task: the sampled
//! workspace (reset points, targets, test episodes), or a fixed point set with its own test
//! episodes (`[workspace] point_set`), and, for collision-aware runs, the sphere model. Training holds one for its whole run; evaluating a stored policy loads one only when
//! it evaluates.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::policy::TrainedPolicy;
use crate::agent::Agent;
use crate::backend::{make_backend, BackendSpec, EnvBackend};
use crate::collision::{CollisionModel, SphereModel};
use crate::config::TrainConfig;
use crate::env::EnvParams;
use crate::error::Result;
use crate::io::cache_dir::cache_dir;
use crate::plan::PlannedEnv;
use crate::robot::{Chain, Robot};
use crate::workspace::cache::load_or_sample;
use crate::workspace::point_set::{read_point_set, Episodes};
use crate::workspace::{Workspace, WorkspaceSpec};

/// The workspace and collision model of a run.
pub struct World {
    /// The sampled workspace, or the fixed point set's.
    pub workspace: Arc<Workspace>,
    /// The sphere model of collision-aware runs.
    pub collision: Option<Arc<SphereModel>>,
    /// A point set's own test episodes (`None`: drawn from the sampled workspace).
    pub test: Option<Episodes>,
}

impl World {
    /// The workspace and collision model `cfg` asks for on `robot`, from the cache (`cache`, or
    /// the default cache directory) or sampled and fitted now.
    pub fn load(cfg: &TrainConfig, robot: &Robot, cache: Option<&PathBuf>) -> Result<Self> {
        let collision = CollisionModel::spheres_if(cfg.env_params().needs_spheres(), robot, &cache_dir(cache))?;
        // Only a collision-aware task's workspace leaves out self-colliding samples.
        let rejecting = collision.as_deref().filter(|_| cfg.collisions);
        if let Some(dir) = cfg.workspace.point_set() {
            let (ws, test) = read_point_set(Path::new(dir), &robot.chain)?;
            return Ok(World { workspace: Arc::new(ws), collision, test: Some(test) });
        }
        let spec = WorkspaceSpec::for_robot(&robot.config, cfg.workspace.samples, cfg.workspace.seed);
        let (mut ws, _, _) = load_or_sample(&robot.chain, &spec, rejecting, &cache_dir(cache))?;
        let test = match cfg.workspace.points_per_region {
            0 => None,
            n => Some(crate::workspace::fixed_points::keep_fixed_points(&mut ws, n, cfg.workspace.seed)?),
        };
        Ok(World { workspace: Arc::new(ws), collision, test })
    }

    /// The first `count` test episodes: the point set's, else drawn from the workspace.
    pub fn test_episodes(&self, count: usize) -> Episodes {
        match &self.test {
            Some((s, t)) => (s[..count.min(s.len())].to_vec(), t[..count.min(t.len())].to_vec()),
            None => crate::eval::test_episodes(&self.workspace, count),
        }
    }

    /// `n` environments of `policy`'s run ([`World::environments`]).
    pub fn backend(&self, policy: &TrainedPolicy, n: usize) -> Result<(Box<dyn EnvBackend>, String)> {
        self.environments(&policy.cfg, &policy.robot.chain, policy.params, n)
    }

    /// `n` environments of `cfg`'s run on `chain` with `params` (`cfg.env_params()`, as the run
    /// holds them), on the run's backend, planning each episode where the run's base is Agent
    /// 8's ([`PlannedEnv`]); with a description of the device.
    pub fn environments(
        &self,
        cfg: &TrainConfig,
        chain: &Chain,
        params: EnvParams,
        n: usize,
    ) -> Result<(Box<dyn EnvBackend>, String)> {
        let (env, device) = make_backend(BackendSpec {
            kind: cfg.backend,
            chain,
            params,
            workspace: self.workspace.clone(),
            collision: self.collision.clone(),
            n_envs: n,
            seed: cfg.seed,
            threads: cfg.threads,
        })?;
        if cfg.env.base != Agent::Planner {
            return Ok((env, device));
        }
        // Paths are checked on the sphere model where collisions count, as Agent 8's are.
        let model = self.collision.clone().filter(|_| cfg.collisions);
        let planner = cfg.env.planner.params();
        let planned = PlannedEnv::new(env, chain, self.workspace.clone(), model, &params, planner, cfg.threads)?;
        Ok((Box::new(planned), format!("{device}; each episode planned by Agent 8 on the CPU")))
    }
}
