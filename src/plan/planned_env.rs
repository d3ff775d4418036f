//! Agent 8 as the base a learned agent corrects (`[env] base = "planner"`): batched
//! environments that plan every new episode ([`super::agent8`]) and, while an episode follows its
//! path, command the path's velocity plus the action instead of the base controller's velocity
//! plus the action. The observation's `qd_pinv` entries show the velocity the action corrects:
//! the path's while it is followed, the base controller's after the hand-over at the goal. With
//! zero actions the environments run Agent 8's episodes (`eval --agent planner`).
//!
//! It wraps any backend. Its trackers are state a checkpoint keeps beside
//! [`EnvState`]: each episode's start, random key, waypoint reached and
//! the path velocity of the current step; a restore plans the same paths again from them.

use std::path::Path;
use std::sync::Arc;

use super::agent8::{plan_from, PlannerParams, Requests, Tracker};
use super::path::Config;
use crate::backend::{EnvBackend, EnvState, StepOutputs};
use crate::collision::SphereModel;
use crate::env::{EnvParams, ObsLayout, Task};
use crate::error::{Error, Result};
use crate::ik::solve::IkTarget;
use crate::io::tensors::{OwnedTensor, TensorFile};
use crate::math::{Real, MAX_DOF};
use crate::rng::pcg4d;
use crate::robot::Chain;
use crate::workspace::Workspace;

/// The fourth word of a plan's random key (the first two are the environment and its step).
const PLAN_KEY: u32 = 0xa8e8;

/// Environments whose episodes start on Agent 8's planned paths.
pub struct PlannedEnv {
    inner: Box<dyn EnvBackend>,
    chain: Chain,
    workspace: Arc<Workspace>,
    model: Option<Arc<SphereModel>>,
    planner: PlannerParams,
    pose: bool,
    dt: Real,
    bound: Real,
    threads: usize,
    layout: ObsLayout,
    /// First index of `qd_pinv` in an observation row.
    pinv: usize,
    trackers: Vec<Tracker>,
    /// Each episode's start joint vector, `n × dof`.
    starts: Vec<Real>,
    /// Each episode's random key.
    keys: Vec<u32>,
    /// The path velocity each environment commands at its next step (`None`: handed over).
    pending: Vec<Option<Config>>,
    /// The inner outputs with the path velocities in the observations.
    outputs: StepOutputs,
    command: Vec<Real>,
}

impl PlannedEnv {
    /// Wraps `inner` (a hybrid agent's environments of `params`), planning on `model` where
    /// collisions count (`None`: straight paths) with the IK on `threads` CPU threads.
    pub fn new(
        inner: Box<dyn EnvBackend>,
        chain: &Chain,
        workspace: Arc<Workspace>,
        model: Option<Arc<SphereModel>>,
        params: &EnvParams,
        planner: PlannerParams,
        threads: usize,
    ) -> Result<Self> {
        let layout = inner.layout();
        let pinv = layout.slices().into_iter().find(|s| s.name == "qd_pinv").map(|s| s.start).ok_or_else(|| {
            Error::InvalidValue {
                what: "env.base".into(),
                value: "\"planner\"".into(),
                valid: "with a hybrid agent (3 or 4), which corrects the planned path's velocity".into(),
            }
        })?;
        let n = inner.n_envs();
        let mut env = PlannedEnv {
            chain: chain.clone(),
            workspace,
            model,
            planner,
            pose: params.task == Task::Pose,
            dt: params.dt,
            bound: params.action_bound,
            threads,
            layout,
            pinv,
            trackers: vec![Tracker::default(); n],
            starts: vec![0.0; n * chain.dof()],
            keys: vec![0; n],
            pending: vec![None; n],
            outputs: inner.outputs().clone(),
            command: Vec::new(),
            inner,
        };
        env.start(&(0..n).collect::<Vec<_>>(), drawn_key)?;
        env.refresh();
        Ok(env)
    }

