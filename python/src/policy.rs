//! `Policy`: a trained or shipped run directory as a controller: the residual for observations,
//! and the whole controller (base velocity, residual, switching, action bound) for states.

use std::path::PathBuf;

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use reachrl::agent::Agent;
use reachrl::eval::controller::Controller;
use reachrl::run::policy::TrainedPolicy;

use crate::arrays::{array, rows, to_py};
use crate::controller::{controller_for, observe_batch, States};
use crate::env::layout_rows;

/// The policy of the run directory `run_dir` (its newest checkpoint, or a shipped policy).
#[pyclass(module = "reachrl._native", frozen)]
pub struct Policy {
    policy: TrainedPolicy,
    controller: Controller,
}

#[pymethods]
impl Policy {
    #[new]
    #[pyo3(signature = (run_dir, cache_dir=None))]
    fn new(run_dir: PathBuf, cache_dir: Option<PathBuf>) -> PyResult<Self> {
        let policy = TrainedPolicy::load(&run_dir).map_err(to_py)?;
        let controller = controller_for(&policy.robot, policy.params, cache_dir.as_ref())?;
        Ok(Policy { policy, controller })
    }

    /// The run's name.
    #[getter]
    fn name(&self) -> String {
        self.policy.cfg.name.clone()
    }

    /// The thesis's agent number (1–2 pure RL, 3–4 hybrid).
    #[getter]
    fn agent(&self) -> u8 {
        u8::from(self.policy.cfg.agent)
    }

    /// Whether the action is a residual added to the base controller's velocity.
    #[getter]
    fn hybrid(&self) -> bool {
        self.policy.cfg.agent.hybrid()
    }

    /// The radius (m) inside which evaluation's switching variant sends no residual.
    #[getter]
    fn switching_radius(&self) -> f32 {
        self.policy.cfg.eval.switching_radius
    }

    /// Joints.
    #[getter]
    fn dof(&self) -> usize {
        self.policy.robot.chain.dof()
    }

    /// Observation length.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.policy.layout.dim()
    }

    /// The observation layout: `(name, start, length, meaning)` per part.
    #[getter]
    fn obs_layout(&self) -> Vec<(String, usize, usize, String)> {
        layout_rows(&self.policy.layout)
    }

    /// The actions' bounds per joint (rad/s).
    #[getter]
    fn action_limits(&self) -> Vec<f32> {
        self.policy.limits.clone()
    }

    /// The run's config as TOML.
    #[getter]
    fn config_toml(&self) -> String {
        self.policy.cfg.to_toml()
    }

    /// The actor as an ONNX model (bytes), with the run's normalisation, action limits and
    /// metadata, as `reachrl export` writes it.
    fn onnx<'py>(&self, py: Python<'py>) -> Bound<'py, pyo3::types::PyBytes> {
        pyo3::types::PyBytes::new(py, &self.policy.actor_onnx())
    }

    /// The ONNX metadata's `contract_json` entry: everything a controller outside the program
    /// needs, machine-readable.
    #[getter]
    fn contract_json(&self) -> String {
        self.policy.actor_metadata().into_iter().find(|(k, _)| k == "contract_json").map(|(_, v)| v).unwrap_or_default()
    }

    /// Deterministic actions `(n, dof)` for observations `(n, obs_dim)`: the actor's mean
    /// (after the run's observation normalisation) clipped to the action limits.
    fn residual<'py>(&self, py: Python<'py>, obs: PyReadonlyArray2<'py, f32>) -> PyResult<Bound<'py, PyAny>> {
        let (obs, n) = rows(&obs, "obs", self.policy.layout.dim())?;
        array(py, self.policy.actions(obs), &[n, self.dof()])
    }

    /// Observations `(n, obs_dim)` for the states `(q, qd, target_pos, target_quat)`.
    fn observe<'py>(&self, py: Python<'py>, states: States<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.stateless()?;
        let (obs, _, n) = observe_batch(&self.controller, &states)?;
        array(py, obs, &[n, self.policy.layout.dim()])
    }

    /// The whole controller: joint velocity commands `(n, dof)` (rad/s, before the velocity
    /// limits) for the states `(q, qd, target_pos, target_quat)`, with no residual within
    /// `switching` (m) of the target where given.
    #[pyo3(signature = (states, switching=None))]
    fn act<'py>(&self, py: Python<'py>, states: States<'py>, switching: Option<f32>) -> PyResult<Bound<'py, PyAny>> {
        self.stateless()?;
        let (obs, base, n) = observe_batch(&self.controller, &states)?;
        let dof = self.dof();
        let mut residual = Vec::new();
        self.policy.controller(n, switching)(&obs, &mut residual);
        let cmd: Vec<f32> = base
            .chunks_exact(dof)
            .zip(residual.chunks_exact(dof))
            .flat_map(|(b, r)| self.controller.command(b, Some(r)))
            .collect();
        array(py, cmd, &[n, dof])
    }
}

impl Policy {
    /// Refuses the state-only methods for a run on Agent 8's base, whose base velocity depends
    /// on each episode's plan.
    fn stateless(&self) -> PyResult<()> {
        if self.policy.cfg.env.base != Agent::Planner {
            return Ok(());
        }
        Err(pyo3::exceptions::PyValueError::new_err(format!(
            "run '{}' corrects Agent 8's planned paths (env.base = \"planner\"): its base velocity depends on each episode's plan, not on the state alone; run it in reachrl.Env, which plans every episode, or write the path velocity (reachrl.Planner's waypoints) into the observation's qd_pinv and call residual()",
            self.policy.cfg.name
        )))
    }
}
