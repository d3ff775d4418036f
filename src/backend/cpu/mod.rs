//! The CPU backend: the reference implementation of [`EnvBackend`], threaded over environments
//! with rayon. Results are identical for a given seed whatever the thread count, because every
//! environment is processed independently and every random draw is keyed on (seed, env, step).

mod env_step;
mod par_slice;

use std::sync::Arc;

use rayon::prelude::*;

use super::layout::{EnvState, StepOutputs};
use super::EnvBackend;
use crate::collision::SphereModel;
use crate::env::{EnvParams, ObsLayout};
use crate::math::Real;
use crate::rng::KeyedRng;
use crate::robot::Chain;
use crate::workspace::Workspace;
use env_step::{EnvKernel, Views};

/// Environments per rayon task: large enough to amortise scheduling, small enough to balance.
const GRAIN: usize = 64;

/// N environments on the CPU.
pub struct CpuBackend {
    kernel: EnvKernel,
    n: usize,
    state: EnvState,
    out: StepOutputs,
    reset_points: Vec<u32>,
    pool: rayon::ThreadPool,
}

impl CpuBackend {
    /// `n_envs` environments of `chain` under `params`, resetting from all points of `ws` until
    /// [`EnvBackend::set_reset_points`] narrows them, on `threads` worker threads (capped by
    /// [`super::threads::capped`]).
    pub fn new(chain: Chain, params: EnvParams, ws: Arc<Workspace>, n_envs: usize, seed: u32, threads: usize) -> Self {
        let layout = ObsLayout::new(chain.dof(), &params);
        let dof = chain.dof();
        let reset_points = (0..ws.len() as u32).collect();
        let pool = super::threads::pool(threads);
        CpuBackend {
            kernel: EnvKernel { chain, collision: None, params, layout, rng: KeyedRng { seed }, ws },
            n: n_envs,
            state: EnvState::zeros(n_envs, dof),
            out: StepOutputs::zeros(n_envs, layout.dim()),
            reset_points,
            pool,
        }
    }

    /// Tests self-collisions with `model` (the task's `collisions` switch decides whether they
    /// count).
    pub fn with_collisions(mut self, model: Arc<SphereModel>) -> Self {
        self.kernel.collision = Some(model);
        self
    }

    /// The current state (for parity tests and inspection).
    pub fn state(&self) -> &EnvState {
        &self.state
    }

    fn for_each_env(&mut self, f: impl Fn(&EnvKernel, &Views, usize) + Sync) {
        let views = Views::new(&mut self.state, &mut self.out, self.n, &self.reset_points);
        let kernel = &self.kernel;
        let n = self.n;
        self.pool.install(|| (0..n).into_par_iter().with_min_len(GRAIN).for_each(|e| f(kernel, &views, e)));
    }
}

impl EnvBackend for CpuBackend {
    fn n_envs(&self) -> usize {
        self.n
    }

    fn layout(&self) -> ObsLayout {
        self.kernel.layout
    }

    fn set_reset_points(&mut self, indices: &[u32]) {
        assert!(!indices.is_empty(), "reset point set must not be empty");
        self.reset_points = indices.to_vec();
    }

    fn reset(&mut self) {
        self.for_each_env(|k, v, e| {
            // SAFETY: env e touches only its own indices.
            unsafe { k.reset_env(v, e) }
        });
    }

    fn reset_to(&mut self, starts: &[u32], targets: &[u32]) {
        assert_eq!(starts.len(), self.n);
        assert_eq!(targets.len(), self.n);
        self.for_each_env(|k, v, e| {
            // SAFETY: env e touches only its own indices.
            unsafe { k.start_episode(v, e, starts[e] as usize, targets[e] as usize) }
        });
    }

    fn step(&mut self, actions: &[Real]) {
        let k = &self.kernel;
        assert!(!k.params.collisions || k.collision.is_some(), "a collision-aware task needs a collision model");
        let dof = self.kernel.chain.dof();
        let uses_actions = self.kernel.params.control != crate::env::Control::Pinv;
        assert!(!uses_actions || actions.len() == self.n * dof, "actions must be (n_envs, dof)");
        self.for_each_env(|k, v, e| {
            let a = if uses_actions { &actions[e * dof..(e + 1) * dof] } else { &[][..] };
            // SAFETY: env e touches only its own indices.
            unsafe { k.step_env(v, e, a) }
        });
    }

    fn outputs(&self) -> &StepOutputs {
        &self.out
    }

    fn snapshot(&self) -> (EnvState, Vec<Real>) {
        (self.state.clone(), self.out.obs.clone())
    }

    fn restore(&mut self, state: EnvState, obs: Vec<Real>) {
        assert_eq!(state.t.len(), self.n, "snapshot of another size");
        assert_eq!(obs.len(), self.out.obs.len(), "snapshot of another observation size");
        self.state = state;
        self.out.obs = obs;
    }
}