    /// Keeps the start of each episode of `envs`, which have just started, with its random key
    /// `key(env, state)`, and plans it.
    fn start(&mut self, envs: &[usize], key: impl Fn(usize, &EnvState) -> u32) -> Result<()> {
        if envs.is_empty() {
            return Ok(());
        }
        let (state, _) = self.inner.snapshot();
        let (n, dof) = (self.inner.n_envs(), self.chain.dof());
        for &e in envs {
            for k in 0..dof {
                self.starts[e * dof + k] = state.q[k * n + e];
            }
            self.keys[e] = key(e, &state);
        }
        self.plan_kept(envs, &state)
    }

    /// [`PlannedEnv::start`] with keys drawn from the environment and its step count. The
    /// planner's only failure is building its CPU IK backend, which [`PlannedEnv::new`] already
    /// did once for every environment.
    fn start_drawn(&mut self, envs: &[usize]) {
        self.start(envs, drawn_key).expect("the IK backend was built for every environment at construction");
    }

    /// Plans the episodes of `envs` from their kept starts and keys, to the targets of `state`.
    fn plan_kept(&mut self, envs: &[usize], state: &EnvState) -> Result<()> {
        let (n, dof) = (self.inner.n_envs(), self.chain.dof());
        let mut starts = Vec::with_capacity(envs.len() * dof);
        let mut targets = Vec::with_capacity(envs.len());
        let mut keys = Vec::with_capacity(envs.len());
        for &e in envs {
            starts.extend_from_slice(&self.starts[e * dof..(e + 1) * dof]);
            let pos = [0, 1, 2].map(|r| state.target_pos[r * n + e]);
            let quat = [0, 1, 2, 3].map(|r| state.target_quat[r * n + e]);
            targets.push(IkTarget { pos, quat: self.pose.then_some(quat) });
            keys.push(self.keys[e]);
        }
        let requests = Requests { starts: &starts, targets: &targets, keys: &keys };
        let plans =
            plan_from(&self.chain, &self.workspace, self.model.as_deref(), requests, &self.planner, self.threads)?;
        for (&e, p) in envs.iter().zip(&plans.plans) {
            self.trackers[e] = Tracker::new(p);
        }
        Ok(())
    }

    /// The path velocity at observation `row` for `tracker`, advancing it past a waypoint it
    /// reaches.
    fn velocity(&self, tracker: &mut Tracker, row: &[Real]) -> Option<Config> {
        tracker.velocity(&self.chain, &row[..self.layout.dof], self.dt, self.planner.speed, self.bound)
    }

    /// This step's path velocities from the inner observations, and the outputs with them in
    /// `qd_pinv`.
    fn refresh(&mut self) {
        let dim = self.layout.dim();
        self.outputs.clone_from(self.inner.outputs());
        let mut trackers = std::mem::take(&mut self.trackers);
        let rows = self.outputs.obs.chunks_exact(dim);
        self.pending = trackers.iter_mut().zip(rows).map(|(t, row)| self.velocity(t, row)).collect();
        self.trackers = trackers;
        self.show_pending();
    }

    /// Writes the pending path velocities into the outputs' `qd_pinv` entries.
    fn show_pending(&mut self) {
        let (dim, dof, o) = (self.layout.dim(), self.layout.dof, self.pinv);
        for (e, v) in self.pending.iter().enumerate() {
            if let Some(v) = v {
                self.outputs.obs[e * dim + o..e * dim + o + dof].copy_from_slice(&v[..dof]);
            }
        }
    }
}

/// An auto-reset episode's random key: from its environment and that environment's step count.
fn drawn_key(e: usize, state: &EnvState) -> u32 {
    pcg4d(e as u32, state.clock[e], 0, PLAN_KEY)[0]
}

impl EnvBackend for PlannedEnv {
    fn n_envs(&self) -> usize {
        self.inner.n_envs()
    }

    fn layout(&self) -> ObsLayout {
        self.layout
    }

    fn set_reset_points(&mut self, indices: &[u32]) {
        self.inner.set_reset_points(indices);
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.start_drawn(&(0..self.inner.n_envs()).collect::<Vec<_>>());
        self.refresh();
    }

    /// Fixed episodes are keyed by their index, as `eval --agent planner` keys them, so that
    /// zero actions run Agent 8's evaluation episodes exactly.
    fn reset_to(&mut self, starts: &[u32], targets: &[u32]) {
        self.inner.reset_to(starts, targets);
        let all: Vec<usize> = (0..self.inner.n_envs()).collect();
        self.start(&all, |e, _| e as u32).expect("the IK backend was built for every environment at construction");
        self.refresh();
    }

