//! A trained policy as an evaluation controller and on episodes of its run's world: its
//! deterministic mean actions, clipped to the joint velocity limits, with optional switching
//! (inside the radius a hybrid agent sends zero corrective velocity, i.e. the DLS velocity
//! alone); the policy on given start and target points, the final evaluation on the fixed test
//! episodes with the failure breakdown, and MCAP recordings of test episodes.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::recording::RecordCounts;
use super::{evaluate, EpisodeFinals, FailureBreakdown, Metrics};
use crate::agent::Agent;
use crate::env::{ObsLayout, Task};
use crate::error::Result;
use crate::policy::actor_critic::{clip_actions, output};
use crate::policy::{ActorCritic, MlpCache};
use crate::report::eval_table::EvalRow;
use crate::run::{TrainedPolicy, World};
use crate::thesis::thesis_row_for;

/// Evaluation figures of a trained policy, without and with switching.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct FinalEval {
    /// Robot.
    pub robot: String,
    /// Run name.
    pub run: String,
    /// Environment steps trained.
    pub env_steps: u64,
    /// Deterministic policy.
    pub policy: Metrics,
    /// With switching (hybrid agents).
    pub switching: Option<Metrics>,
}

impl FinalEval {
    /// The table rows: the policy, and with switching, each beside the thesis's row.
    pub fn rows(&self, pose: bool, agent: Agent) -> Vec<EvalRow> {
        let row = |metrics: Metrics, sw: bool| EvalRow {
            robot: self.robot.clone(),
            agent: agent.row_label(sw),
            metrics,
            thesis: thesis_row_for(&self.robot, pose, metrics.collision_rate.is_some(), agent, sw),
        };
        let mut rows = vec![row(self.policy, false)];
        if let Some(m) = self.switching {
            rows.push(row(m, true));
        }
        rows
    }
}

