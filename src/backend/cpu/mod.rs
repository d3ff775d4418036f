//! The CPU backend: the reference implementation of [`EnvBackend`], threaded over blocks of
//! environments with rayon, each block stepped at the processor's vector width ([`Kernel`]).
//! Results are identical for a given seed whatever the thread count, because every environment
//! is processed independently (a lane never mixes with its neighbours) and every random draw is
//! keyed on (seed, env, step).

mod env_step;
mod kernel;
mod lanes_io;
mod measure_batch;
mod par_slice;
mod views;

use std::sync::Arc;

use super::layout::{EnvState, StepOutputs};
use super::EnvBackend;
use crate::collision::clearance::PairLevers;
use crate::collision::SphereModel;
use crate::env::{EnvParams, ObsLayout};
use crate::math::lane::OnLanes;
use crate::math::{Lane, Real};
use crate::rng::KeyedRng;
use crate::robot::Chain;
use crate::workspace::Workspace;
use env_step::EnvKernel;
use kernel::for_each_block;
pub use kernel::Kernel;
pub use measure_batch::measure_batch;
use views::Views;

/// N environments on the CPU.
pub struct CpuBackend {
    kernel: EnvKernel,
    simd: Kernel,
    n: usize,
    state: EnvState,
    /// Each environment's clearance per tested pair `(pairs, n_envs)`: the state of a cache that
    /// never changes a result, so it is not part of [`EnvState`] (−∞ after a restore: every
    /// environment tests again).
    clearance: Vec<Real>,
    out: StepOutputs,
    reset_points: Vec<u32>,
    pool: rayon::ThreadPool,
}

/// One control step of a block under `actions`.
struct StepOp<'a> {
    kernel: &'a EnvKernel,
    views: &'a Views<'a>,
    actions: &'a [Real],
}

impl OnLanes for StepOp<'_> {
    #[inline(always)]
    unsafe fn on<L: Lane>(&self, e0: usize) {
        // SAFETY: forwarded from the caller.
        unsafe { self.kernel.step_block::<L>(self.views, e0, self.actions) }
    }
}

impl CpuBackend {
    /// `n_envs` environments of `chain` under `params`, resetting from all points of `ws` until
    /// [`EnvBackend::set_reset_points`] narrows them, on `threads` worker threads (capped by
    /// [`super::threads::capped`]), with the widest [`Kernel`] this processor has.
    pub fn new(chain: Chain, params: EnvParams, ws: Arc<Workspace>, n_envs: usize, seed: u32, threads: usize) -> Self {
        let layout = ObsLayout::new(chain.dof(), &params);
        let dof = chain.dof();
        let reset_points = (0..ws.len() as u32).collect();
        let pool = super::threads::pool(threads);
        CpuBackend {
            kernel: EnvKernel { chain, collision: None, params, layout, rng: KeyedRng { seed }, ws },
            simd: Kernel::detect(),
            n: n_envs,
            state: EnvState::zeros(n_envs, dof),
            clearance: Vec::new(),
            out: StepOutputs::zeros(n_envs, layout.dim()),
            reset_points,
            pool,
        }
    }

    /// Tests self-collisions with `model` (the task's `collisions` switch decides whether they
    /// count).
    pub fn with_collisions(mut self, model: Arc<SphereModel>) -> Self {
        let levers = PairLevers::new(&self.kernel.chain, &model);
        self.clearance = vec![Real::NEG_INFINITY; model.pairs.len() * self.n];
        self.kernel.collision = Some((model, levers));
        self
    }

    /// Steps with `kernel` instead of the detected one (parity tests, benchmarks).
    ///
    /// # Panics
    /// If this processor lacks its instructions.
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        assert!(kernel.available(), "this processor lacks the {} instructions", kernel.name());
        self.simd = kernel;
        self
    }

    /// The current state (for parity tests and inspection).
    pub fn state(&self) -> &EnvState {
        &self.state
    }

    /// Calls `f` for every environment, one at a time (resets: scalar, rare).
    fn for_each_env(&mut self, f: impl Fn(&EnvKernel, &Views, usize) + Sync) {
        let views = Views::new(&mut self.state, &mut self.clearance, &mut self.out, self.n, &self.reset_points);
        let kernel = &self.kernel;
        for_each_block(&self.pool, self.n, 1, |e| f(kernel, &views, e));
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
        assert!(!k.params.needs_spheres() || k.collision.is_some(), "collisions and the damper need a collision model");
        let dof = self.kernel.chain.dof();
        let uses_actions = self.kernel.params.control != crate::env::Control::Pinv;
        assert!(!uses_actions || actions.len() == self.n * dof, "actions must be (n_envs, dof)");
        let views = Views::new(&mut self.state, &mut self.clearance, &mut self.out, self.n, &self.reset_points);
        let op = StepOp { kernel: &self.kernel, views: &views, actions };
        // SAFETY: a block touches only its own environments' indices.
        unsafe { self.simd.run(&self.pool, self.n, &op) }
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
        self.clearance.fill(Real::NEG_INFINITY);
        self.out.obs = obs;
    }
}