    fn step(&mut self, actions: &[Real]) {
        let (n, dim, dof) = (self.inner.n_envs(), self.layout.dim(), self.layout.dof);
        // The command: the action plus, while an episode follows its path, the path velocity
        // in place of the base controller's.
        self.command.clear();
        match actions.is_empty() {
            true => self.command.resize(n * dof, 0.0),
            false => self.command.extend_from_slice(actions),
        }
        let base = &self.inner.outputs().obs;
        for (e, v) in self.pending.iter().enumerate() {
            if let Some(v) = v {
                for k in 0..dof {
                    self.command[e * dof + k] += v[k] - base[e * dim + self.pinv + k];
                }
            }
        }
        self.inner.step(&self.command);
        let o = self.inner.outputs();
        let ended: Vec<usize> = (0..n).filter(|&e| o.terminated[e] != 0 || o.truncated[e] != 0).collect();
        // The final observations show the path velocity the ended episode would have followed.
        let mut finals = Vec::with_capacity(ended.len());
        for &e in &ended {
            let mut t = self.trackers[e].clone();
            finals.push(self.velocity(&mut t, &o.ends.obs[e * dim..(e + 1) * dim]));
        }
        self.start_drawn(&ended);
        self.refresh();
        for (&e, v) in ended.iter().zip(finals) {
            if let Some(v) = v {
                let at = e * dim + self.pinv;
                self.outputs.ends.obs[at..at + dof].copy_from_slice(&v[..dof]);
            }
        }
    }

    fn outputs(&self) -> &StepOutputs {
        &self.outputs
    }

    fn snapshot(&self) -> (EnvState, Vec<Real>) {
        self.inner.snapshot()
    }

    fn restore(&mut self, state: EnvState, obs: Vec<Real>) {
        self.inner.restore(state, obs);
        self.outputs.clone_from(self.inner.outputs());
    }

    fn extra_state(&self) -> Vec<OwnedTensor> {
        let (n, dof) = (self.inner.n_envs(), self.layout.dof);
        let next: Vec<u32> = self.trackers.iter().map(|t| t.next() as u32).collect();
        let following: Vec<u32> = self.pending.iter().map(|v| v.is_some() as u32).collect();
        let pending: Vec<Real> =
            self.pending.iter().flat_map(|v| v.unwrap_or([0.0; MAX_DOF])[..dof].to_vec()).collect();
        vec![
            OwnedTensor::f32("planner.start", vec![n, dof], &self.starts),
            OwnedTensor::u32("planner.key", vec![n], &self.keys),
            OwnedTensor::u32("planner.next", vec![n], &next),
            OwnedTensor::u32("planner.following", vec![n], &following),
            OwnedTensor::f32("planner.velocity", vec![n, dof], &pending),
        ]
    }

    fn restore_extra(&mut self, file: &TensorFile, path: &Path) -> Result<()> {
        let (n, dof) = (self.inner.n_envs(), self.layout.dof);
        self.starts = file.f32("planner.start", &[n, dof])?;
        self.keys = file.u32("planner.key", &[n])?;
        let next = file.u32("planner.next", &[n])?;
        let following = file.u32("planner.following", &[n])?;
        let velocity = file.f32("planner.velocity", &[n, dof])?;
        let (state, _) = self.inner.snapshot();
        let all: Vec<usize> = (0..n).collect();
        self.plan_kept(&all, &state)?;
        for e in 0..n {
            if !self.trackers[e].resume_at(next[e] as usize) {
                return Err(Error::BadData {
                    path: path.to_owned(),
                    message: format!(
                        "planner.next = {} for environment {e}, but its plan has {} waypoints: the checkpoint belongs to another planner or robot",
                        next[e],
                        self.trackers[e].len()
                    ),
                });
            }
            self.pending[e] = (following[e] != 0).then(|| {
                let mut v = [0.0; MAX_DOF];
                v[..dof].copy_from_slice(&velocity[e * dof..(e + 1) * dof]);
                v
            });
        }
        self.outputs.clone_from(self.inner.outputs());
        self.show_pending();
        Ok(())
    }
}