impl TrainedPolicy {
    /// The deterministic controller for batches of `n` raw observations: the actor's mean after
    /// the run's normalisation, clipped to the velocity limits, zero within `switching` (m) of
    /// the target where given.
    pub fn controller(&self, n: usize, switching: Option<f32>) -> impl FnMut(&[f32], &mut Vec<f32>) + '_ {
        let (mut input, mut cache) = (Vec::new(), MlpCache::default());
        move |obs, actions| {
            self.network_input(obs, &mut input);
            policy_actions(&self.ac, &input, obs, n, self.layout, &self.limits, switching, &mut cache, actions)
        }
    }

    /// The deterministic actions the program applies for raw observations `obs`
    /// `(n, obs_dim)`, `(n, dof)`.
    pub fn actions(&self, obs: &[f32]) -> Vec<f32> {
        let mut actions = Vec::new();
        self.controller(obs.len() / self.ac.obs_dim, None)(obs, &mut actions);
        actions
    }

    /// The deterministic policy's metrics on `starts`/`targets` (point indices of `world`).
    pub fn evaluate_on(
        &self,
        world: &World,
        starts: &[u32],
        targets: &[u32],
        switching: Option<f32>,
    ) -> Result<Metrics> {
        Ok(self.metrics_of(&self.finals_on(world, starts, targets, switching)?))
    }

    /// The evaluation metrics (MAE, RMSE, success rates, MJV) for this run's task.
    fn metrics_of(&self, f: &EpisodeFinals) -> Metrics {
        let pose = self.params.task == Task::Pose;
        Metrics::from_finals(&f.distance, &f.speed, &f.angle, &f.collided, pose, self.params.collisions)
    }

    /// Each episode's final state under the deterministic policy on `starts`/`targets`.
    fn finals_on(
        &self,
        world: &World,
        starts: &[u32],
        targets: &[u32],
        switching: Option<f32>,
    ) -> Result<EpisodeFinals> {
        let n = starts.len();
        let (mut env, _) = world.backend(self, n)?;
        let mut finals =
            evaluate(env.as_mut(), starts, targets, self.params.episode_len, self.controller(n, switching));
        if self.cfg.eval.stopped_at_contact {
            finals.stop_at_contacts();
        }
        Ok(finals)
    }

    /// The final evaluation: the run's test episodes, without and (hybrid agents) with switching.
    pub fn final_eval(&self, world: &World) -> Result<FinalEval> {
        Ok(self.final_eval_explained(world, self.cfg.eval.episodes, self.cfg.agent.hybrid(), false)?.0)
    }

    /// The first `episodes` test episodes, without and (if `switching`) with switching, and from
    /// the same episodes why they fail, per agent label (`3`, `3/Sw`), with the escape survey of
    /// the failures if `escapes`.
    pub fn final_eval_explained(
        &self,
        world: &World,
        episodes: usize,
        switching: bool,
        escapes: bool,
    ) -> Result<(FinalEval, Vec<(String, FailureBreakdown)>)> {
        let ws = &*world.workspace;
        let (starts, targets) = world.test_episodes(episodes);
        let agent = self.cfg.agent;
        let chain = &self.robot.chain;
        let survey = escapes.then_some((&self.params, ws, &targets[..]));
        let explain = |label: String, f: &EpisodeFinals| (label, FailureBreakdown::explain(chain, f, survey));
        let plain = self.finals_on(world, &starts, &targets, None)?;
        let mut failures = vec![explain(agent.row_label(false), &plain)];
        let switching = match switching {
            true => {
                let f = self.finals_on(world, &starts, &targets, Some(self.cfg.eval.switching_radius))?;
                failures.push(explain(agent.row_label(true), &f));
                Some(self.metrics_of(&f))
            }
            false => None,
        };
        let eval = FinalEval {
            robot: chain.name.clone(),
            run: self.cfg.name.clone(),
            env_steps: self.trained.env_steps,
            policy: self.metrics_of(&plain),
            switching,
        };
        Ok((eval, failures))
    }

    /// Records the first `episodes` test episodes of the deterministic policy (with switching
    /// if asked) to the MCAP file `path`.
    pub fn record_episodes(
        &self,
        world: &World,
        episodes: usize,
        switching: bool,
        path: &Path,
    ) -> Result<(PathBuf, RecordCounts)> {
        let (starts, targets) = world.test_episodes(episodes);
        let (mut env, _) = world.backend(self, episodes)?;
        let radius = switching.then_some(self.cfg.eval.switching_radius);
        let run = [
            ("run", self.cfg.name.clone()),
            ("controller", format!("agent {}", self.cfg.agent.row_label(switching))),
            ("env_steps", self.trained.env_steps.to_string()),
        ]
        .map(|(k, v)| (k.to_owned(), v))
        .into();
        super::recording::record_episodes(
            env.as_mut(),
            &self.robot,
            &starts,
            &targets,
            &self.params,
            path,
            run,
            self.controller(episodes, radius),
        )
    }
}

/// Deterministic actions for `n` observations `obs` (the network reads `input`: the same
/// observations, normalised if the policy was trained so); `switching` is the radius (m) inside
/// which the action is zero.
#[allow(clippy::too_many_arguments)]
pub fn policy_actions(
    ac: &ActorCritic,
    input: &[f32],
    obs: &[f32],
    n: usize,
    layout: ObsLayout,
    limits: &[f32],
    switching: Option<f32>,
    cache: &mut MlpCache,
    actions: &mut Vec<f32>,
) {
    ac.forward_actor(input, n, cache);
    actions.clear();
    actions.extend_from_slice(output(cache));
    clip_actions(actions, limits);
    if let Some(radius) = switching {
        let (d, dim) = (layout.dof, layout.dim());
        for e in 0..n {
            if layout.distance(&obs[e * dim..(e + 1) * dim]) < radius {
                actions[e * d..(e + 1) * d].iter_mut().for_each(|a| *a = 0.0);
            }
        }
    }
}
